# pre-commit (https://pre-commit.com) hooks for projects with satisfice manifests. In your
# project's .pre-commit-config.yaml:
#   - repo: https://example.invalid/satisfice
#     rev: v0.1.0
#     hooks:
#       - id: satisfice-check
- id: satisfice-check
  name: satisfice check
  description: Check satisfice manifests (syntax, schema, names, selection and lints).
  entry: satisfice check --deny warnings
  language: rust
  files: \.toml$
  types: [toml]
