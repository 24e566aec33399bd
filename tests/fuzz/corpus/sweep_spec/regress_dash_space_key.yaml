base: base.yaml
parameters: [{key: guidance.note, values: [{"- x": 1}, {&a "- y": 2}]}]
