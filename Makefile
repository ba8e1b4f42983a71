# Single entry point. Every target sets up .venv and installs the package when
# needed, so on a fresh machine with Python 3.11 and make, `make paper` and
# `make test` work alone.

PYTHON ?= $(shell command -v python3.11 2>/dev/null || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
PYTEST_ARGS ?=

.PHONY: all install test lint format paper lab bench bench-arms bench-sweep clean

all: test

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,notebooks,dev,dask,parquet,pandas,mujoco]'
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest $(PYTEST_ARGS)

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/lint-imports
	$(BIN)/mypy

format: $(STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

# out/paper is a build folder: regenerate it.
paper: $(STAMP)
	$(BIN)/impedance paper --out out/paper --force

lab: $(STAMP)
	$(BIN)/jupyter lab --ip=127.0.0.1 --notebook-dir=notebooks

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_paper.py
	$(BIN)/python benchmarks/bench_arms.py
	$(BIN)/python benchmarks/bench_step.py

bench-arms: $(STAMP)
	$(BIN)/python benchmarks/bench_arms.py

bench-sweep: $(STAMP)
	$(BIN)/python benchmarks/bench_sweep.py

# The documentation site (docs/conf.py) into out/docs: warnings are errors, the
# environment is read afresh (-E) so that none is hidden by a cached page, and
# the notebooks are executed (myst-nb).
DOCS_STAMP := $(VENV)/.docs-installed
$(DOCS_STAMP): $(STAMP) pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[docs]'
	touch $(DOCS_STAMP)

.PHONY: docs
docs: $(DOCS_STAMP)
	$(BIN)/sphinx-build -E -W --keep-going -b html -c docs . out/docs

clean:
	rm -rf $(VENV) out dist build .pytest_cache .ruff_cache .hypothesis
