scene: scenes/benchmark/case3.yaml
unknown_key: 1
