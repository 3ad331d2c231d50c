# granwave: `make demo` and `make test` install missing Debian packages, build Release with CMake
# and run. Other targets: build, bench, verify, format, clean.
BUILD ?= build
CMAKE_ARGS ?=
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
GRANWAVE = $(BUILD)/app/granwave

# Everything the build, tests and plots need (Debian 12 package names).
PACKAGES = g++ cmake make pkg-config git \
  libeigen3-dev libfftw3-dev libnlopt-cxx-dev libboost-random-dev libhdf5-dev libyaml-cpp-dev \
  libgtest-dev libbenchmark-dev libopenmpi-dev python3-matplotlib python3-h5py python3-numpy

.PHONY: deps configure build demo test verify bench format clean

deps:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  if [ "$$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi; \
	  $$SUDO apt-get update && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y --no-install-recommends $$missing; \
	fi

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(GRANWAVE) run cases/demo/rv_small.yaml --out out/demo/rv
	$(GRANWAVE) run cases/demo/oedometer_small.yaml --out out/demo/oedometer
	$(GRANWAVE) probe cases/demo/probes_small.yaml --out out/demo/probes

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

verify: build
	$(GRANWAVE) verify --out out/verify

# Benchmarks run a build tuned for this machine (-march=native: AVX2/AVX-512 for the contact
# loop); the default build stays generic x86-64 so its binaries run anywhere.
NATIVE_BUILD ?= build-native
bench: deps
	cmake -S . -B $(NATIVE_BUILD) -DCMAKE_BUILD_TYPE=Release -DGRANWAVE_NATIVE=ON $(CMAKE_ARGS)
	cmake --build $(NATIVE_BUILD) -j $(JOBS) --target granwave granwave_bench_kernel
	$(NATIVE_BUILD)/app/granwave bench --json out/bench/bench.json
	$(NATIVE_BUILD)/app/granwave_bench_kernel

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(NATIVE_BUILD) build-asan
