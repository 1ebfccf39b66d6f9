# The two commands of the README: `make book` and `make test`. Both create .venv first.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
NOTEBOOKS := $(shell find book -name '*.ipynb' -not -path '*/.ipynb_checkpoints/*' -not -path '*/_build/*' 2>/dev/null | sort)

.PHONY: test unit nbval book venv benchmarks clean

venv: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $(STAMP)

test: unit nbval

unit: $(STAMP)
	$(PY) -m pytest -q tests fruitarm

nbval: $(STAMP)
ifneq ($(strip $(NOTEBOOKS)),)
	$(PY) -m pytest -q -p no:cacheprovider --nbval $(if $(wildcard book/nbval_sanitize.cfg),--nbval-sanitize-with book/nbval_sanitize.cfg) $(NOTEBOOKS)
else
	@echo "no notebooks yet: nbval skipped"
endif

book: $(STAMP)
	$(VENV)/bin/jupyter-book build --all .

benchmarks: $(STAMP)
	$(PY) benchmarks/dynamics.py

clean:
	rm -rf _build
