# Two commands do everything on a fresh Debian 12 machine: `make study` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
STUDY ?= default
STUDY_OUT ?= results/$(STUDY)

.PHONY: setup system study test lint bench clean

setup: system $(STAMP)

system:
	@bash .ci/setup-system

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	@touch $(STAMP)

study: setup
	$(BIN)/waterbench study run $(STUDY) --out $(STUDY_OUT)
	$(BIN)/waterbench study figures $(STUDY_OUT)

test: setup lint
	$(BIN)/python -m pytest

lint: setup
	$(BIN)/ruff check .

bench: setup
	$(BIN)/waterbench bench realtime
	$(BIN)/waterbench bench reference

clean:
	rm -rf $(VENV) results .pytest_cache .hypothesis
