# rigbench: `make demo` runs the main job on the embedded defaults, `make test` passes the tests.
# Both set up everything a fresh machine lacks first (system libraries, .venv with pinned versions).
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

# Headless rendering, and every cache that Mesa, Rerun and Ray would put in the home directory kept in the checkout.
export MUJOCO_GL ?= egl
export XDG_CACHE_HOME := $(CURDIR)/.cache
export XDG_CONFIG_HOME := $(CURDIR)/.cache/config
export XDG_DATA_HOME := $(CURDIR)/.cache/data
export MESA_SHADER_CACHE_DIR := $(CURDIR)/.cache/mesa
export RAY_USAGE_STATS_ENABLED := 0
export MPLBACKEND := Agg

.PHONY: setup demo test test-unit bench clean

$(BIN)/.installed: pyproject.toml constraints.txt .ci/system-deps
	bash .ci/system-deps
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -c constraints.txt -e '.[test,ray]'
	touch $@

# Mesa does not create its cache folder's parents itself.
setup: $(BIN)/.installed
	@mkdir -p $(MESA_SHADER_CACHE_DIR) $(XDG_CONFIG_HOME) $(XDG_DATA_HOME)

demo: setup
	$(BIN)/rigbench run drive/office_loop --out out/demo --rerun out/demo/recording.rrd

test: setup
	$(BIN)/pytest -q -n 2

bench: setup
	$(BIN)/rigbench bench render
	$(BIN)/rigbench bench algorithms

clean:
	rm -rf $(VENV) .cache out
