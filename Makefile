# Single entry point. Every target sets up .venv and installs what it needs on
# first use, so on a fresh machine with Python 3.11 and make, `make paper` and
# `make test` work alone. `make paper` installs only the runtime dependencies;
# the test, lint, notebook, documentation and optional-engine extras are
# installed by the targets that use them (one stamp file per set).

PYTHON ?= $(shell command -v python3.11 2>/dev/null || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
PYTEST_ARGS ?=
# Worker processes of the test suite (pytest-xdist): one per core; a worker
# that runs out of tests takes some of another's (worksteal), so the long
# ones (notebooks, browser) do not leave a core idle at the end.
JOBS   ?= auto
XDIST  := -n $(JOBS) --dist worksteal
SCENARIO ?= paper
RUN_ARGS ?=

# What each set installs, on top of the runtime dependencies.
EXTRAS_test := test,mujoco,dask,parquet,pandas
EXTRAS_dev  := dev,mujoco,dask,pandas
EXTRAS_lab  := notebooks
EXTRAS_docs := docs
EXTRAS_bench := mujoco

.PHONY: all install test test-fast lint format paper run lab docs bench bench-arms bench-follow bench-sweep clean

all: test

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

# The runtime install: what `impedance run` and `make paper` need.
$(VENV)/.installed-run: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e .
	touch $@

$(VENV)/.installed-%: pyproject.toml $(VENV)/.installed-run
	$(BIN)/python -m pip install --quiet -e '.[$(EXTRAS_$*)]'
	touch $@

install: $(VENV)/.installed-run

test: $(VENV)/.installed-test
	$(BIN)/python -m pytest $(XDIST) $(PYTEST_ARGS)

# The edit loop: no browser, notebook or long-run tests.
test-fast: $(VENV)/.installed-test
	$(BIN)/python -m pytest $(XDIST) -m "not slow and not browser and not notebook" $(PYTEST_ARGS)

lint: $(VENV)/.installed-dev
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/lint-imports
	$(BIN)/mypy

format: $(VENV)/.installed-dev
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

# out/paper is a build folder: regenerate it.
paper: $(VENV)/.installed-run
	$(BIN)/impedance paper --out out/paper --force

# One scenario: make run SCENARIO=panda_plane RUN_ARGS="--html --force"
run: $(VENV)/.installed-run
	$(BIN)/impedance run $(SCENARIO) $(RUN_ARGS)

lab: $(VENV)/.installed-lab
	$(BIN)/jupyter lab --ip=127.0.0.1 --notebook-dir=notebooks

bench: $(VENV)/.installed-bench
	$(BIN)/python benchmarks/bench_paper.py
	$(BIN)/python benchmarks/bench_arms.py
	$(BIN)/python benchmarks/bench_step.py
	$(BIN)/python benchmarks/bench_outputs.py
	$(BIN)/python benchmarks/bench_follow.py
	$(BIN)/python benchmarks/bench_contact_query.py

bench-arms: $(VENV)/.installed-bench
	$(BIN)/python benchmarks/bench_arms.py

bench-follow: $(VENV)/.installed-bench
	$(BIN)/python benchmarks/bench_follow.py

bench-sweep: $(VENV)/.installed-bench
	$(BIN)/python benchmarks/bench_sweep.py

# The documentation site (docs/conf.py) into out/docs: warnings are errors, the
# environment is read afresh (-E) so that none is hidden by a cached page, and
# the notebooks are executed (myst-nb).
docs: $(VENV)/.installed-docs
	$(BIN)/sphinx-build -E -W --keep-going -q -b html -c docs . out/docs

clean:
	rm -rf $(VENV) out dist build .pytest_cache .ruff_cache .hypothesis
