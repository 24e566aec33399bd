base: base.yaml
parameters: [{key: i,values: [{"\N"}]}]