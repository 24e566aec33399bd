extends: base.yaml
run: {base_step: 0.01 s, rates: {guidance: 7 Hz}}
