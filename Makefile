# Thin driver: reads the machine settings from Makefile.inc and drives CMake in build/.
include Makefile.inc

BUILD      ?= build
CMAKE_ARGS  = -DCMAKE_CXX_COMPILER=$(CXX) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) \
              -DINTRUDERMD_OPTFLAGS="$(OPTFLAGS)" -DINTRUDERMD_ARCHFLAGS="$(ARCHFLAGS)" \
              -DINTRUDERMD_BUILD_TESTS=$(BUILD_TESTS) -DINTRUDERMD_BUILD_BENCHMARKS=$(BUILD_BENCHMARKS) \
              $(if $(WERROR),-DINTRUDERMD_WERROR=$(WERROR))
# Warnings are errors in `make test` (CI), not in a user's first `make build`: another compiler may
# warn about what this one does not, and that must not stop a build. Other targets keep what the
# build directory has (after `make test`, on), because a change of flags recompiles every file:
# `make test` then `make run` would otherwise build the program twice. `WERROR=OFF make build`
# turns it off.
WERROR     ?=
NTHREADS    = $(if $(filter 0,$(THREADS)),$(shell nproc),$(THREADS))

.PHONY: all deps lint-deps figure-deps configure build test validate check-bits run figures results results-quick bench probe-layouts probe-regions bench-splits bench-wait bench-lammps accuracy accuracy-errors accuracy-cost stability asan tsan clean slurm-test

all: build

# Best effort: without root or without Debian the installer says what is missing and the build
# goes on with what the machine has; CMake names any library it then cannot find.
deps:
	@bash tools/install_deps.sh --best-effort

# The formatter and the static analyser that `make test` runs (tests format and tidy).
lint-deps:
	@bash tools/install_deps.sh --best-effort lint

# gnuplot and its font, for the figure tests of `make test` (FigureFiles, Figures), which skip
# without it.
figure-deps:
	@bash tools/install_deps.sh --best-effort figures

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_ARGS) > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Unit tests: the physics guards, minutes not hours.
test validate asan: BUILD_TESTS = ON
test: WERROR = ON
test: lint-deps figure-deps build
	@cd $(BUILD) && OMP_NUM_THREADS=$(NTHREADS) ctest --output-on-failure -LE validation

# Long physics validations (statistical tests over long runs).
validate: build
	@cd $(BUILD) && OMP_NUM_THREADS=$(NTHREADS) ctest --output-on-failure -L validation

# Job arrays on a real Slurm: starts a one-node cluster here (root; Debian slurm-wlm and munge),
# runs a 2 x 2 sweep through it with one task stopped by SIGTERM and requeued, and compares the
# merge with a local run; a few minutes, log in $(BUILD)/slurm-test.log. Not part of `make test`.
slurm-test: build
	@bash tools/slurm/slurm_test.sh $(BUILD)/intrudermd $(CURDIR)/$(BUILD)/slurm-test.log

# Bit-identity against a reference commit (tools/check_bits.sh, docs/design/bit_identity.md):
# the same short cases run with its binary and with this build, final states and series compared.
check-bits: build
	@[ -n "$(REF)" ] || { echo "make check-bits: name the reference commit, REF=<commit>"; exit 2; }
	@CXX="$(CXX)" OPTFLAGS="$(OPTFLAGS)" ARCHFLAGS="$(ARCHFLAGS)" JOBS="$(JOBS)" \
	    bash tools/check_bits.sh $(REF) $(BUILD)/intrudermd

run: build
	@OMP_NUM_THREADS=$(NTHREADS) $(BUILD)/intrudermd run --out runs/default --force

# The paper's figures from the sweeps in RUNS (tables, gnuplot scripts, PNGs when gnuplot is
# installed: tools/install_deps.sh figures, attempted here, not needed by `make test`).
RUNS   ?= runs/sweeps
FIGDIR ?= figures
figures: build
	@bash tools/install_deps.sh figures || echo "make figures: no gnuplot; tables and scripts only"
	@$(BUILD)/intrudermd figures $(filter-out $(RUNS)/prepared,$(wildcard $(RUNS)/*)) --out $(FIGDIR)

# Copy the small result files of the sweeps in RUNS into RESULTS and regenerate the analysis and
# figures there (data/results/REPORT.md reads them). results-quick does the same for the two-hour
# set (SET=quick tools/run_reduced_sweeps.sh: runs/quick -> data/results/quick).
RESULTS ?= data/results
results: build
	@bash tools/install_deps.sh figures || echo "make results: no gnuplot; tables and scripts only"
	@bash tools/collect_results.sh $(BUILD)/intrudermd $(RUNS) $(RESULTS)

results-quick:
	@$(MAKE) --no-print-directory results RUNS=runs/quick RESULTS=data/results/quick

# BENCH_FILTER picks cases (a regex), e.g. '^step/(full|elastic)/' for the thread-scaling ones alone.
BENCH_FILTER ?= .
bench: BUILD_BENCHMARKS = ON
bench: build
	@OMP_NUM_THREADS=$(NTHREADS) $(BUILD)/bench/intrudermd_bench --benchmark_repetitions=5 \
	    --benchmark_filter='$(BENCH_FILTER)' \
	    --benchmark_report_aggregates_only=true --benchmark_out=$(BUILD)/bench.json \
	    --benchmark_out_format=json
	@python3 tools/thread_scaling.py $(BUILD)/bench.json bench/results/thread_scaling.md

# The storage-layout probes of issue 21 (bench/probe_layouts.sh): tables in bench/results/
# (layouts_l2_halves.tsv, layouts_engine.tsv, omp_sync_count.tsv); PASSES=20 PROBE_OUT=<dir> checks
# that they run without touching bench/results/.
PASSES ?= 3000
probe-layouts: BUILD_BENCHMARKS = ON
probe-layouts: build
	@bash bench/probe_layouts.sh $(BUILD) $(PASSES) $(or $(PROBE_OUT),bench/results)

# The regions of a step timed thread by thread and the per-phase model drawn from them
# (bench/probe_regions.sh: omp_region_times.tsv, omp_region_model.md in bench/results/; ROUNDS
# rounds, default 5, and their medians); STEPS=20 ROUNDS=1 PROBE_OUT=<dir> checks that it runs
# without touching bench/results/.
STEPS ?= 1000
probe-regions: BUILD_BENCHMARKS = ON
probe-regions: build
	@bash bench/probe_regions.sh $(BUILD) $(STEPS) $(or $(PROBE_OUT),bench/results) $(or $(ROUNDS),5)

# Seeds per hour for every split of the cores between seeds and threads, 4 seeds of 4 time units
# of the paper's k = 3 scenes from one prepared state (bench/ensemble_splits.sh; about 15 minutes
# on 2 quiet cores; bench/results/ensemble_splits.csv, docs/performance.md).
bench-splits: build
	@bash bench/ensemble_splits.sh $(BUILD)/intrudermd $(or $(ROUNDS),3)

# One seed on 1 and 2 threads under libgomp's default wait and OMP_WAIT_POLICY=passive, whole runs
# at the paper's N (bench/wait_policy.sh; about 4 minutes on 2 quiet cores; bench/RESULTS.md).
bench-wait: build
	@bash bench/wait_policy.sh $(BUILD)/intrudermd $(or $(ROUNDS),3)

# IntruderMD against LAMMPS on the same system (installs Debian's lammps and openmpi as root);
# 10-20 minutes on 2 cores (longer when the machine is busy), table in bench/RESULTS_lammps.md.
bench-lammps: build
	@INTRUDERMD=$(BUILD)/intrudermd bash bench/vs_lammps.sh

# The accuracy study (issue 22, docs/design/accuracy.md), in two stages and the answer, into
# data/accuracy/. accuracy-errors: the errors of V_s, T_s and the elastic energy drift against
# dt and the step guard, paired seeds, deterministic (any load; resumable: a rerun skips what is
# done). accuracy-cost: timings only, refused above a 1-minute load of 0.5 (COST_FLAGS=--force to
# time anyway). accuracy: both, then the table and the figure (gnuplot-nox, installed here as
# root, not by `make deps`: only the figure needs it).
ACCURACY_PY    ?= /usr/bin/python3
ACCURACY_NICE  ?= 0
ACCURACY_JOBS  ?= $(shell nproc)
COST_FLAGS     ?=
accuracy-errors: build
	@$(ACCURACY_PY) tools/accuracy/errors.py --bin $(BUILD)/intrudermd --out data/accuracy \
	    --work runs/accuracy/errors --nice $(ACCURACY_NICE) --jobs $(ACCURACY_JOBS) --log runs/accuracy/errors.log

accuracy-cost: build
	@$(ACCURACY_PY) tools/accuracy/cost.py --bin $(BUILD)/intrudermd --out data/accuracy \
	    --work runs/accuracy/cost --errors-work runs/accuracy/errors $(COST_FLAGS)

# The stages one after the other (the timings must not share the machine with the error runs).
accuracy: build
	@$(MAKE) --no-print-directory accuracy-errors
	@$(MAKE) --no-print-directory accuracy-cost
	@command -v gnuplot > /dev/null || { [ "$$(id -u)" -eq 0 ] && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq gnuplot-nox; } \
	    || { echo "make accuracy: the figure needs gnuplot: apt-get install -y gnuplot-nox"; exit 1; }
	@$(ACCURACY_PY) tools/accuracy/table.py --out data/accuracy

# Where the fixed step dt = 0.0005 breaks (issue 5): table in data/stability/.
stability: build
	@python3 tools/stability_scan.py --bin $(BUILD)/intrudermd --out data/stability --work runs/stability

# Sanitizer builds run the unit tests (OpenMP runtime noise is suppressed for tsan).
asan: deps
	@cmake -S . -B build-asan $(CMAKE_ARGS) -DCMAKE_BUILD_TYPE=Debug -DINTRUDERMD_SANITIZE=address,undefined > /dev/null
	@cmake --build build-asan -j $(JOBS)
	@cd build-asan && ctest --output-on-failure -LE "validation|heavy"

# ThreadSanitizer needs an OpenMP runtime it can see into: GCC's libgomp is not instrumented
# (every barrier reads as a race), so tsan builds with clang and LLVM's libomp plus its Archer
# tool (Debian clang-14, libomp-14-dev).
ARCHER ?= /usr/lib/llvm-14/lib/libarcher.so
tsan: deps
	@command -v clang++ > /dev/null && [ -f $(ARCHER) ] || { echo "make tsan needs clang++ and $(ARCHER): apt-get install -y clang-14 libomp-14-dev"; exit 1; }
	@cmake -S . -B build-tsan -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	    -DINTRUDERMD_SANITIZE=thread -DINTRUDERMD_ARCHFLAGS="$(ARCHFLAGS)" > /dev/null
	@cmake --build build-tsan -j $(JOBS)
	@cd build-tsan && OMP_TOOL_LIBRARIES=$(ARCHER) TSAN_OPTIONS="ignore_noninstrumented_modules=1" \
	    OMP_NUM_THREADS=2 ctest --output-on-failure -LE "validation|heavy"

clean:
	rm -rf $(BUILD) build-asan build-tsan
