# Build, test and publish the book. The build job runs `make test`, the command CI's .ci/run runs:
# linters (ruff, actionlint), unit and slow tests, the notebooks' headline numbers under nbval
# (make nbval), the athlete sweep once, the book built once (every notebook executed once through
# jupyter-cache), the executed notebooks checked against their sources and the browser tests of
# _build/html. That tested _build/html is the Pages artifact; the deploy job
# publishes exactly that artifact and is the only job with Pages permissions.
name: book

on:
  push:
    branches: [main]
  pull_request:
  workflow_dispatch:

permissions: {}

concurrency:
  group: book-${{ github.ref }}
  cancel-in-progress: ${{ github.ref != 'refs/heads/main' }}

jobs:
  build:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    permissions:
      contents: read
    steps:
      - uses: actions/checkout@v6

      - uses: actions/setup-python@v6
        with:
          python-version: "3.11"
          cache: pip
          cache-dependency-path: |
            requirements.txt
            pyproject.toml

      - name: Chromium for the browser tests
        run: |
          sudo apt-get update
          if sudo apt-get install -y chromium && [ -x /usr/bin/chromium ]; then
            echo "RCMODEL_CHROMIUM=/usr/bin/chromium" >> "$GITHUB_ENV"
          else
            # Ubuntu ships Chromium as a snap only; the runner image has Google Chrome instead.
            echo "RCMODEL_CHROMIUM=$(command -v google-chrome)" >> "$GITHUB_ENV"
          fi

      # Executed notebooks, keyed on what they depend on: the package, its data and the pinned
      # stack (first hash), then the book itself. A fallback only ever restores a cache made with
      # the same package and data; book/_ext/nbcache.py clear-stale clears it otherwise (the .key file).
      - name: Notebook execution cache
        uses: actions/cache@v5
        with:
          path: |
            _build/.jupyter_cache
            _build/.jupyter_cache.key
          key: jupyter-cache-${{ hashFiles('requirements.txt', 'pyproject.toml', 'src/**', 'data/**') }}-${{ hashFiles('book/**', '_config.yml', '_toc.yml') }}
          restore-keys: |
            jupyter-cache-${{ hashFiles('requirements.txt', 'pyproject.toml', 'src/**', 'data/**') }}-

      - name: make test (builds the site once and tests it)
        run: make test

      - name: Build reports and screenshots (on failure)
        if: failure()
        uses: actions/upload-artifact@v6
        with:
          name: build-reports
          path: |
            _build/html/reports
            _build/screenshots
          if-no-files-found: ignore

      - name: Upload the tested site
        if: github.event_name == 'push' && github.ref == 'refs/heads/main'
        uses: actions/upload-pages-artifact@v4
        with:
          path: _build/html

  deploy:
    if: github.event_name == 'push' && github.ref == 'refs/heads/main'
    needs: build
    runs-on: ubuntu-latest
    permissions:
      pages: write
      id-token: write
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - name: Deploy the site the build job tested
        id: deployment
        uses: actions/deploy-pages@v5
