extends: base.yaml
run: {duration: 30 s, seed: 3}
