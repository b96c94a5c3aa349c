# make run  : install missing Debian packages, build, run the default scenario, plot it
# make test : install missing Debian packages, build, run the whole test suite
# make fuzz : the input readers under libFuzzer (clang), FUZZ_SECONDS each
# make test-cluster : fjord sweep --slurm on a one-node SLURM cluster on localhost (root; not in make test)
SHELL := /bin/bash
BUILD ?= build
JOBS ?= $(shell nproc)
SCENARIO ?= scenarios/quickstart.toml
RESULT ?= results/quickstart.h5
PYTHON := /usr/bin/python3
# The input readers with a fuzz target and a corpus (fuzz/CMakeLists.txt).
FUZZ_READERS := scenario liggghts state_file checkpoint

DEB_PACKAGES := build-essential cmake git pkg-config libeigen3-dev libsundials-dev libboost-dev \
  libhdf5-dev catch2 libtomlplusplus-dev libcli11-dev libspdlog-dev libfmt-dev \
  python3-h5py python3-matplotlib python3-xarray python3-h5netcdf

# The ThreadSanitizer run of make test-sanitize only: clang, LLVM's OpenMP
# runtime (libomp, with its TSan tool Archer) and clang's sanitizer runtimes.
LLVM_VERSION ?= 14
TSAN_PACKAGES := clang-$(LLVM_VERSION) libomp-$(LLVM_VERSION)-dev libclang-rt-$(LLVM_VERSION)-dev

# Only make fuzz needs these (clang with libFuzzer and its sanitizer runtimes, clang's OpenMP).
FUZZ_DEB_PACKAGES := clang libclang-rt-14-dev libomp-dev

.PHONY: run test test-sanitize build deps deps-tsan fuzz-deps fuzz bench clean test-cluster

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

deps-tsan: deps
	$(call install_missing,$(TSAN_PACKAGES))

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
# fails the test that triggered it. TESTS=regex runs a subset, SANITIZE_SKIP=regex
# leaves tests out, SANITIZE_SPEC=<Catch test spec> limits the tests to those
# it selects (CI: SANITIZE_SPEC='~[long]' leaves out the tests tagged [long],
# each over 4 s in a Release build and minutes under the sanitizers), and
# SANITIZE_PROGRAMS='config io ...' builds and runs only those test programs
# (tests/<name>/; fuzz = the corpus replays), empty = all.
# Then the threaded DEM tests (Catch tag [threads]: the DEM on two threads;
# TSAN_TESTS=<Catch test spec> for others) of the programs TSAN_PROGRAMS
# names (melange coupling) under ThreadSanitizer, built with
# clang and LLVM's libomp in build-tsan/: GCC's libgomp is not instrumented,
# so TSan would take its barriers for races; libomp's tool Archer
# (OMP_TOOL_LIBRARIES) tells TSan about OpenMP's synchronisation. Any report
# stops the run; tests/tsan.supp holds the one suppression (a false positive
# inside libomp, explained there).
SANITIZE_BUILD ?= build-sanitize
TSAN_BUILD ?= build-tsan
TSAN_TESTS ?= [threads]
TSAN_PROGRAMS ?= melange coupling
SANITIZE_PROGRAMS ?=
empty :=
space := $(empty) $(empty)
# The build targets of SANITIZE_PROGRAMS, and the ctest label expression selecting their tests.
sanitize_targets = $(foreach p,$(SANITIZE_PROGRAMS),$(if $(filter fuzz,$(p)),$(addprefix fjord_fuzz_replay_,$(FUZZ_READERS)),fjord_tests_$(p)))
sanitize_labels = ^($(subst $(space),|,$(strip $(SANITIZE_PROGRAMS))))$$
test-sanitize: deps deps-tsan
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFJORD_SANITIZE=address,undefined \
	  -DFJORD_TEST_SPEC='$(SANITIZE_SPEC)'
	cmake --build $(SANITIZE_BUILD) -j$(JOBS) $(if $(SANITIZE_PROGRAMS),--target $(sanitize_targets))
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j$(JOBS) $(if $(SANITIZE_PROGRAMS),-L '$(sanitize_labels)') \
	  $(if $(TESTS),-R '$(TESTS)') $(if $(SANITIZE_SKIP),-E '$(SANITIZE_SKIP)')
	cmake -S . -B $(TSAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFJORD_SANITIZE=thread \
	  -DCMAKE_C_COMPILER=clang-$(LLVM_VERSION) -DCMAKE_CXX_COMPILER=clang++-$(LLVM_VERSION)
	cmake --build $(TSAN_BUILD) -j$(JOBS) --target $(addprefix fjord_tests_,$(TSAN_PROGRAMS))
	cd $(TSAN_BUILD) && archer=$$(sed -n 's/^FJORD_ARCHER:FILEPATH=//p' CMakeCache.txt) && \
	  for t in $(TSAN_PROGRAMS); do \
	    OMP_TOOL_LIBRARIES=$$archer ARCHER_OPTIONS=verbose=1 \
	    TSAN_OPTIONS=halt_on_error=1:suppressions=$(CURDIR)/tests/tsan.supp \
	    ./tests/fjord_tests_$$t '$(TSAN_TESTS)' || exit 1; \
	  done

# The input readers under libFuzzer with ASan and UBSan (clang, in
# build-fuzz/): each fuzzer in turn runs FUZZ_SECONDS on fuzz/corpus/<target>/,
# which keeps what it finds, minimised afterwards; the summary gives each
# target's executions. A finding fails make fuzz; its input is in
# build-fuzz/fuzz/artifacts/ (fuzz/FINDINGS.md: what was found so far).
# FUZZ_TARGETS=name... runs a subset.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 600
FUZZ_TARGETS ?= $(FUZZ_READERS)
fuzz: deps fuzz-deps
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFJORD_FUZZ=ON
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	fuzz/run_fuzzers.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# fjord sweep --slurm on a real cluster: installs slurm-wlm and munge when
# missing, builds only the program, then tools/test_cluster.sh starts
# munged, slurmctld and slurmd on localhost (a generated key and slurm.conf
# under a temporary directory, no cgroups), runs a 4-member sweep of a short
# quickstart as a job array (one task stopped by SIGTERM to check the
# checkpoint, requeue and resume), collects and checks the table, and stops
# the daemons it started.
CLUSTER_DEB_PACKAGES := slurm-wlm munge
test-cluster: deps
	$(call install_missing,$(CLUSTER_DEB_PACKAGES))
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j$(JOBS) --target fjord
	tools/test_cluster.sh $(BUILD)/fjord

bench: build
	$(BUILD)/fjord bench --scene ../shared/data/fjordbond_lgberg_mbtr0_dmax10.init --threads 1 --steps 100000
	$(BUILD)/fjord bench --scene ../shared/data/fjordbond_lgberg_mbtr0_dmax10.init --threads 2 --steps 100000

clean:
	rm -rf $(BUILD)
