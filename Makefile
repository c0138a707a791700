# The two commands of the README:
#   make report   set up if needed, then build results/report/index.html with Snakemake
#   make test     set up if needed, then run the test suite
# Everything else here is their plumbing.

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
VENV := .venv
PYTHON := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# The calculator's command (pyproject.toml's [project.scripts]), written by make setup.
CONSOLE_SCRIPT := $(VENV)/bin/narrowbackfill
# The published values make check compares with, e.g. make check PAPER=my-copy.yaml
PAPER ?= config/paper.yaml
DEBIAN_PINS := $(shell sed -n 's/^\# debian: //p' environment.lock)
DEBIAN_TEST_PACKAGES := $(shell sed -n 's/^\# debian-test: //p' environment.lock)
DEBIAN_SLURM_PACKAGES := $(shell sed -n 's/^\# debian-slurm: //p' environment.lock)
CORES ?= 2
# Extra Snakemake arguments, e.g. make report SNAKEMAKE_ARGS="--config fidelity=paper"
SNAKEMAKE_ARGS ?=

.PHONY: report study test lint format setup debian-packages debian-test-packages lock clean unlock

# The design keeps the profile in workflow/profiles/default; with the Snakefile at the top
# level Snakemake looks in ./profiles/default, a link to it (plain `snakemake --cores 2` finds
# it); it is named here all the same.
report: setup
	$(VENV)/bin/snakemake --workflow-profile workflow/profiles/default --cores $(CORES) $(SNAKEMAKE_ARGS)

# The DEM fidelity study (issue 7, about an hour on 2 cores), then the report with its section.
study: setup
	$(VENV)/bin/snakemake --workflow-profile workflow/profiles/default --cores $(CORES) --configfile config/config.yaml config/study.yaml $(SNAKEMAKE_ARGS)

test: setup debian-test-packages lint
	$(VENV)/bin/python -m pytest $(PYTEST_ARGS)

# ruff (lint and format) and snakefmt, configured in pyproject.toml and pinned in the lock;
# `make format` rewrites what `make lint` would refuse.
lint: setup
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/snakefmt --check .

format: setup
	$(VENV)/bin/ruff check --fix .
	$(VENV)/bin/ruff format .
	$(VENV)/bin/snakefmt .

setup: debian-packages $(STAMP) $(CONSOLE_SCRIPT)

# The analytical regression checks of $(PAPER) (Table 2, Figure 14, the limits) in about a second,
# without YADE or Snakemake; a failed strict check fails it. It needs only the Python environment,
# not setup's Debian packages (YADE). The DEM checks stay in make report.
.PHONY: check
check: $(CONSOLE_SCRIPT)
	$(CONSOLE_SCRIPT) check --paper $(PAPER)

# Installs the pinned Debian packages only when a pin is not already satisfied, so a
# set-up that is already done costs one dpkg query per package.
debian-packages:
	@for pin in $(DEBIAN_PINS); do \
	  name=$${pin%%=*}; version=$${pin#*=}; \
	  have=$$(dpkg-query -W -f='$${Version}' "$$name" 2>/dev/null || true); \
	  if [ "$$have" != "$$version" ]; then \
	    echo "setup: installing Debian package $$pin (found '$${have:-none}')"; \
	    apt-get update -qq; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$$pin"; \
	  fi; \
	done

# $(call install-missing,PACKAGES,PURPOSE): apt-get install each package that is not installed.
define install-missing
	@for name in $(1); do \
	  if ! dpkg-query -W -f='$${Status}' "$$name" 2>/dev/null | grep -q 'install ok installed'; then \
	    echo "setup: installing Debian package $$name for $(2)"; \
	    apt-get update -qq; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$$name"; \
	  fi; \
	done
endef

debian-test-packages:
	$(call install-missing,$(DEBIAN_TEST_PACKAGES),the tests)

# The stamp depends on the lock and the package metadata: a changed lock reinstalls.
$(STAMP): environment.lock pyproject.toml
	@test -x $(PYTHON) || python3 -m venv $(VENV)
	@# pip warns about every configured local index that lacks a package: keep the log readable.
	$(PYTHON) -m pip install --quiet --require-hashes --no-deps -r environment.lock 2>&1 \
	  | { grep -v 'is neither a file nor a directory' || true; }
	@# The package is used in place from src/ (a .pth file): no build step, nothing unpinned fetched.
	$(PYTHON) -c 'import pathlib, sysconfig; pathlib.Path(sysconfig.get_paths()["purelib"], "narrowbackfill.pth").write_text(str(pathlib.Path("src").resolve()) + "\n")'
	@touch $@

# pip writes a console script when it installs a package; this one is used in place (the .pth
# file above), so the wrapper pip would write is written here: no build, no network, the same
# content every time. A changed Makefile rewrites it.
$(CONSOLE_SCRIPT): $(STAMP) Makefile
	@printf '#!%s\n# narrowbackfill.cli:main (pyproject.toml [project.scripts]), written by make setup\nimport sys\n\nfrom narrowbackfill.cli import main\n\nsys.exit(main())\n' \
	  "$(abspath $(PYTHON))" > $@.part
	@chmod +x $@.part && mv $@.part $@

# The SLURM test (issue 8, a few minutes): a one-node cluster on loopback runs a smoke build
# through workflow/profiles/slurm and compares it with a local run (tests/slurm/). It needs
# root; Debian's slurm-wlm and munge are installed only when missing.
.PHONY: test-slurm debian-slurm-packages
test-slurm: setup debian-slurm-packages
	$(VENV)/bin/python -m pytest tests/slurm $(PYTEST_ARGS)

debian-slurm-packages:
	$(call install-missing,$(DEBIAN_SLURM_PACKAGES),the SLURM test)

# Regenerates environment.lock from pyproject.toml; keeps the Debian pins of the header.
lock:
	@python3 -m venv /tmp/narrowbackfill-lock && /tmp/narrowbackfill-lock/bin/pip install --quiet uv
	@# uv keeps the pins already in its output file where they still fit, so only what the
	@# change of pyproject.toml needs moves; it is given a copy of the lock (recent uv takes
	@# "-o -" for a file named "-", so stdout is not used).
	@cp environment.lock environment.lock.body
	@/tmp/narrowbackfill-lock/bin/uv pip compile pyproject.toml --extra test --generate-hashes \
	   --python-version 3.11 --no-header --quiet -o environment.lock.body
	@{ sed -n '/^#/p;/^$$/q' environment.lock; cat environment.lock.body; } > environment.lock.new
	@rm environment.lock.body
	@mv environment.lock.new environment.lock
	@echo "environment.lock regenerated; run make setup to install it"

# After a kill (power cut, kill -9) Snakemake's lock on the working directory stays and the next
# make report refuses to start: this removes the lock; make report then reruns the jobs that were
# cut off (rerun-incomplete, in the profile), the DEM ones from their last checkpoint.
unlock: setup
	$(VENV)/bin/snakemake --workflow-profile workflow/profiles/default --unlock

clean:
	rm -rf results logs .snakemake

# The container image (docs/container.md): a Debian root filesystem made by mmdebstrap with the
# pinned YADE and the project at HEAD set up by its own make setup, tested in a chroot, then saved
# as build/image/rootfs.tar and OCI and docker archives. Needs root and Debian; 23 min here.
.PHONY: image image-test
image:
	container/build.sh

# The image's chroot tests alone (make check, the theory and CLI tests, one YADE test) on
# build/image/rootfs.tar, in a fresh extraction of it.
image-test:
	container/test.sh
