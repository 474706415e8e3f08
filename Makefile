# socialmdp: every target sets itself up on a fresh machine (a .venv, the pip packages, jsPsych from npm
# for `socialmdp study` and, as root on Debian, the GL libraries for off-screen rendering and Chromium with
# its driver for the study's browser test).
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
GL_PKGS := libegl1 libopengl0 libgl1-mesa-dri libosmesa6
BROWSER_PKGS := chromium chromium-driver
STUDY_WEB := socialmdp/study/web
NPM_STAMP := $(STUDY_WEB)/node_modules/.installed
export MUJOCO_GL ?= egl

.PHONY: setup demo test test-all bench bench-paper-physical lint clean

setup: $(STAMP) $(NPM_STAMP)

$(STAMP): pyproject.toml
	@if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	  missing=$$(for p in $(GL_PKGS) $(BROWSER_PKGS); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	  if [ -n "$$missing" ]; then \
	    echo "installing system packages: $$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	  fi; \
	fi
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip 'setuptools>=77'
	$(PY) -m pip install -q -e '.[dev]'
	touch $(STAMP)

# jsPsych and its plugins, at the versions of package-lock.json, into a git-ignored node_modules; the study
# copies them (no CDN at run time). Without npm, `socialmdp study` says how to install them.
$(NPM_STAMP): $(STUDY_WEB)/package.json $(STUDY_WEB)/package-lock.json
	@if command -v npm >/dev/null; then \
	  npm ci --prefix $(STUDY_WEB) --no-audit --no-fund --loglevel=error && touch $(NPM_STAMP); \
	else echo "npm not found: skipping jsPsych (socialmdp study and its tests need it; install node and npm)"; fi

demo: $(STAMP)
	$(PY) -m socialmdp.cli demo --out renders

test: $(STAMP) $(NPM_STAMP)
	$(PY) -m pytest -q

test-all: $(STAMP) $(NPM_STAMP)
	$(PY) -m pytest -q -m ''

bench: $(STAMP)
	$(PY) -m benchmarks.run --out docs/PERFORMANCE.md

# The paper's 72 under MuJoCo until done (~30 min a worker); resumable: finished scenarios stay in
# renders/physical_paper and are skipped on a rerun. Writes its section of docs/EVALUATION_PHYSICAL.md.
bench-paper-physical: $(STAMP)
	$(PY) -m benchmarks.physical_paper --out renders/physical_paper --workers 1 --discrete \
	  --docs docs/EVALUATION_PHYSICAL.md

lint: $(STAMP)
	$(VENV)/bin/ruff check socialmdp controllers tests benchmarks

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
