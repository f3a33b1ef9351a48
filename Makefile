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

.PHONY: setup demo test bench baseline clean

$(BIN)/.installed: pyproject.toml constraints.txt .ci/system-deps
	bash .ci/system-deps
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -c constraints.txt -e '.[test,ray]'
	touch $@

# Mesa does not create its cache folder's parents itself.
setup: $(BIN)/.installed
	@mkdir -p $(MESA_SHADER_CACHE_DIR) $(XDG_CONFIG_HOME) $(XDG_DATA_HOME)

# --force: running the demo again replaces the previous one (rigbench refuses a non-empty --out without it).
demo: setup
	$(BIN)/rigbench run drive/office_loop --out out/demo --rerun out/demo/recording.rrd --force

# The tests, then the smoke batch and the regression gate against the committed baseline. A run that fails its
# criteria (batch exit 1) is left to the gate, which compares pass rates and every metric with the baseline and
# names what moved; a run that errors (exit 3) stops here. The check is strict (its default): a scenario or metric
# the baseline lacks fails too, as does any NaN or inf result; never add --lenient here.
SMOKE_OUT := out/ci/smoke
test: setup
	$(BIN)/pytest -q -n 2
	rm -rf $(SMOKE_OUT)
	$(BIN)/rigbench batch smoke --workers 2 --out $(SMOKE_OUT) || [ $$? -eq 1 ]
	$(BIN)/rigbench check $(SMOKE_OUT) --baseline scenarios/baselines/smoke.json

# A new smoke baseline after an intended change of results (review the diff of the JSON before committing it).
# The batch is then checked against it: a metric left out of it (NaN or inf in some run) fails here, not in CI.
baseline: setup
	rm -rf $(SMOKE_OUT)
	$(BIN)/rigbench batch smoke --workers 2 --out $(SMOKE_OUT) || [ $$? -eq 1 ]
	$(BIN)/rigbench baseline $(SMOKE_OUT) --out scenarios/baselines/smoke.json
	$(BIN)/rigbench check $(SMOKE_OUT) --baseline scenarios/baselines/smoke.json

bench: setup
	$(BIN)/rigbench bench render
	$(BIN)/rigbench bench algorithms
	$(BIN)/rigbench bench batch

clean:
	rm -rf $(VENV) .cache out
