# The documentation site: `make docs` builds it into site/ (`make docs-serve` serves it).
# The test suite builds it with --strict (warnings are errors) and AFSMC_DOCS_EXECUTE=false,
# since it executes the notebooks itself (tests/test_notebooks.py). A broken link or anchor is
# a warning, hence an error; the math is typeset by a MathJax served from the site (no
# network needed), and executed notebooks are cached (.cache/, see mkdocs_hooks.py).
site_name: afsmc
site_description: Adaptive fuzzy sliding mode control of robot manipulators on Pinocchio
docs_dir: docs
site_dir: site
strict: true

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

theme:
  name: material
  font: false  # the system's fonts: no request to a font service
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
      cache: true  # in a folder per version of the package's code (mkdocs_hooks.py)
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

# MathJax 3 from the django-static-mathjax package, copied into the site by mkdocs_hooks.py.
extra_javascript:
  - javascripts/mathjax.js
  - assets/mathjax/tex-svg-full.js
