vehicle:
  file: s.yaml
  class: [1]
class: {class: [1]}
