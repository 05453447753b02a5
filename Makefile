# afsmc: `make demo` reproduces the paper, `make test` runs every check.
# Both create or update .venv first; a second call with nothing changed installs nothing.
# `make demo` installs what running afsmc needs (the core and matplotlib: `.[plot]`);
# `make test`, `make docs` and the others install the development extra (`.[dev]`) too.

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
DEMO_STAMP := $(VENV)/.demo-stamp
OUT ?= afsmc-report

.PHONY: demo test lint typecheck unit bench docs docs-serve notebooks clean

# The demo installs with uv (parallel downloads: seconds, against minutes for pip on a fresh
# machine), and with pip where uv cannot be had.
$(DEMO_STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	($(BIN)/python -m pip install --quiet uv && $(BIN)/uv pip install --quiet --python $(BIN)/python -e ".[plot]") \
		|| $(BIN)/python -m pip install --quiet -e ".[plot]"
	touch $(DEMO_STAMP)

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	touch $(STAMP) $(DEMO_STAMP)

demo: $(DEMO_STAMP)
	$(BIN)/afsmc reproduce --out $(OUT)

test: lint typecheck unit

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/lint-imports

typecheck: $(STAMP)
	$(BIN)/mypy

# One worker per core, each test file on one worker (its module fixtures made once).
unit: $(STAMP)
	$(BIN)/pytest -n auto --dist loadfile

# The site (executing the notebooks) into site/; `make test` builds it strictly too (tests/test_docs.py).
docs: $(STAMP)
	$(BIN)/mkdocs build --strict

docs-serve: $(STAMP)
	$(BIN)/mkdocs serve

# JupyterLab on the tutorials (full-length runs; the tests run them short).
notebooks: $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[notebooks]"
	$(BIN)/jupyter lab notebooks/

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py
	$(BIN)/python benchmarks/robots.py
	$(BIN)/python benchmarks/campaign.py
	$(BIN)/python benchmarks/cli.py
	$(BIN)/python benchmarks/metrics.py
	$(BIN)/python benchmarks/certificate.py
	$(BIN)/python benchmarks/rivals.py
	$(BIN)/python benchmarks/export.py

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache .mypy_cache .ruff_cache site
