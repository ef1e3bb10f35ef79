# vibkit: two commands on a fresh machine (Python 3.11 and make):
#   make lab    create .venv, install, open the course in JupyterLab
#   make test   create .venv if needed, install, run the whole suite
# and two for developers (README, "For developers"):
#   make notebooks    re-execute every notebook in notebooks/ and exercises/ in place
#   make portability  the whole suite twice (one BLAS thread, default threads); report what changed
# and one for lecturers:
#   make handouts     HTML pages and reveal.js slides of every lecture and exercise sheet in
#                     build/handouts/ (explorers as pictures; works offline); CHECKS=show keeps
#                     the closing "Checks" cells, which are left out by default
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: lab test install browser-deps bench clean notebooks portability handouts

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --upgrade pip

$(STAMP): $(PY) pyproject.toml
	$(PY) -m pip install -e ".[dev]"
	touch $(STAMP)

install: $(STAMP)

# Debian's Chromium for the browser tests (never `playwright install`: it downloads a browser).
# Where apt-get exists (Debian, Ubuntu, CI) a failed install is an error; elsewhere (macOS,
# other Linux) `make test` says so and runs everything except the real-browser test.
browser-deps:
	@if [ ! -x /usr/bin/chromium ]; then \
	  if command -v apt-get >/dev/null 2>&1; then \
	    if [ "$$(id -u)" = "0" ]; then SUDO=""; else SUDO="sudo"; fi; \
	    $$SUDO apt-get update && $$SUDO env DEBIAN_FRONTEND=noninteractive \
	      apt-get install -y --no-install-recommends chromium; \
	  else \
	    echo "NOTE: no /usr/bin/chromium and no apt-get: the real-browser widget test will not run"; \
	  fi; \
	fi

# As root (containers, CI images) JupyterLab refuses to start without --allow-root.
lab: $(STAMP)
	$(VENV)/bin/jupyter lab $$([ "$$(id -u)" = "0" ] && echo --allow-root) $(LAB_ARGS) \
	  --ServerApp.root_dir="$(CURDIR)" --LabApp.default_url=/lab/tree/notebooks/01_equations_of_motion.ipynb

# The whole suite: unit and property tests, doctests, strict nbval of every notebook.
SUITE := -n 2 --dist loadfile tests vibkit $(wildcard notebooks exercises) \
  --nbval --nbval-current-env --nbval-sanitize-with tests/nbval_sanitize.cfg
# Without Chromium the real-browser test is deselected (and `make test` says so).
NO_BROWSER = PYTEST_ADDOPTS="$$([ -x /usr/bin/chromium ] || echo "-m 'not browser'") $$PYTEST_ADDOPTS"

test: $(STAMP) browser-deps
	@if [ ! -x /usr/bin/chromium ]; then echo "NOTE: running without the browser test (-m 'not browser')"; fi
	$(NO_BROWSER) $(PY) -m pytest $(SUITE)

# Stored outputs = what the code computes today: fresh kernel per notebook, no timestamps.
notebooks: $(STAMP)
	$(PY) tools/execute_notebooks.py

# Handouts: each notebook executed in a fresh kernel (exercise sheets as their student versions,
# solutions stripped), exported to build/handouts/<folder>/<name>.html and <name>.slides.html;
# MathJax and reveal.js copied to build/handouts/_static.  CHECKS=hide|show, JOBS at once.
CHECKS ?= hide
JOBS   ?= 1
handouts: $(STAMP)
	$(PY) tools/handouts.py --checks $(CHECKS) -j $(JOBS) $(HANDOUTS_ARGS)

# Run before each submission: `make test` with OPENBLAS/OMP/MKL_NUM_THREADS=1, then with the
# default thread count; fails on any test failing in either run, any compared notebook output
# that differs between the runs or from the stored one, and any stale stored output.
portability: $(STAMP) browser-deps
	$(NO_BROWSER) $(PY) tools/portability.py $(PORTABILITY_ARGS) -- $(SUITE)

# Every benchmark in benchmarks/, one after another, then a table of all targets; exit 1 if any
# is missed.  `make bench BENCH=widgets` runs the scripts whose names contain "widgets".
bench: $(STAMP)
	$(PY) benchmarks/run_all.py $(BENCH)

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis
