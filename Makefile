# socialmdp: every target sets itself up on a fresh machine (a .venv, the pip packages and,
# as root on Debian, the GL libraries for off-screen rendering).
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
GL_PKGS := libegl1 libopengl0 libgl1-mesa-dri libosmesa6
export MUJOCO_GL ?= egl

.PHONY: setup demo test test-all bench lint clean

setup: $(STAMP)

$(STAMP): pyproject.toml
	@if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	  missing=$$(for p in $(GL_PKGS); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	  if [ -n "$$missing" ]; then \
	    echo "installing GL libraries: $$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	  fi; \
	fi
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip 'setuptools>=77'
	$(PY) -m pip install -q -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	$(PY) -m socialmdp.cli demo --out renders

test: $(STAMP)
	$(PY) -m pytest -q

test-all: $(STAMP)
	$(PY) -m pytest -q -m ''

bench: $(STAMP)
	$(PY) -m benchmarks.run --out docs/PERFORMANCE.md

lint: $(STAMP)
	$(VENV)/bin/ruff check socialmdp controllers tests benchmarks

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
