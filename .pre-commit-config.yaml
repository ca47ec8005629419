# The checks of .ci/run before each commit, with the tools the setup put into .venv (the `test` extra of
# pyproject.toml): no download at commit time. Once per checkout: `.venv/bin/pre-commit install`.
# Everything at once: `.venv/bin/pre-commit run --all-files`.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types_or: [python, pyi]
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format --force-exclude
        language: system
        types_or: [python, pyi]
      - id: mypy
        name: mypy
        # the whole of pydriver and dem ([tool.mypy] files): an edit in one module can break its callers
        entry: .venv/bin/mypy
        language: system
        pass_filenames: false
        files: ^(pydriver|dem)/.*\.py$
      - id: clang-format
        name: clang-format
        entry: .venv/bin/clang-format -i
        language: system
        files: ^foam_cases/src/.*\.[CH]$
