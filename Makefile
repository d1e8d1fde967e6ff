# Workbench tasks. Every target creates the virtual environment on first use.
#   make reproduce   install if needed, run the main job (executed notebooks, figures, tables -> reports/)
#   make test        install if needed, run the whole test suite, notebooks included (quick mode)
#   make lab         open JupyterLab with jupytext (the .py notebooks open as notebooks)
#   make kernels     regenerate workbench/kernels/generated/ from derivations/
#   make bench       run the benchmarks in benchmarks/

PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-stamp
export NUMBA_CACHE_DIR ?= $(CURDIR)/.cache/numba
export MPLBACKEND ?= Agg
NOTEBOOKS := $(shell find notebooks -name '*.py' -not -path '*/.ipynb_checkpoints/*' | sort)

.PHONY: all install test test-fast notebooks reproduce lab kernels check-kernels bench clean clean-cache

all: test

$(STAMP): pyproject.toml constraints.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -c constraints.txt -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

# the .ipynb twins are produced from the reviewed .py sources
notebooks: $(STAMP)
	$(PY) -m jupytext --quiet --to ipynb $(NOTEBOOKS)

test: $(STAMP) notebooks
	WORKBENCH_QUICK=1 $(PY) -m pytest -q tests $(NOTEBOOKS:.py=.ipynb) --nbval-lax --nbval-current-env -p no:cacheprovider

test-fast: $(STAMP)
	WORKBENCH_QUICK=1 $(PY) -m pytest -q tests -m 'not slow' -p no:cacheprovider

reproduce: $(STAMP)
	$(PY) -m workbench reproduce --out reports

lab: $(STAMP)
	$(PY) -m pip install --quiet -c constraints.txt -e '.[lab]'
	$(VENV)/bin/jupyter lab notebooks   # jupytext registers its contents manager: open a .py with 'Open With > Notebook'

kernels: $(STAMP)
	$(PY) -m derivations

check-kernels: $(STAMP)
	$(PY) -m derivations --check

bench: $(STAMP)
	for b in benchmarks/bench_*.py; do $(PY) $$b || exit 1; done

# not needed after edits: every compiled function is keyed on the hot-path signature (workbench/compile_cache.py)
clean-cache:
	rm -rf .cache/numba

clean:
	rm -rf reports build .cache .pytest_cache
