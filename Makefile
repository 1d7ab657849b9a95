# Spindrift: `make deps` once, then `make`, `make test`, `make demo`.
BUILD_DIR  ?= build
BUILD_TYPE ?= Release
PREFIX     ?= /usr/local
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
ifeq ($(PORTABLE),1)
  CMAKE_ARGS += -DPORTABLE=ON
endif
ifeq ($(DOUBLE),1)
  CMAKE_ARGS += -DSPINDRIFT_DOUBLE=ON
endif

# Build and test packages, then the interoperability tools the tests check our output with
# (OpenFOAM's foamDictionary, ParaView's readers under Xvfb). libopenblas0-openmp becomes
# the system's libblas.so.3 (update-alternatives) under UMFPACK's and CHOLMOD's dense
# kernels: the conformance test's ISPH column takes 17 s with it, 29 s with the reference
# BLAS.
DEPS_BUILD   = build-essential cmake ninja-build pkg-config clang-format \
               libeigen3-dev libembree-dev libopenvdb-dev libopenvdb-tools libboost-iostreams-dev \
               libassimp-dev libfftw3-dev libsuitesparse-dev libopenblas0-openmp libtbb-dev \
               libgtest-dev libpng-dev libopenexr-dev libbullet-dev
DEPS_INTEROP = openfoam paraview python3-paraview python3-meshio xvfb xauth gnuplot-nox
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all build deps test demo install format clean fuzz

all: build

$(BUILD_DIR)/build.ninja:
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) \
	      -DCMAKE_INSTALL_PREFIX=$(PREFIX) $(CMAKE_ARGS)

build: $(BUILD_DIR)/build.ninja
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Installs what dpkg does not already have, then brings the interop tools and the libraries
# their readers parse our files with up to the distribution's current version, as a fresh
# machine has them: libexpat1's security updates once broke ParaView's reading of our
# .vtp files on new machines only (issue 14), while machines set up earlier passed.
# Without root or password-less sudo, or offline, the upgrade is skipped with a warning.
DEPS_CURRENT = $(DEPS_INTEROP) libexpat1
deps:
	@missing=$$(for p in $(DEPS_BUILD) $(DEPS_INTEROP); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; \
	  done); \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing$$(echo $$missing | sed 's/^/ /')"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "make deps: all packages present"; fi
	@if [ -z "$(DEPS_CURRENT)" ]; then exit 0; fi; \
	if [ -n "$(SUDO)" ] && ! sudo -n true 2>/dev/null; then \
	  echo "make deps: warning: not root, so $(DEPS_CURRENT) were not brought up to date"; \
	elif $(SUDO) apt-get update -qq 2>/dev/null && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --only-upgrade \
	    --no-install-recommends $(DEPS_CURRENT) >/dev/null; then \
	  echo "make deps: current: $$(dpkg-query -W -f='$${Package} $${Version}  ' paraview libexpat1)"; \
	else echo "make deps: warning: apt-get could not bring $(DEPS_CURRENT) up to date (offline?)"; fi

test: deps build
	ctest --test-dir $(BUILD_DIR) --output-on-failure --no-tests=error -j $(JOBS)

demo: build
	cd tutorials/damBreak && ./Allclean && ./Allrun

install: build
	cmake --install $(BUILD_DIR)

format:
	find lib applications tests -name '*.h' -o -name '*.cpp' | xargs clang-format -i --style=file:etc/clang-format

# libFuzzer targets (clang): the dictionary parser, the field reader, the option parser, the
# PLY reader, mesh import (assimp) and the .vdb reader (tests/fuzz/run.sh runs them in turn).
FUZZ_TARGETS = fuzz_dictionary fuzz_field fuzz_options fuzz_ply fuzz_mesh fuzz_vdb
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 600
DEPS_FUZZ = clang libclang-rt-14-dev libomp-14-dev
fuzz:
	@$(MAKE) --no-print-directory deps DEPS_BUILD="$(DEPS_FUZZ)" DEPS_INTEROP= DEPS_CURRENT=
	cmake -S . -B $(FUZZ_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPINDRIFT_FUZZ=ON \
	      -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DPORTABLE=ON
	cmake --build $(FUZZ_DIR) -j $(JOBS) --target $(FUZZ_TARGETS)
	FUZZ_TARGETS="$(FUZZ_TARGETS)" ./tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD_DIR) $(FUZZ_DIR)
