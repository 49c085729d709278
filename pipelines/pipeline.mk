# The DAG of files (docs/workflow.md), included by Makefile.workflow, which sets SCENE, SCENE_FILE,
# RESULTS, BIN and LAUNCH. scene → packing.h5 → assembly.h5 → per case (v<V>_a<A>/):
# impact.h5 → fragments.h5 → sizes.h5 → psd.json; all psd.json → master-curve.json; → figures/ →
# report.md. Every output depends on the scene file and on the binary of the tool that makes it,
# so editing the scene or rebuilding a tool reruns exactly what it affects. The tools write
# atomically (temporary file renamed on success), so a failed or killed step leaves no target and
# the next make resumes there.

PY    := /usr/bin/python3
PIPE  := pipelines
TIMED := $(PY) $(PIPE)/timed.py
FIG   := $(RESULTS)/figures

# The sweep, from the scene: every impact.velocities × impact.angles_deg (pipelines/sweep.py).
# Read only when this make runs the DAG (the top-level make may run before python3 is installed).
ifeq ($(origin BIN),command line)
RUNS_DAG := $(filter dag-% $(DAG_GOALS) pipeline,$(or $(MAKECMDGOALS),all))
else
RUNS_DAG := $(filter dag-%,$(MAKECMDGOALS))
endif
ifneq ($(RUNS_DAG),)
CASES := $(shell $(PY) $(PIPE)/sweep.py $(SCENE_FILE))
ifneq ($(.SHELLSTATUS),0)
$(error cannot read the sweep of $(SCENE_FILE) (see above))
endif
NORMAL_CASES := $(shell $(PY) $(PIPE)/sweep.py $(SCENE_FILE) --steepest)
endif

case_files = $(foreach c,$(1),$(addprefix $(RESULTS)/$(c)/,impact.h5 fragments.h5 sizes.h5 psd.json))
IMPACTS := $(CASES:%=$(RESULTS)/%/impact.h5)
PSDS    := $(CASES:%=$(RESULTS)/%/psd.json)

# Threads per simulate: the cores divided among the cases make runs at once (-jN: nproc / N, at
# least 1; -j without a limit: 1; no -j: all cores). MAKEFLAGS holds -jN only at recipe time, so
# this is expanded there. Results do not depend on it (DESIGN §2), so it is not a prerequisite.
NPROC := $(shell nproc 2>/dev/null || echo 1)
THREADS ?= $(shell j='$(patsubst -j%,%,$(filter -j%,$(MAKEFLAGS)))'; \
  if [ -n '$(filter -j,$(MAKEFLAGS))' ]; then echo 1; \
  elif [ -z "$$j" ]; then echo $(NPROC); \
  else t=$$(( $(NPROC) / j )); [ $$t -ge 1 ] && echo $$t || echo 1; fi)

.PHONY: dag-all dag-sweep dag-master-curve dag-figures dag-report dag-case

dag-all: dag-report
dag-sweep: $(call case_files,$(CASES))
dag-master-curve: $(RESULTS)/master-curve.json
dag-report: $(RESULTS)/report.md

# One case, in or outside the scene's sweep: make -f Makefile.workflow case V=40 A=60.
ifneq ($(filter dag-case,$(MAKECMDGOALS))$(if $(filter command line,$(origin BIN)),$(filter case,$(MAKECMDGOALS))),)
ifeq ($(and $(V),$(A)),)
$(error case: give the impact speed and angle, e.g. make -f Makefile.workflow case V=40 A=60)
endif
dag-case: $(call case_files,v$(V)_a$(A))
endif

# A missing tool: say how to get it (an existing binary has no prerequisites, so it is up to date).
$(BIN)/%:
	@echo "Makefile.workflow: missing tool $@: build it with make -f Makefile.workflow build" >&2; exit 1

$(RESULTS) $(FIG):
	@mkdir -p $@

$(RESULTS)/packing.h5: $(SCENE_FILE) $(BIN)/pack | $(RESULTS)
	@$(TIMED) $@ $(LAUNCH) $(BIN)/pack $(SCENE_FILE) -o $@

$(RESULTS)/assembly.h5: $(SCENE_FILE) $(RESULTS)/packing.h5 $(BIN)/bond
	@$(TIMED) $@ $(LAUNCH) $(BIN)/bond $(SCENE_FILE) $(RESULTS)/packing.h5 -o $@

# --- one impact case: v<V>_a<A>/ (the stem of these pattern rules is "<V>_a<A>") ---
case_velocity = $(firstword $(subst _a, ,$*))
case_angle    = $(lastword $(subst _a, ,$*))

$(RESULTS)/v%/impact.h5: $(SCENE_FILE) $(RESULTS)/assembly.h5 $(BIN)/simulate
	@mkdir -p $(@D)
	@$(TIMED) $@ $(LAUNCH) $(BIN)/simulate $(SCENE_FILE) $(RESULTS)/assembly.h5 \
	  --velocity $(case_velocity) --angle $(case_angle) --threads $(THREADS) -o $@

$(RESULTS)/v%/fragments.h5: $(SCENE_FILE) $(RESULTS)/v%/impact.h5 $(BIN)/label-fragments
	@$(TIMED) $@ $(LAUNCH) $(BIN)/label-fragments $(@D)/impact.h5 -o $@

$(RESULTS)/v%/sizes.h5: $(SCENE_FILE) $(RESULTS)/v%/impact.h5 $(RESULTS)/v%/fragments.h5 $(BIN)/fit-ellipsoid
	@$(TIMED) $@ $(LAUNCH) $(BIN)/fit-ellipsoid $(@D)/impact.h5 $(@D)/fragments.h5 -o $@

$(RESULTS)/v%/psd.json: $(SCENE_FILE) $(RESULTS)/v%/impact.h5 $(RESULTS)/v%/fragments.h5 $(RESULTS)/v%/sizes.h5 \
                        $(BIN)/size-distribution
	@$(TIMED) $@ $(LAUNCH) $(BIN)/size-distribution $(@D)/impact.h5 $(@D)/fragments.h5 $(@D)/sizes.h5 -o $@

# --- the sweep: the master curve (Eq. 26 on v_eq of Eq. 25) and its figure (paper Fig. 20) ---
$(RESULTS)/master-curve.json $(FIG)/fig20_master_curve.png $(FIG)/fig20_master_curve.svg &: $(SCENE_FILE) $(PSDS) \
                                                        $(BIN)/fit-master-curve | $(FIG)
	@$(TIMED) $(RESULTS)/master-curve.json $(LAUNCH) $(BIN)/fit-master-curve $(PSDS) \
	  -o $(RESULTS)/master-curve.json --plot $(FIG)/fig20_master_curve.png --plot $(FIG)/fig20_master_curve.svg

include $(PIPE)/figures.mk
include $(PIPE)/report.mk
