extends: base.yaml
run: {duration: 1e12 s}
