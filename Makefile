# koopinv: a thin wrapper over CMake.
#   make report   install missing Debian packages, build, run the paper's study
#   make test     the same set-up, then the whole test suite through CTest
#   make bench    build and run the benchmarks
# SPDX-License-Identifier: GPL-3.0-or-later

BUILD_DIR ?= build
CMAKE_FLAGS ?=
CTEST_FLAGS ?= --output-on-failure -j 2
KOOPINV := $(BUILD_DIR)/bin/koopinv

# The Debian 12 packages the build, the tests and the reports need.
PACKAGES := build-essential cmake pkg-config ninja-build git \
  qt6-base-dev libqt6sql6-sqlite libqcustomplot-dev libqcustomplot2.1-qt6 \
  libeigen3-dev libosmesa6-dev libsqlite3-dev fonts-dejavu-core poppler-utils \
  libgtest-dev libgmock-dev libbenchmark-dev libpoppler-qt6-dev

.PHONY: all deps configure build report test bench clean

all: build

deps:
	@command -v dpkg-query >/dev/null 2>&1 || { echo "make deps: not a Debian system; install the equivalents of: $(PACKAGES)"; exit 0; }; \
	missing=""; \
	for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${db:Status-Status}' $$p 2>/dev/null | grep -qx installed || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing missing Debian packages:$$missing"; \
	  if [ "$$(id -u)" -eq 0 ]; then sudo=""; \
	  elif command -v sudo >/dev/null 2>&1; then sudo="sudo"; \
	  else echo "make deps: packages missing ($$missing) and not root: run 'make deps' as root" >&2; exit 2; fi; \
	  $$sudo apt-get update && \
	  DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y --no-install-recommends $$missing; \
	fi

configure: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR)

report: build
	$(KOOPINV) run paper

test: build
	ctest --test-dir $(BUILD_DIR) $(CTEST_FLAGS)

bench: build
	$(BUILD_DIR)/bin/koopinv-bench

clean:
	rm -rf $(BUILD_DIR)
