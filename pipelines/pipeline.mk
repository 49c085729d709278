# The DAG of files (docs/workflow.md), included by Makefile.workflow, which sets SCENE, SCENE_FILE,
# RESULTS, BIN, LAUNCH and SEEDS. One body per seed (docs/workflow.md, "Seeds"): scene →
# packing.h5 → assembly.h5 → per case (v<V>_a<A>/): impact.h5 → fragments.h5 → sizes.h5 →
# psd.json. The scene's own seed (assembly.seed) has its body at the top of $(RESULTS), every other
# seed S under $(RESULTS)/seed<S>/ with the same layout. All psd.json of all seeds →
# statistics.json (per-case statistics over the seeds, the master curve of every run with
# master-curve.json, its intervals over the seeds) → figures/ → report.md. Every output depends on
# the scene file and on the binary of the tool that makes it, so editing the scene or rebuilding a
# tool reruns exactly what it affects. The tools write atomically (temporary file renamed on
# success), so a failed or killed step leaves no target and the next make resumes there.

PY    := /usr/bin/python3
PIPE  := pipelines
TIMED := $(PY) $(PIPE)/timed.py
FIG   := $(RESULTS)/figures

# The sweep, from the scene: every impact.velocities × impact.angles_deg (pipelines/sweep.py).
# Read only when this make runs the DAG (the top-level make may run before python3 is installed):
# with BIN on the command line for every goal but the non-DAG ones (a file of the DAG too, as the
# SLURM tasks ask for: pipelines/slurm-task.sh).
NON_DAG_GOALS := build deps test test-slow test-slurm asan clean slurm convergence dag-convergence
ifeq ($(origin BIN),command line)
RUNS_DAG := $(filter-out $(NON_DAG_GOALS),$(or $(MAKECMDGOALS),all))
else
RUNS_DAG := $(filter dag-%,$(MAKECMDGOALS))
endif
ifneq ($(RUNS_DAG),)
CASES := $(shell $(PY) $(PIPE)/sweep.py $(SCENE_FILE))
ifneq ($(.SHELLSTATUS),0)
$(error cannot read the sweep of $(SCENE_FILE) (see above))
endif
NORMAL_CASES := $(shell $(PY) $(PIPE)/sweep.py $(SCENE_FILE) --steepest)
# Figs 6 and 8 (pipelines/figures.mk): the normal impacts at the slowest and fastest speed, and
# every angle at the fastest speed.
EXTREME_NORMAL_CASES := $(shell $(PY) $(PIPE)/sweep.py $(SCENE_FILE) --steepest --extreme-speeds)
FASTEST_CASES := $(shell $(PY) $(PIPE)/sweep.py $(SCENE_FILE) --fastest)
SCENE_SEED := $(shell $(PY) $(PIPE)/sweep.py $(SCENE_FILE) --scene-seed)
ifneq ($(.SHELLSTATUS),0)
$(error cannot read assembly.seed of $(SCENE_FILE) (see above))
endif
endif

# --- seeds: one body (packing and bonds) per seed, every case on every body ---------------------
# SEEDS (checked in Makefile.workflow: distinct positive integers) defaults to the scene's own
# seed, whose body stays at the top of $(RESULTS) as without seeds; seed S ≠ assembly.seed lives in
# $(RESULTS)/seed<S>/ and its tools get --set assembly.seed=S (the packing and the strength scatter
# of docs/scene.md both follow it). Sorted numerically, so the order given does not matter.
SEEDS ?= $(SCENE_SEED)
SEEDS_SORTED := $(if $(RUNS_DAG),$(shell printf '%s\n' $(SEEDS) | sort -n))
seed_dir = $(if $(filter $(SCENE_SEED),$(1)),$(RESULTS),$(RESULTS)/seed$(1))
seed_set = $(if $(filter $(SCENE_SEED),$(1)),,--set assembly.seed=$(1))
BODIES := $(foreach s,$(SEEDS_SORTED),$(call seed_dir,$(s)))
# Figs 5, 6, 8 and 17 (one curve or picture per case, not a statistic) show one body: the scene's seed when it is
# among SEEDS, else the smallest seed.
FIRST_BODY := $(call seed_dir,$(if $(filter $(SCENE_SEED),$(SEEDS_SORTED)),$(SCENE_SEED),$(firstword $(SEEDS_SORTED))))
runs_of = $(foreach c,$(CASES),$(1)/$(c))
RUNS := $(foreach b,$(BODIES),$(call runs_of,$(b)))

# The seed set as a file: the statistics, figures and report depend on it, so that changing SEEDS
# (adding or dropping a seed whose runs are already done) redoes them. Written at parse time, and
# only when it differs, so an unchanged SEEDS leaves everything up to date.
SEEDS_STAMP := $(RESULTS)/seeds.txt
ifneq ($(RUNS_DAG),)
ifneq ($(file < $(SEEDS_STAMP)),$(strip $(SEEDS_SORTED)))
$(shell mkdir -p $(RESULTS) && echo '$(strip $(SEEDS_SORTED))' >$(SEEDS_STAMP).tmp.$$$$ && mv -f $(SEEDS_STAMP).tmp.$$$$ $(SEEDS_STAMP))
endif
endif

case_files = $(foreach r,$(1),$(addprefix $(r)/,impact.h5 fragments.h5 sizes.h5 psd.json))
PSDS    := $(RUNS:%=%/psd.json)

# Threads per simulate: the cores divided among the cases make runs at once (-jN: nproc / N, at
# least 1; -j without a limit: 1; no -j: all cores). MAKEFLAGS holds -jN only at recipe time, so
# this is expanded there. Results do not depend on it (docs/architecture.md, "Conventions":
# determinism), so it is not a prerequisite.
NPROC := $(shell nproc 2>/dev/null || echo 1)
THREADS ?= $(shell j='$(patsubst -j%,%,$(filter -j%,$(MAKEFLAGS)))'; \
  if [ -n '$(filter -j,$(MAKEFLAGS))' ]; then echo 1; \
  elif [ -z "$$j" ]; then echo $(NPROC); \
  else t=$$(( $(NPROC) / j )); [ $$t -ge 1 ] && echo $$t || echo 1; fi)

.PHONY: dag-all dag-sweep dag-master-curve dag-figures dag-report dag-case dag-list

dag-all: dag-report
dag-sweep: $(call case_files,$(RUNS))
dag-master-curve: $(RESULTS)/statistics.json
dag-report: $(RESULTS)/report.md
# The bodies and runs of the sweep, one "body DIR" / "run DIR" a line (for pipelines/slurm.py).
dag-list:
	@printf 'body %s\n' $(BODIES)
	@printf 'run %s\n' $(RUNS)

# One case, in or outside the scene's sweep, on every body: make -f Makefile.workflow case V=40 A=60.
ifneq ($(filter dag-case,$(MAKECMDGOALS))$(if $(filter command line,$(origin BIN)),$(filter case,$(MAKECMDGOALS))),)
ifeq ($(and $(V),$(A)),)
$(error case: give the impact speed and angle, e.g. make -f Makefile.workflow case V=40 A=60)
endif
dag-case: $(call case_files,$(BODIES:%=%/v$(V)_a$(A)))
endif

# A missing tool: say how to get it (an existing binary has no prerequisites, so it is up to date).
$(BIN)/%:
	@echo "Makefile.workflow: missing tool $@: build it with make -f Makefile.workflow build" >&2; exit 1

$(RESULTS) $(FIG):
	@mkdir -p $@

# --- one body and its cases: $(1) its folder, $(2) the tools' --set of its seed -----------------
# The stem of the case rules is "<V>_a<A>" (folder v<V>_a<A>/).
case_velocity = $(firstword $(subst _a, ,$*))
case_angle    = $(lastword $(subst _a, ,$*))

define body_rules
$(1)/packing.h5: $(SCENE_FILE) $(BIN)/pack
	@mkdir -p $$(@D)
	@$$(TIMED) $$@ $$(LAUNCH) $(BIN)/pack $(SCENE_FILE)$(if $(2), $(2)) -o $$@

$(1)/assembly.h5: $(SCENE_FILE) $(1)/packing.h5 $(BIN)/bond
	@$$(TIMED) $$@ $$(LAUNCH) $(BIN)/bond $(SCENE_FILE)$(if $(2), $(2)) $(1)/packing.h5 -o $$@

$(1)/v%/impact.h5: $(SCENE_FILE) $(1)/assembly.h5 $(BIN)/simulate
	@mkdir -p $$(@D)
	@$$(TIMED) $$@ $$(LAUNCH) $(BIN)/simulate $(SCENE_FILE)$(if $(2), $(2)) $(1)/assembly.h5 \
	  --velocity $$(case_velocity) --angle $$(case_angle) --threads $$(THREADS) -o $$@ \
	  --checkpoint $$(@D)/impact.checkpoint.h5

$(1)/v%/fragments.h5: $(SCENE_FILE) $(1)/v%/impact.h5 $(BIN)/label-fragments
	@$$(TIMED) $$@ $$(LAUNCH) $(BIN)/label-fragments $$(@D)/impact.h5 -o $$@

$(1)/v%/sizes.h5: $(SCENE_FILE) $(1)/v%/impact.h5 $(1)/v%/fragments.h5 $(BIN)/fit-ellipsoid
	@$$(TIMED) $$@ $$(LAUNCH) $(BIN)/fit-ellipsoid $$(@D)/impact.h5 $$(@D)/fragments.h5 -o $$@

$(1)/v%/psd.json: $(SCENE_FILE) $(1)/v%/impact.h5 $(1)/v%/fragments.h5 $(1)/v%/sizes.h5 $(BIN)/size-distribution
	@$$(TIMED) $$@ $$(LAUNCH) $(BIN)/size-distribution $$(@D)/impact.h5 $$(@D)/fragments.h5 $$(@D)/sizes.h5 -o $$@
endef
$(eval $(call body_rules,$(RESULTS),))
$(foreach s,$(filter-out $(SCENE_SEED),$(SEEDS_SORTED)),$(eval $(call body_rules,$(RESULTS)/seed$(s),$(call seed_set,$(s)))))

# --- the sweep: statistics over the seeds and the master curve (Eq. 26 on v_eq of Eq. 25) --------
# pipelines/ensemble.py fits every run at once with fit-master-curve (master-curve.json), redoes
# the fit on bootstrap resamples of whole seeds for intervals that include the seed scatter, and
# writes the per-case mean, sd and 95 % interval (statistics.json). A sweep the fit refuses (too few
# cases, nothing broken) gets a statistics.json that says why, and no master-curve.json; the
# figures and the report are still made. The fits are cheap and run here, not through $(LAUNCH).
$(RESULTS)/statistics.json: $(SCENE_FILE) $(SEEDS_STAMP) $(PSDS) $(BIN)/fit-master-curve $(PIPE)/ensemble.py \
                            $(PIPE)/stats.py $(PIPE)/script_io.py
	@$(PY) $(PIPE)/ensemble.py --fit $(BIN)/fit-master-curve --master-curve $(RESULTS)/master-curve.json -o $@ \
	  $(foreach s,$(SEEDS_SORTED),--seed $(s) $(addsuffix /psd.json,$(call runs_of,$(call seed_dir,$(s)))))

include $(PIPE)/figures.mk
include $(PIPE)/report.mk
