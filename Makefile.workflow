# dembreak's reproducible DAG (DESIGN §1, §2). Usage:
#   make -f Makefile.workflow              # install what is missing, build, run the demo end to end
#   make -f Makefile.workflow -j2          # the same, two impact cases at a time
#   make -f Makefile.workflow test         # install, build, run the test suite (what CI runs)
#   make -f Makefile.workflow SCENE=paper-80mm
#   make -f Makefile.workflow case V=40 A=60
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

.PHONY: all build deps test test-slow asan clean pipeline sweep figures report case master-curve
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
build: deps
	@test -f $(BUILD)/CMakeCache.txt || cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j$(JOBS) >$(BUILD)/build.log 2>&1 || { cat $(BUILD)/build.log; echo "build failed (log: $(BUILD)/build.log)" >&2; exit 1; }
	@grep -E 'warning:' $(BUILD)/build.log || true

test: build
	cd $(BUILD) && ctest -LE slow --output-on-failure -j$(JOBS)

test-slow: build
	cd $(BUILD) && ctest -L slow --output-on-failure

asan: deps
	cmake --preset asan >/dev/null
	cmake --build build-asan -j$(JOBS) | grep -E 'warning|error' || true
	ctest --preset asan -j$(JOBS) --output-on-failure

include pipelines/pipeline.mk
include pipelines/convergence.mk
include pipelines/calibration.mk

clean:
	rm -rf $(RESULTS)
