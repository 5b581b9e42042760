# koopinv: a thin wrapper over CMake.
#   make report   install the missing Debian packages of the main job, build koopinv alone, run
#                 the paper's study into its report
#   make test     the same set-up with the tests' and benchmarks' packages, then the whole test
#                 suite through CTest
#   make bench    build and run the benchmarks
#   make bench-peers  install the peers' Debian packages, build koopinv, and time it against scipy's
#                 lsim, a batched numpy recursion and Octave's lsim on the paper's study, as whole
#                 processes (bench/peers/run.py; PEERS_FLAGS="--rounds 11 --doc docs/performance.md")
#   make install  build koopinv with its man page and install it, its drawing module, the bash
#                 completion and the documentation under PREFIX (default /usr/local), staged in
#                 DESTDIR when given (cmake --install; docs/install.md)
#   make package  build the Debian package $(BUILD_DIR)/koopinv_<version>_<arch>.deb (CPack), its
#                 Depends found by dpkg-shlibdeps
# SPDX-License-Identifier: GPL-3.0-or-later

BUILD_DIR ?= build
CMAKE_FLAGS ?=
CTEST_FLAGS ?= --output-on-failure -j 2
KOOPINV := $(BUILD_DIR)/bin/koopinv
PREFIX ?= /usr/local
DESTDIR ?=

# The Debian 12 packages of the main job: building koopinv, running a study, rendering its report.
PACKAGES := build-essential cmake pkg-config ninja-build git \
  qt6-base-dev libqt6sql6-sqlite libqcustomplot-dev libqcustomplot2.1-qt6 \
  libeigen3-dev libosmesa6-dev libsqlite3-dev zlib1g-dev fonts-dejavu-core libpoppler-qt6-dev

# What make install adds: help2man, which makes the man page from koopinv's help.
INSTALL_PACKAGES := help2man

# What make package adds: dpkg-shlibdeps (dpkg-dev) and file, with which CPack finds the Debian
# packages the binary and its drawing module need. make report does not install them.
PACKAGE_PACKAGES := $(INSTALL_PACKAGES) dpkg-dev file

# What building and running the tests and benchmarks adds: GoogleTest, Google Benchmark,
# poppler's tools, with which the tests rasterise and read the PDFs, and what make package needs
# (the Debian package test, tests/package, builds one).
BUILD_TEST_PACKAGES := libgtest-dev libgmock-dev libbenchmark-dev poppler-utils $(PACKAGE_PACKAGES)

# What only the tests need, on top of PACKAGES: a private Slurm cluster for the sharded-run
# test (tests/slurm), python3 to compare its databases, and python3-jsonschema, the validator
# that checks the study file's JSON Schema (tests/assets). make test installs them as root;
# make report does not.
TEST_PACKAGES := slurm-wlm munge python3 python3-jsonschema

# The peers of make bench-peers, installed by it alone: Debian's Python with numpy and scipy, and
# GNU Octave with its control package.
PEERS_PACKAGES := python3 python3-numpy python3-scipy octave octave-control

.PHONY: all deps build-test-deps test-deps package-deps configure configure-report configure-install build \
  report test bench install package clean

all: build

# The packages of $(1) that are not installed, in the shell variable missing.
define find_missing
missing=""; \
	for p in $(1); do \
	  dpkg-query -W -f='$${db:Status-Status}' $$p 2>/dev/null | grep -qx installed || missing="$$missing $$p"; \
	done
endef

# Installs the missing packages of $(1) with apt-get, as root or through sudo; $(2) names the target.
define install_missing
	@command -v dpkg-query >/dev/null 2>&1 || { echo "make $(2): not a Debian system; install the equivalents of: $(1)"; exit 0; }; \
	$(call find_missing,$(1)); \
	if [ -n "$$missing" ]; then \
	  echo "make $(2): installing missing Debian packages:$$missing"; \
	  if [ "$$(id -u)" -eq 0 ]; then sudo=""; \
	  elif command -v sudo >/dev/null 2>&1; then sudo="sudo"; \
	  else echo "make $(2): packages missing ($$missing) and not root: run 'make $(2)' as root" >&2; exit 2; fi; \
	  $$sudo apt-get update && \
	  DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y --no-install-recommends $$missing; \
	fi
endef

deps:
	$(call install_missing,$(PACKAGES),deps)

build-test-deps:
	$(call install_missing,$(BUILD_TEST_PACKAGES),build-test-deps)

package-deps:
	$(call install_missing,$(PACKAGE_PACKAGES),package-deps)

# Installed as root only: the Slurm test needs root and skips without it. The packages' own
# services (munge, slurmctld, slurmd) are kept from starting while they install, so that no
# system daemon is left running; the test starts its own on a private socket and ports.
test-deps:
	@command -v dpkg-query >/dev/null 2>&1 || { echo "make test-deps: not a Debian system; install the equivalents of: $(TEST_PACKAGES)"; exit 0; }; \
	$(call find_missing,$(TEST_PACKAGES)); \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" -ne 0 ]; then \
	    echo "make test-deps: not root, not installing$$missing (the tests that need them are skipped)"; exit 0; \
	  fi; \
	  echo "make test-deps: installing missing Debian packages:$$missing"; \
	  policy=/usr/sbin/policy-rc.d; \
	  if [ ! -e $$policy ]; then \
	    trap "rm -f $$policy" EXIT; \
	    printf '#!/bin/sh\n# make test-deps: no service starts while packages install\nexit 101\n' > $$policy && \
	    chmod 755 $$policy || exit 2; \
	  fi; \
	  apt-get update && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing; \
	fi

# The main job alone: no tests or benchmarks, so none of their packages is needed; the man page
# only when help2man happens to be installed.
configure-report: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DKOOPINV_BUILD_TESTS=OFF -DKOOPINV_BUILD_BENCH=OFF -DKOOPINV_MAN_PAGE=AUTO $(CMAKE_FLAGS)

# What is installed and packaged: the main job and its man page.
configure-install: deps package-deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DKOOPINV_BUILD_TESTS=OFF -DKOOPINV_BUILD_BENCH=OFF -DKOOPINV_MAN_PAGE=ON $(CMAKE_FLAGS)

configure: deps build-test-deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DKOOPINV_BUILD_TESTS=ON -DKOOPINV_BUILD_BENCH=ON -DKOOPINV_MAN_PAGE=ON $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR)

report: configure-report
	cmake --build $(BUILD_DIR) --target koopinv
	$(KOOPINV) run paper

test: build test-deps
	ctest --test-dir $(BUILD_DIR) $(CTEST_FLAGS)

bench: build
	$(BUILD_DIR)/bin/koopinv-bench

# cmake --install reads DESTDIR from the environment.
install: configure-install
	cmake --build $(BUILD_DIR)
	DESTDIR="$(DESTDIR)" cmake --install $(BUILD_DIR) --prefix "$(PREFIX)"

# CPack's DEB generator (cmake/debian_package.cmake); the package lands in $(BUILD_DIR).
package: configure-install
	cmake --build $(BUILD_DIR) --target package

# Debian's own python3 (/usr/bin), whose numpy and scipy the packages install, whatever python3
# comes first on PATH. The peers' figures are reported, not gated; a peer whose K disagrees with
# koopinv's fails the target.
.PHONY: bench-peers
bench-peers: configure
	$(call install_missing,$(PEERS_PACKAGES),bench-peers)
	cmake --build $(BUILD_DIR) --target koopinv
	/usr/bin/python3 bench/peers/run.py --koopinv $(KOOPINV) $(PEERS_FLAGS)

clean:
	rm -rf $(BUILD_DIR)
