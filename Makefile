# make run   : create .venv if needed, install, run the `quick` suite to its report
# make test  : install Mesa EGL (Debian) and .venv if missing, with the test extra, run the tests
#              in parallel, one process per core (at most 4: pytest-xdist)
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

# uv (a Rust installer, itself from PyPI) installs what pip would, from the same pyproject.toml,
# about five times as fast (the test extra here: 21 s against 102 s); where uv cannot be had
# or fails, pip does the install as before
$(STAMP): $(BIN)/python pyproject.toml setup.py
	( $(BIN)/python -m pip install --quiet uv && $(BIN)/uv pip install --quiet --python $(BIN)/python -e '.[test]' ) \
		|| $(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/hacob-mj run quick

test: $(STAMP)
	bash scripts/ci_system_deps.sh
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(BIN)/python -m pytest -q -n auto --maxprocesses=4

bench: $(STAMP)
	$(BIN)/hacob-mj bench

clean:
	rm -rf $(VENV) build *.egg-info
