# granwave: `make demo` and `make test` install missing Debian packages, build Release with CMake
# and run. Other targets: build, bench, verify, paper, paper-quick, format, clean.
BUILD ?= build
CMAKE_ARGS ?=
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
GRANWAVE = $(BUILD)/app/granwave

# Everything the build, tests and plots need (Debian 12 package names).
PACKAGES = g++ cmake make pkg-config git \
  libeigen3-dev libfftw3-dev libnlopt-cxx-dev libboost-random-dev libhdf5-dev libyaml-cpp-dev \
  libgtest-dev libbenchmark-dev libopenmpi-dev python3-matplotlib python3-h5py python3-numpy \
  python3-yaml clang libclang-rt-14-dev clang-format
# Optional: headless ParaView for the pictures test (pictures_paraview skips without it).
PARAVIEW_PACKAGES = paraview python3-paraview xvfb xauth

.PHONY: deps deps-paraview configure build demo test verify paper paper-quick bench fuzz format \
  format-check clean

deps:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  if [ "$$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi; \
	  $$SUDO apt-get update && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y --no-install-recommends $$missing; \
	fi

deps-paraview:
	@$(MAKE) --no-print-directory deps PACKAGES="$(PARAVIEW_PACKAGES)"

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

# The paper's study at its own scale (cases/paper/README.md): resumable per state and
# column (rerun the same target to continue), progress with an ETA, then
# docs/paper_reproduction.md. paper: ≤ 8 h CPU; paper-quick: 1,000 spheres, ≤ 1 h.
# PAPER_FLAGS: e.g. --record FILE, --budget SECONDS, --only state,column, --list.
PAPER_FLAGS ?=
paper: build
	/usr/bin/python3 cases/paper/reproduce.py --plan cases/paper/plan_full.yaml --granwave $(GRANWAVE) $(PAPER_FLAGS)

paper-quick: build
	/usr/bin/python3 cases/paper/reproduce.py --plan cases/paper/plan_quick.yaml --granwave $(GRANWAVE) $(PAPER_FLAGS)

# Benchmarks run a build tuned for this machine (-march=native: AVX2/AVX-512 for the contact
# loop); the default build stays generic x86-64 so its binaries run anywhere.
NATIVE_BUILD ?= build-native
bench: deps
	cmake -S . -B $(NATIVE_BUILD) -DCMAKE_BUILD_TYPE=Release -DGRANWAVE_NATIVE=ON $(CMAKE_ARGS)
	cmake --build $(NATIVE_BUILD) -j $(JOBS) --target granwave granwave_bench_kernel
	$(NATIVE_BUILD)/app/granwave bench --json out/bench/bench.json
	$(NATIVE_BUILD)/app/granwave_bench_kernel

# libFuzzer targets of the input validators (tests/fuzz/, clang with ASan + UBSan): the committed
# regression inputs first, then each target for FUZZ_SECONDS on a scratch copy of its corpus.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS = checkpoint_validation packing_text
FUZZ_SOURCES_checkpoint_validation = src/checkpoint_validation.cpp src/parallel.cpp
FUZZ_SOURCES_packing_text = src/packing.cpp
fuzz: deps
	mkdir -p $(FUZZ_BUILD)
	set -e; for t in $(FUZZ_TARGETS); do \
	  case $$t in checkpoint_validation) src="$(FUZZ_SOURCES_checkpoint_validation)";; *) src="$(FUZZ_SOURCES_packing_text)";; esac; \
	  clang++ -std=c++20 -O1 -g -fopenmp=libgomp -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
	    -I. -I/usr/include/eigen3 tests/fuzz/fuzz_$$t.cpp $$src -o $(FUZZ_BUILD)/fuzz_$$t; \
	  mkdir -p $(FUZZ_BUILD)/corpus_$$t tests/fuzz/regressions/$$t; \
	  if [ -n "$$(ls tests/fuzz/regressions/$$t)" ]; then $(FUZZ_BUILD)/fuzz_$$t tests/fuzz/regressions/$$t/*; fi; \
	  (cd $(FUZZ_BUILD) && ./fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 corpus_$$t) 2>&1 | \
	    grep -E '^stat::(number_of_executed_units|average_exec_per_sec)|ERROR|runtime error|Test unit written' | sed "s/^/fuzz_$$t: /"; \
	  if ls $(FUZZ_BUILD)/crash-* $(FUZZ_BUILD)/leak-* $(FUZZ_BUILD)/timeout-* > /dev/null 2>&1; then \
	    echo "fuzz_$$t found a crash: copy it to tests/fuzz/regressions/$$t/ and fix it"; exit 1; fi; \
	done

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

# Fails (listing the files) when a C++ file differs from .clang-format (CI runs it).
format-check: deps
	clang-format --dry-run --Werror $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(NATIVE_BUILD) build-asan $(FUZZ_BUILD)
