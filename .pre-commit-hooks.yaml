# Use csgc as a pre-commit hook in another repository:
#   repos:
#     - repo: <this repository>
#       rev: <tag>
#       hooks: [{id: csgc-validate}]
- id: csgc-validate
  name: csgc validate task files
  description: Validate csgc task files (schema, references, graphs, strategies).
  entry: csgc validate
  language: python
  files: ^tasks/.*\.ya?ml$
  types: [yaml]
