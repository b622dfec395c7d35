# Two commands do everything on a fresh Debian 12 machine: `make study` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
STUDY ?= default
STUDY_OUT ?= results/$(STUDY)
# The report's browser components (package.json, pinned in package-lock.json)
NODE_STAMP := node_modules/.package-lock.json

.PHONY: setup system study test test-nightly lint bench clean

setup: system $(STAMP) $(NODE_STAMP)

system:
	@bash .ci/setup-system

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	@touch $(STAMP)

$(NODE_STAMP): package.json package-lock.json
	npm ci --no-audit --no-fund --loglevel=error

study: setup
	$(BIN)/waterbench study run $(STUDY) --out $(STUDY_OUT)
	$(BIN)/waterbench study figures $(STUDY_OUT)
	$(BIN)/waterbench study report $(STUDY_OUT)

# The suite a developer runs often: everything but the `slow` tests, the `generated` ones with a
# few inputs each. The nightly run is the rest: every `slow` test and the `generated` ones at
# their thorough profile (tests/conftest.py).
test: setup lint
	$(BIN)/python -m pytest -m "not slow"

test-nightly: setup
	$(BIN)/python -m pytest -m "slow or generated"

lint: setup
	$(BIN)/ruff check .

# Every speed figure in one run: the real-time frame at 512^2 (seed and best, per pass), the
# light tracer and the standard 512^2 reference (two seeds: time and seed-to-seed SSIM), and a
# fully cached study (filled first where renders are missing) with the paper study's estimate.
bench: setup
	$(BIN)/waterbench bench realtime --sizes 512 --levels "" --preset best
	$(BIN)/waterbench bench reference --size 512x512 --quality standard --seeds 2
	$(BIN)/waterbench bench study $(STUDY) --out $(STUDY_OUT)

clean:
	rm -rf $(VENV) node_modules results .pytest_cache .hypothesis
