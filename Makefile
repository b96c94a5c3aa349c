# make run  : install missing Debian packages, build, run the default scenario, plot it
# make test : install missing Debian packages, build, run the whole test suite
# make fuzz : the input readers under libFuzzer (clang), FUZZ_SECONDS each
SHELL := /bin/bash
BUILD ?= build
JOBS ?= $(shell nproc)
SCENARIO ?= scenarios/quickstart.toml
RESULT ?= results/quickstart.h5
PYTHON := /usr/bin/python3

DEB_PACKAGES := build-essential cmake git pkg-config libeigen3-dev libsundials-dev libboost-dev \
  libhdf5-dev catch2 libtomlplusplus-dev libcli11-dev libspdlog-dev libfmt-dev \
  python3-h5py python3-matplotlib python3-xarray python3-h5netcdf

# Only make fuzz needs these (clang with libFuzzer and its sanitizer runtimes, clang's OpenMP).
FUZZ_DEB_PACKAGES := clang libclang-rt-14-dev libomp-dev

.PHONY: run test test-sanitize build deps fuzz-deps fuzz bench clean

# $(call install_missing,packages): installs those of the Debian packages not yet installed.
define install_missing
	@missing=$$(for p in $(1); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing missing Debian packages: $$missing"; \
	  if [ "$$(id -u)" != 0 ]; then echo "error: run as root (or install: $$missing)"; exit 1; fi; \
	  DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi
endef

deps:
	$(call install_missing,$(DEB_PACKAGES))

fuzz-deps:
	$(call install_missing,$(FUZZ_DEB_PACKAGES))

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j$(JOBS)

run: build
	$(BUILD)/fjord run $(SCENARIO) --out $(RESULT)
	$(PYTHON) tools/plot_run.py $(RESULT)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# The suite built with AddressSanitizer and UndefinedBehaviorSanitizer
# (optimised, with debug information, in build-sanitize/). A sanitizer report
# fails the test that triggered it. TESTS=regex runs a subset.
SANITIZE_BUILD ?= build-sanitize
test-sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFJORD_SANITIZE=address,undefined
	cmake --build $(SANITIZE_BUILD) -j$(JOBS)
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j$(JOBS) $(if $(TESTS),-R '$(TESTS)')

# The input readers under libFuzzer with ASan and UBSan (clang, in
# build-fuzz/): each fuzzer in turn runs FUZZ_SECONDS on fuzz/corpus/<target>/,
# which keeps what it finds, minimised afterwards; the summary gives each
# target's executions. A finding fails make fuzz; its input is in
# build-fuzz/fuzz/artifacts/ (fuzz/FINDINGS.md: what was found so far).
# FUZZ_TARGETS=name... runs a subset.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 600
FUZZ_TARGETS ?= scenario liggghts state_file
fuzz: deps fuzz-deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFJORD_FUZZ=ON
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	fuzz/run_fuzzers.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

bench: build
	$(BUILD)/fjord bench --scene ../shared/data/fjordbond_lgberg_mbtr0_dmax10.init --threads 1 --steps 100000
	$(BUILD)/fjord bench --scene ../shared/data/fjordbond_lgberg_mbtr0_dmax10.init --threads 2 --steps 100000

clean:
	rm -rf $(BUILD)
