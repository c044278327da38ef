# Thin wrapper: set-up, configure, build, verify, test.  See README.md.
BUILD ?= build
JOBS  ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=
# CI (CI=true) builds with warnings as errors, as DESIGN.md asks, and fails
# the symbolic anchors when SymPy is missing instead of skipping them.
ifeq ($(CI),true)
CMAKE_ARGS += -DNHDIFF_WERROR=ON -DNHDIFF_REQUIRE_SYMPY=ON
endif

.PHONY: all deps configure build verify test report bench orders mutants sanitize compile-time clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

verify: build
	$(BUILD)/nhdiff verify

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

report: build
	$(BUILD)/nhdiff report --out papers

bench: build
	$(BUILD)/bench/bench_engine --performance-md=papers/performance.md
	$(BUILD)/bench/work_precision --out papers/work_precision.md --png papers/figures/work_precision.png
	$(BUILD)/bench/nhdiff_bench
	$(BUILD)/bench/bench_cbm --append-md=papers/performance.md

orders: build
	$(BUILD)/bench/orders --out papers/orders.md

# Mutation testing (issue #8 item 2): builds the instrumented program once in
# build-mutants/ (NHDIFF_MUTANTS=ON, never installed), runs the quick claims
# with no mutant and under each mutant of verify/mutants/mutants.tsv, writes
# papers/mutants.md; fails when a mutant survives.  Not part of CI.
# --two-stage: the slow claims run only under mutants the others miss (a
# survivor is still declared only after every claim ran); MUTANT_ARGS= runs
# every claim under every mutant.
MUTANT_JOBS ?= 2
MUTANT_ARGS ?= --two-stage
mutants: deps
	/usr/bin/env python3 scripts/mutants.py --jobs $(MUTANT_JOBS) --build-jobs $(JOBS) $(MUTANT_ARGS)

# AddressSanitizer + UndefinedBehaviorSanitizer on the unit tests and quick
# claims, in build-sanitize/ (target-scoped flags, -O1 -g); writes
# papers/sanitize.md and fails on any report.  Not part of CI.
sanitize: deps
	JOBS=$(JOBS) bash scripts/sanitize.sh

# Compile time and peak memory of a user's program (examples/user_system.cpp)
# against the installed package (issue 21 item 5); a measurement, not a test.
compile-time: build
	bash scripts/compile-time.sh $(BUILD)

clean:
	rm -rf $(BUILD)
