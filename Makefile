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

# Every speed figure in one run: the real-time frame at 512^2 (seed and best, per pass), the
# light tracer and the standard 512^2 reference (two seeds: time and seed-to-seed SSIM), and a
# fully cached study (filled first where renders are missing) with the paper study's estimate.
bench: setup
	$(BIN)/waterbench bench realtime --sizes 512 --levels "" --preset best
	$(BIN)/waterbench bench reference --size 512x512 --quality standard --seeds 2
	$(BIN)/waterbench bench study $(STUDY) --out $(STUDY_OUT)

clean:
	rm -rf $(VENV) results .pytest_cache .hypothesis
