# dembreak's reproducible DAG (docs/workflow.md; docs/architecture.md, "Data path of each tool").
# Usage:
#   make -f Makefile.workflow              # install what is missing, build, run the demo end to end
#   make -f Makefile.workflow -j2          # the same, two impact cases at a time
#   make -f Makefile.workflow test         # install, build, run the test suite (what CI runs)
#   make -f Makefile.workflow SCENE=paper-80mm
#   make -f Makefile.workflow SEEDS="1 2 3"  # one body per seed, statistics over the seeds
#   make -f Makefile.workflow case V=40 A=60
#   make -f Makefile.workflow slurm SEEDS="1 2 3"  # the sweep as SLURM jobs (docs/cluster.md)
# Targets, variables and the results layout: docs/workflow.md. Every output is written atomically
# by its tool, so an interrupted run resumes where it stopped.

SCENE   ?= demo
BUILD   ?= build
BIN     := $(BUILD)/bin
RESULTS ?= results/$(SCENE)
SCENE_FILE := data/scenes/$(SCENE).json
LAUNCH  ?=
JOBS    ?= 2
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release $(if $(CI),-DDEMBREAK_WERROR=ON,)

# SEEDS (docs/workflow.md, "Seeds"): distinct positive integers; checked here, before any build.
ifneq ($(origin SEEDS),undefined)
ifeq ($(strip $(SEEDS)),)
$(error SEEDS: empty: give one or more positive integers, e.g. SEEDS="1 2 3", or leave SEEDS out for the scene's own seed)
endif
seeds_bad := $(shell printf '%s\n' $(SEEDS) | grep -Evx '[1-9][0-9]{0,17}')
ifneq ($(strip $(seeds_bad)),)
$(error SEEDS: must be positive integers (1 to 18 digits, no sign or leading zero), got "$(SEEDS)": not one: $(strip $(seeds_bad)))
endif
ifneq ($(words $(SEEDS)),$(words $(sort $(SEEDS))))
$(error SEEDS: a seed is given twice, got "$(SEEDS)")
endif
endif

.PHONY: all build deps test test-slow test-slurm asan fuzz-smoke clean pipeline sweep figures report case master-curve slurm
.DELETE_ON_ERROR:

# The DAG targets first build the tools, then run the DAG in a second make, so that the DAG sees
# the binaries' real mtimes. BIN=DIR on the command line takes the tools from DIR and skips the
# build (the e2e test runs the DAG with the tools of its own build directory).
DAG_GOALS := all sweep figures report case master-curve
ifeq ($(origin BIN),command line)
$(DAG_GOALS): %: dag-%
else
$(DAG_GOALS): build
	@$(MAKE) --no-print-directory -f Makefile.workflow dag-$@ SCENE=$(SCENE)
endif
pipeline: all

deps:
	@scripts/install-deps

# The tools are part of the DAG: cmake only relinks what changed, so their mtimes drive reruns.
# cmake is (re)configured when there is no cache yet or when a -DKEY=VALUE of CMAKE_FLAGS differs
# from the cached value, so CI's -DDEMBREAK_WERROR=ON also applies to an existing build folder.
build: deps
	@need=; test -f $(BUILD)/CMakeCache.txt || need=1; \
	for f in $(CMAKE_FLAGS); do case $$f in -D*=*) kv=$${f#-D}; k=$${kv%%=*}; k=$${k%%:*}; v=$${kv#*=}; \
	  [ -n "$$need" ] || grep -qx "$$k:[A-Z]*=$$v" $(BUILD)/CMakeCache.txt || need=1;; esac; done; \
	if [ -n "$$need" ]; then cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null || exit 1; fi
	@cmake --build $(BUILD) -j$(JOBS) >$(BUILD)/build.log 2>&1 || { cat $(BUILD)/build.log; echo "build failed (log: $(BUILD)/build.log)" >&2; exit 1; }
	@grep -E 'warning:' $(BUILD)/build.log || true

test: build
	cd $(BUILD) && ctest -LE slow --output-on-failure -j$(JOBS)

test-slow: build
	cd $(BUILD) && ctest -L slow --output-on-failure

# The single-node SLURM test (tests/e2e/slurm/cluster.sh: root, slurm-wlm and munge; a few minutes).
test-slurm: build
	bash tests/e2e/slurm/cluster.sh $(BIN) $(CURDIR)

# The sweep as SLURM jobs (docs/cluster.md): build here (unless BIN is given), then submit the
# bodies and the runs still to make as job arrays and the analysis after them (pipelines/slurm.py).
# SBATCH: sbatch options of every job (e.g. --partition=… --account=…); SBATCH_BODY, SBATCH_CASE,
# SBATCH_ANALYSIS: of one kind of job; SLURM_WAIT=1: wait for the jobs and fail unless all completed;
# SLURM_DRY_RUN=1: print the sbatch commands, submit nothing.
SBATCH ?=
SBATCH_BODY ?=
SBATCH_CASE ?=
SBATCH_ANALYSIS ?=
SLURM_WAIT ?=
SLURM_DRY_RUN ?=
slurm: $(if $(filter command line,$(origin BIN)),,build)
	@/usr/bin/python3 pipelines/slurm.py $(if $(SLURM_WAIT),--wait) $(if $(SLURM_DRY_RUN),--dry-run) --all '$(SBATCH)' --body '$(SBATCH_BODY)' \
	  --case '$(SBATCH_CASE)' --analysis '$(SBATCH_ANALYSIS)' -- SCENE=$(SCENE) SCENE_FILE=$(SCENE_FILE) \
	  RESULTS=$(RESULTS) BIN=$(abspath $(BIN)) $(if $(filter command line environment,$(origin SEEDS)),'SEEDS=$(SEEDS)') \
	  THREADS=$(if $(filter command line,$(origin THREADS)),$(THREADS),1)

asan: deps
	cmake --preset asan >/dev/null
	cmake --build build-asan -j$(JOBS) | grep -E 'warning|error' || true
	ctest --preset asan -j$(JOBS) --output-on-failure

# libFuzzer smoke run of every reader harness (tests/fuzz; docs/testing.md, "Fuzzing"): a clang
# ASan+UBSan build in build-fuzz/, then a fixed-seed run of each harness from its seeds (CTest
# label fuzz; nothing timed but a 5-s hang limit).
fuzz-smoke: deps
	JOBS=$(JOBS) scripts/fuzz-smoke

include pipelines/pipeline.mk
include pipelines/convergence.mk
include pipelines/calibration.mk

clean:
	rm -rf $(RESULTS)
