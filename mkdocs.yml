# The documentation site: `make docs` builds it into site/ (`make docs-serve` serves it).
# The test suite builds it with --strict (warnings are errors) and AFSMC_DOCS_EXECUTE=false,
# since it executes the notebooks itself (tests/test_notebooks.py).
site_name: afsmc
site_description: Adaptive fuzzy sliding mode control of robot manipulators on Pinocchio
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy

# The nav is built by mkdocs_hooks.py from the pages that exist: the known ones in reading
# order, then any other page, then the tutorials (notebooks/, linked as docs/tutorials).
hooks:
  - mkdocs_hooks.py

plugins:
  - search
  - mkdocs-jupyter:
      include: ["tutorials/*.ipynb"]
      execute: !ENV [AFSMC_DOCS_EXECUTE, true]
      allow_errors: false
      include_source: true
      cache: false
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            members_order: source
            merge_init_into_class: true

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true

extra_javascript:
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js
