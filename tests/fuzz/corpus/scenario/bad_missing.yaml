extends: [base.yaml, missing.yaml]
