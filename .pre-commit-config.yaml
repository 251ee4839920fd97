# pre-commit hooks: the same gates as .ci/run (install once: `pre-commit install`).
repos:
  - repo: https://github.com/pre-commit/pre-commit-hooks
    rev: v5.0.0
    hooks:
      - id: check-toml
      - id: check-yaml
      - id: end-of-file-fixer
        exclude: \.ipynb$
      - id: trailing-whitespace
        exclude: \.ipynb$
      - id: check-added-large-files
        args: ["--maxkb=1024"]
  # the project's own tools, from its virtual environment (pip install -e ".[test]"), so the
  # hooks run the very versions .ci/run runs
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check --fix
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: ruff format
        language: system
        types: [python]
      - id: lint-imports
        name: import-linter layer contracts
        entry: lint-imports
        language: system
        pass_filenames: false
        types: [python]
      - id: mypy
        name: mypy (oopgis/)
        entry: mypy
        language: system
        pass_filenames: false
        types: [python]
