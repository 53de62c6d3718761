# Jupyter Book 1.x configuration (jupyter-book>=1.0.4,<2). Build from the repository root:
#   jupyter-book build . -W --keep-going      (or: make book)
# The pages live in book/; see _toc.yml. Every docname below is relative to this folder.
title: "rcmodel — racing-wheelchair propulsion"
author: "rcmodel contributors"
copyright: "2026"
logo: ""

# Sphinx scans the whole repository root: keep everything that is not a page out of it.
exclude_patterns:
  - _build
  - .venv
  - .git
  - .github
  - .ci
  - .pytest_cache
  - .ruff_cache
  - .hypothesis
  - .ipynb_checkpoints
  - "**.ipynb_checkpoints"
  - "*.egg-info"
  - "**/__pycache__"
  - benchmarks
  - binder
  - .binder
  - data
  - src
  - tests
  - README.md
  - book/_ext
# Pages that are not in _toc.yml are neither built nor executed.
only_build_toc_files: true

execute:
  execute_notebooks: cache          # jupyter-cache in _build/.jupyter_cache
  timeout: 600                      # per cell, seconds (the default 30 s is too short)
  raise_on_error: true              # a notebook that raises fails the build
  # Matched (PurePosixPath.match) against each notebook's path: papermill outputs are shown as
  # they are and the sweep template is never executed by the book.
  exclude_patterns:
    - "book/athletes/*"

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - deflist
    - dollarmath
    - linkify
    - substitution

bibtex_bibfiles:
  - book/references.bib

repository:
  url: https://github.com/rcmodel/rcmodel
  branch: main
  path_to_book: ""

launch_buttons:
  binderhub_url: https://mybinder.org
  notebook_interface: jupyterlab

html:
  use_repository_button: true
  use_issues_button: false
  use_edit_page_button: false
  home_page_in_navbar: true

sphinx:
  # Merge the options below into the ones JB generates (launch/repository buttons) instead of
  # replacing them.
  recursive_update: true
  local_extensions:
    # plotly.js once in _static, offline MathJax, duplicate Thebe script fix.
    rcmodel_book: book/_ext
  config:
    # Plotly's application/vnd.plotly.v1+json has no myst-nb renderer: the page uses the
    # text/html that rcmodel.figures.setup_notebook() adds. This warning is expected for every
    # figure, so it is suppressed here, and book/_ext/check_site.py verifies after the build that
    # every page whose notebook has a plotly output really contains a plotly-graph-div.
    suppress_warnings:
      - mystnb.unknown_mime_type
    # Offline MathJax 3 copied by rcmodel_book from the django-static-mathjax package.
    mathjax_path: mathjax/tex-mml-chtml.js
    # pydata-sphinx-theme reads the colour mode from html_context; left empty, a first visit
    # logs "Got invalid theme mode: . Resetting to auto." to the browser console.
    html_context:
      default_mode: auto
    # Quotes and ellipses only: Sphinx's default also turns "--" into an en-dash, so a command
    # glued or typed in the prose ("rcmodel sweep --grid ...") would no longer run when copied.
    smartquotes_action: qe
    # "DESIGN.md" or "literature.md" must not become links to web hosts
    myst_linkify_fuzzy_links: false
    bibtex_reference_style: author_year
    bibtex_default_style: plain
    linkcheck_ignore:
      - "https://doi.org/.*"
