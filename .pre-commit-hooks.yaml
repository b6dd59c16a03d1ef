# pre-commit (https://pre-commit.com) hooks for projects with satisfice manifests. pre-commit
# builds the `satisfice` command from this repository (`cargo install --path .`, the root
# package's binary) the first time the hook runs. README.md, "In CI and pre-commit", has the
# configuration; `.ci/run` tests it with `pre-commit try-repo`.
#
# The hook checks the whole folder given by `args` (`heuristics/` unless your configuration's
# `args` names others), not only the files that changed: a decision is checked against the
# libraries and data beside it, which a commit may not touch.
- id: satisfice-check
  name: satisfice check
  description: Check satisfice manifests (syntax, schema, names, selection and lints).
  entry: satisfice check --deny warnings
  language: rust
  files: \.toml$
  pass_filenames: false
  args: [heuristics/]
