# `make demo` and `make test` create and reuse the project's own virtual environment.
# bpy (the Blender add-on's tests) is built for CPython 3.11 only: use it when it is installed.
PYTHON ?= $(shell command -v python3.11 2>/dev/null || echo python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp

NODE_STAMP := viewer/node_modules/.installed-stamp

.PHONY: demo test system-deps lint bench clean

$(STAMP): pyproject.toml requirements.lock
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c requirements.lock -e '.[dev,cluster]'
	touch $(STAMP)

# The web viewer's npm packages (three.js, the Khronos glTF validator), from the lock file.
$(NODE_STAMP): viewer/package.json viewer/package-lock.json
	cd viewer && npm ci --no-audit --no-fund --loglevel=error
	touch $(NODE_STAMP)

demo: $(STAMP)
	mkdir -p demo
	$(BIN)/tritex texture data/spot.obj -o demo/spot.glb --render demo/spot.png --report demo/spot.report.json

# The viewer page, built from viewer/src into the Python package (src/tritex/viewer/static/,
# package data, not committed): `tritex view` serves it.
VIEWER_JS := src/tritex/viewer/static/viewer.js
$(VIEWER_JS): $(NODE_STAMP) viewer/build.mjs $(wildcard viewer/src/*)
	cd viewer && npm run --silent build

viewer-page: $(VIEWER_JS)

# Chromium and Mesa's EGL from Debian when this user can install them, else one sentence
# saying what to install: the suite never skips a test for want of them.
system-deps:
	bash .ci/system-deps

# The suite on up to 4 processes (pytest-xdist): on CI's 2 cores it stays well inside its budget.
test: system-deps $(STAMP) $(NODE_STAMP) $(VIEWER_JS)
	$(BIN)/python -m pytest -q -n auto --maxprocesses=4

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_texture_mesh.py

clean:
	rm -rf $(VENV) demo build src/*.egg-info viewer/node_modules
