# softdrone: `make demo` and `make test` work on a fresh Debian 12 machine (run as root
# for the package install, or with the packages already present).
BUILD      ?= build
BUILD_TYPE ?= Release
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
CLI        := $(BUILD)/bin/softdrone

DEB_PACKAGES := cmake g++ make pkg-config ccache libeigen3-dev libsuitesparse-dev \
  coinor-libipopt-dev libnlopt-cxx-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev \
  libhdf5-dev libgnuplot-iostream-dev libboost-iostreams-dev libboost-filesystem-dev \
  gnuplot-nox nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev \
  libopenmpi-dev openmpi-bin libopenblas0-openmp \
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib

.PHONY: all deps configure build demo test test-sanitize bench format clean

all: build

# Installs only what is missing; non-interactive; idempotent.
deps:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing$$missing"; \
	  SUDO=""; [ "$$(id -u)" -ne 0 ] && SUDO=sudo; \
	  $$SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  $$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "make deps: all packages present"; fi

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DSOFTDRONE_WITH_MPI=ON \
	  -DCMAKE_CXX_COMPILER_LAUNCHER=$$(command -v ccache || true) $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The main job on the shipped defaults; every stage writes under results/.
demo: build
	bash scripts/demo.sh $(CLI)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-sanitize:
	$(MAKE) test BUILD=build-sanitize BUILD_TYPE=RelWithDebInfo CMAKE_ARGS="-DSOFTDRONE_SANITIZE=ON -DSOFTDRONE_BUILD_BENCH=OFF"

bench: build
	bash scripts/bench.sh $(BUILD)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) build-sanitize
