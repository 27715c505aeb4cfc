PY ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
export LITELLM_LOCAL_MODEL_COST_MAP := True

.PHONY: install run test lint bench clean

$(BIN)/nesyc: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev,ray]'
	@touch $@

install: $(BIN)/nesyc

run: install
	$(BIN)/nesyc run --env household --setting high --episodes 5 --seed 0 -v

test: install
	$(BIN)/pytest

lint: install
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy nesyc_cli

bench: install
	$(BIN)/nesyc bench speed

clean:
	rm -rf $(VENV) build dist *.egg-info .pytest_cache .ruff_cache
