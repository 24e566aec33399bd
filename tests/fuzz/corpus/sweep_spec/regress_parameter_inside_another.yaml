base: base.yaml
parameters:
  - {key: a, range: {start: 50, stop: 1000, step: 1}}
  - key: a.c
    values:
      - {key: a, range: {start: 0, stop: 1, step: 1}}
      - {scale: {extends: 5 ft/s}, size: {size: base.yaml}}
      - plugin: {}
