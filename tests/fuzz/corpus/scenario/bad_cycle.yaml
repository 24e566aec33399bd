extends: s.yaml
