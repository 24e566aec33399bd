base: base.yaml
parameters:
  - key: guidance.plugin
    values: ["builtin:waypoints", 'a "quoted" \ value', plain text, ~, "", '#x']
