# SAR-Optical Stereo: set-up, tests, demo, packaging.  `make help` lists the targets.
SHELL := /bin/bash
.DEFAULT_GOAL := help

VENV        := .venv
PY          := $(VENV)/bin/python
SYS_PYTHON  := /usr/bin/python3
APT_PACKAGES := qgis python3-qgis qgis-providers python3-scipy python3-pyproj python3-matplotlib xvfb xauth qttools5-dev-tools pyqt5-dev-tools
SUDO        := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
VERSION     := $(shell sed -n 's/^version=//p' metadata.txt)
DEMO_DIR    ?= demo-output
PYTEST_ARGS ?=
# pytest-xdist workers: one per core ("auto"); 0 runs the suite in one process
TEST_WORKERS ?= auto

export QT_QPA_PLATFORM := offscreen
export PROJ_DATA := /usr/share/proj
export XDG_RUNTIME_DIR ?= /tmp/runtime-$(shell id -u)
export SARSTEREO_NUMBA_CACHE_DIR ?= $(CURDIR)/build/numba-cache

# Files that hold translatable strings (pylupdate5 reads this explicit list).
TR_SOURCES := $(sort $(wildcard plugin/*.py plugin/*/*.py processing_provider/*.py processing_provider/*/*.py))
TS_FILES   := i18n/sar_optical_stereo_de.ts
QM_FILES   := $(TS_FILES:.ts=.qm)

.PHONY: help setup system-packages venv sarkit-venv demo test test-core test-generic test-debian13 test-debian-testing lint translations \
        translations-update package install-plugin qgis help-pages bench clean

help:
	@echo "make demo            set everything up and run the main job on the sample scene"
	@echo "make test            set everything up and run the whole test suite (lint included)"
	@echo "make test-core       the core tests alone, without QGIS"
	@echo "make test-generic    the core (numerical) tests as another processor computes (numba generic, numpy baseline SIMD)"
	@echo "make test-debian13   the whole suite on Debian 13's QGIS 3.40 in a debootstrap chroot (root)"
	@echo "make test-debian-testing  the same on Debian testing (forky: QGIS 3.44, Python 3.14)"
	@echo "make lint            ruff"
	@echo "make translations    update i18n/*.ts from the sources and compile the .qm files"
	@echo "make package         build dist/sar_optical_stereo-$(VERSION).zip for 'Install from ZIP'"
	@echo "make install-plugin  link this checkout into your QGIS profile as sar_optical_stereo"
	@echo "make help-pages      build the HTML help pages (resources/help) from README.md (make setup does too)"
	@echo "make qgis            start QGIS with this checkout's plugin and the venv's packages (build/qgis-profile)"
	@echo "make bench           run the benchmarks"

# --- set-up -------------------------------------------------------------------
system-packages:
	@missing=$$(for p in $(APT_PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing Debian packages:" $$missing; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y --no-install-recommends $$missing; \
	fi

$(VENV)/.stamp: requirements.txt requirements-dev.txt requirements-optional.txt constraints.txt | system-packages
	@[ -x $(PY) ] || $(SYS_PYTHON) -m venv --system-site-packages $(VENV)
	@# numpy (and GDAL, scipy, matplotlib) are QGIS's own: pip may only pick what matches the numpy found
	@mkdir -p build && $(SYS_PYTHON) -c "import numpy; print('numpy==' + numpy.__version__)" > build/constraints-system.txt
	$(PY) -m pip install --disable-pip-version-check -q -c constraints.txt -c build/constraints-system.txt \
	  -r requirements-dev.txt -r requirements-optional.txt
	$(PY) -c "import numpy, osgeo.gdal_array, scipy.ndimage, numba, cv2, laspy, dask, distributed, qgis.core; \
	  assert numpy.__file__.startswith('/usr/lib/python3/'), 'numpy is not the system one: ' + numpy.__file__"
	@touch $@

venv: system-packages $(VENV)/.stamp

setup: venv $(QM_FILES) resources/help/.stamp

resources/help/.stamp: README.md tools/make_help.py
	$(PY) tools/make_help.py && touch $@

# --- translations ---------------------------------------------------------------
i18n/%.qm: i18n/%.ts
	lrelease -silent $< -qm $@

translations-update: system-packages
	pylupdate5 -noobsolete $(TR_SOURCES) -ts $(TS_FILES)

translations: translations-update $(QM_FILES)
	@for f in $(QM_FILES); do lrelease $${f%.qm}.ts -qm $$f; done

# --- checks -------------------------------------------------------------------------
lint: venv
	$(VENV)/bin/ruff check .

# NGA's sarkit, the SICD projection's independent truth in the tests: its own venv (it needs numpy 2, QGIS 3.22's
# numpy is 1.24), run by tools/sarkit_truth.py as a subprocess; never imported by the plugin
SARKIT_VENV := build/sarkit-venv
$(SARKIT_VENV)/.stamp: requirements-truth.txt
	@[ -x $(SARKIT_VENV)/bin/python ] || $(SYS_PYTHON) -m venv $(SARKIT_VENV)
	$(SARKIT_VENV)/bin/python -m pip install --disable-pip-version-check -q -r requirements-truth.txt
	$(SARKIT_VENV)/bin/python -c "import sarkit.sicd.projection, lxml"
	@touch $@

sarkit-venv: $(SARKIT_VENV)/.stamp

test: setup lint sarkit-venv
	$(PY) -m pytest -n $(TEST_WORKERS) --dist loadgroup --durations=15 $(PYTEST_ARGS)

test-core: venv sarkit-venv
	$(PY) -m pytest -p no:pytest_qgis -n $(TEST_WORKERS) tests/core $(PYTEST_ARGS)

# The numerical tests again, computed as another processor would (tools/another_processor.py): their
# round-off bounds must hold with or without FMA, at any SIMD width.  CI runs it after make test.
test-generic: venv sarkit-venv
	$(PY) tools/another_processor.py --show $(PY) -m pytest -p no:pytest_qgis -n $(TEST_WORKERS) \
	  --durations=15 tests/core $(PYTEST_ARGS)

# The whole suite on Debian 13's QGIS 3.40 (Python 3.13, numpy 2, GDAL 3.10), in a debootstrap chroot built
# once and kept in /var/cache/sarstereo (root; tools/debian_chroot.sh).  Not yet green: see the CHANGELOG.
test-debian13:
	tools/debian_chroot.sh trixie make test PYTEST_ARGS="$(PYTEST_ARGS)"

# Debian testing: "forky" in 2026 (QGIS 3.44, Python 3.14, numpy 2.4, GDAL 3.13)
test-debian-testing:
	tools/debian_chroot.sh forky make test PYTEST_ARGS="$(PYTEST_ARGS)"

bench: setup
	@for b in benchmarks/bench_*.py; do echo "== $$b"; $(PY) $$b || exit 1; done

# --- the main job -----------------------------------------------------------------
demo: setup
	$(PY) tools/demo.py --output $(DEMO_DIR)

# --- distribution ---------------------------------------------------------------
package: setup
	$(PY) tools/package.py --output dist

# the HTML help pages of the algorithms and the model, from README.md (resources/help; packaged)
help-pages: venv
	$(PY) tools/make_help.py

install-plugin: setup
	$(PY) tools/qgis_env.py install

# the desktop with this checkout as the plugin (profile build/qgis-profile) and the venv's packages
qgis: setup
	$(PY) tools/qgis_env.py desktop $(QGIS_ARGS)

clean:
	rm -rf build dist $(DEMO_DIR) .pytest_cache .ruff_cache .qgis-settings $(QM_FILES)
	find . -name __pycache__ -not -path './$(VENV)/*' -prune -exec rm -rf {} +
