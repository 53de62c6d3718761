# rcmodel: every entry point a user or CI needs. Works on a machine with only python3 and make.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
SITE   := _build/html
# pytest with its exit 5 (no test collected) reported as the failure it is here
PYTEST = $(BIN)/python -m pytest -p no:cacheprovider
define run_pytest
	@$(PYTEST) $(1) || { rc=$$?; \
	  if [ $$rc -eq 5 ]; then echo "pytest collected no tests (exit 5): that is a failure here" >&2; fi; \
	  exit $$rc; }
endef

.PHONY: help install browser bytecode test lint unit slow pytest nbval nbtest site-test book book-only \
	book-build live sweep bench clean

help:
	@echo "make book   - set up .venv, rerun the athlete reports, build the book (_build/html)"
	@echo "make test   - set up .venv and the browser, run the linters and the whole test suite (what CI runs)"
	@echo "make live   - serve the interactive page with Voila on http://127.0.0.1:8866"
	@echo "make sweep  - rerun the athlete report for every file in data/athletes/"
	@echo "make bench  - run the benchmarks in benchmarks/ (each prints its ratios, exits 1 on a miss)"

$(STAMP): requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	$(BIN)/python -m ipykernel install --sys-prefix --name python3 >/dev/null
	touch $(STAMP)

install: $(STAMP)

# make test: the browser first (so a missing one stops the run before the long part), linters,
# unit tests (<= 60 s), the slow group, the notebooks' headline numbers under nbval, then the book
# built once (the sweep once if its reports are missing, every notebook executed once through
# jupyter-cache) and tested as it will be published: the executed notebooks against their
# sources, then the site in a browser.
test: browser lint bytecode unit slow nbval site-test

# Debian's chromium for the browser tests (or RCMODEL_CHROMIUM): installed with apt-get when
# missing and run as root; otherwise one line with the command to run, and exit 2.
browser:
	@bash .ci/ensure-browser

# pip byte-compiles a regular install; an editable one is compiled again by every process when
# PYTHONDONTWRITEBYTECODE is set (as on the development machine): ~0.1 s per command-line run.
bytecode: $(STAMP)
	@$(BIN)/python -m compileall -q src

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks book
	$(BIN)/actionlint .github/workflows/*.yml

unit: $(STAMP)
	$(call run_pytest,-n 2 -m "not slow and not book and not browser")

# both cores, one test file per worker at a time (each file's module fixtures run once; xdist's
# loadgroup no longer groups under pytest 9.2: pytest-dev/pytest-xdist#1386)
slow: $(STAMP)
	$(call run_pytest,-n 2 --dist loadfile -m "slow and not book and not browser")

pytest: unit slow

# pytest --nbval-lax: every book notebook and the athlete-report template (prepared by papermill
# with the packaged athlete) executed by nbval, whose cells tagged nbval-check-output (the
# headline numbers) must print the outputs stored in them (python book/_ext/nbval_outputs.py
# store writes those). Two notebooks at a time, each on one worker (--dist loadfile: nbval runs a
# notebook's cells in order in one kernel).
NBVAL_REPORT := _build/nbval/athlete_report.ipynb
nbval: $(STAMP)
	@$(BIN)/python book/_ext/nbval_outputs.py prepare-report $(NBVAL_REPORT)
	$(call run_pytest,-n 2 --dist loadfile --nbval-lax book/*.ipynb $(NBVAL_REPORT))

# nbval, then the executed copies of the book build against their sources
nbtest: nbval book-only
	$(call run_pytest,-m book tests/test_notebooks.py)

site-test: browser book-only
	$(call run_pytest,-m "book or browser")

# book/_ext/nbcache.py first clears the notebook cache (and the athlete reports) when src/,
# data/ or the pinned stack changed: jupyter-cache itself hashes only the code cells. Then the
# sweep keeps every athlete report whose inputs are unchanged (rcmodel sweep --resume),
# book/_ext/buildstamp.py skips the grid sweep (which --resume does not cover) when its inputs
# (src/, data/, the pinned stack, its arguments) hash as at its last run, and the site build when
# those and book/, _config.yml, _toc.yml do: an unchanged `make book` is a no-op.
STAMPED = $(BIN)/python book/_ext/buildstamp.py
book: $(STAMP)
	@start=$$(date +%s); \
	$(BIN)/python book/_ext/nbcache.py clear-stale && \
	$(MAKE) --no-print-directory sweep && \
	{ $(STAMPED) fresh site || $(MAKE) --no-print-directory book-build; } && \
	echo "Book built in $$(( $$(date +%s) - start )) s: open $(CURDIR)/$(SITE)/index.html"

# The athlete reports (git-ignored) are made only when they are missing or out of date.
book-only: $(STAMP)
	$(BIN)/python book/_ext/nbcache.py clear-stale
	@$(MAKE) --no-print-directory sweep
	@$(STAMPED) fresh site || $(MAKE) --no-print-directory book-build

# nbcache execute runs the notebooks missing from the cache two at a time (the build would run
# them one by one); --all re-reads every page (cheap: unchanged notebooks come from the cache), so
# no page is left from an earlier build; materialise puts the cached outputs into
# _build/jupyter_execute.
book-build: $(STAMP)
	$(BIN)/python book/_ext/nbcache.py execute
	$(BIN)/jupyter-book build . --all -W --keep-going
	$(BIN)/python book/_ext/nbcache.py materialise
	$(BIN)/python book/_ext/check_site.py $(SITE)
	@$(STAMPED) write site

SWEEP_GRID := data/athletes/paper.yaml --grid chair.pushrim_diameter_mm=330:410:20 \
	--grid athlete.body_mass_kg=55,65
SWEEP_ALL := data/athletes/*.yaml
# the reports: each kept when its inputs are unchanged (--resume); the grid: skipped when its
# stamp matches (after a grid sweep the reports' summary is written again by the second line)
sweep: $(STAMP)
	@$(STAMPED) fresh grid "$(SWEEP_GRID)" || { \
	  $(BIN)/rcmodel sweep $(SWEEP_GRID) --out book/athletes --jobs 2 && \
	  $(STAMPED) write grid "$(SWEEP_GRID)"; }
	$(BIN)/rcmodel sweep $(SWEEP_ALL) --out book/athletes --jobs 2 --resume

live: $(STAMP)
	$(BIN)/voila book/interactive.ipynb --port=8866 --Voila.ip=127.0.0.1 --no-browser

bench: bytecode
	@fail=0; for b in benchmarks/bench_*.py; do echo "== $$b"; $(BIN)/python $$b || fail=1; done; \
	exit $$fail

clean:
	rm -rf _build .pytest_cache .ruff_cache
