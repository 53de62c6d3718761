# Table of contents (sphinx-external-toc, Jupyter Book 1.x). Paths are relative to the
# repository root, without extension.
format: jb-book
root: book/intro
chapters:
  - file: book/methods
  - file: book/workspace
  - file: book/energy
  - file: book/energy_map
  - file: book/sprint
  - file: book/reproduction
  - file: book/beyond
  - file: book/seat
  - file: book/sensitivity
  - file: book/validation
  - file: book/athletes/index
    sections:
      - glob: book/athletes/*
  - file: book/interactive
  - file: book/nomenclature
  - file: book/limitations
  - file: book/references
