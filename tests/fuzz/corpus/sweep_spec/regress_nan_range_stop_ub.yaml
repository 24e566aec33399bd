{base: base.yaml, parameters: [{key: a, range: {start: 0, stop: nan m, step: 1}}]}
