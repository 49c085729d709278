# Platen tests (docs/workflow.md "calibration"; docs/scene.md `loading`): the UCS and BTS of the
# paper's Appendix A on the small cylinders (D 25 mm, H 50 mm), over packing seeds, with a
# loading-rate study (each platen speed half the last) and a time-step check. Included by
# Makefile.workflow (BIN, build).
#   make -f Makefile.workflow calibration                       # small cylinders, 3 seeds (~ minutes)
#   make -f Makefile.workflow calibration CAL_SIZE=tiny CAL_TESTS=ucs CAL_SEEDS=1 CAL_SPEEDS=0.025 CAL_XI=
#   make -f Makefile.workflow calibration CAL_SIZE=full CAL=results/calibration-full CAL_SEEDS=1 CAL_SPEED=0.05 CAL_SPEEDS= CAL_XI=
# A DAG of files: every run writes atomically, so an interrupted study resumes where it stopped.
#
# Layout under $(CAL)/ (= results/calibration):
#   seed<S>/{packing,assembly}.h5                  one cylinder per seed (the ucs-<size> assembly; bts-<size> has the same)
#   <test>/v<V>_s<S>/{test.h5,strength.json}       test ucs | bts at platen speed V (m/s)
#   <test>/v<V>_s1_xi<X>/...                       the same at time-step factor X
#   report.md, stress_strain.png, rate.png         the result (pipelines/calibration.py)

CAL        ?= results/calibration
CAL_PY     ?= /usr/bin/python3
CAL_TIMED  ?= $(CAL_PY) pipelines/timed.py
CAL_SIZE   ?= small
# The scenes of a size: ucs-<size>.json and bts-<size>.json; `full` is the paper's own ucs.json and
# bts.json (100 × 200 mm, 77,808 spheres).
CAL_SUFFIX = $(if $(filter full,$(CAL_SIZE)),,-$(CAL_SIZE))
CAL_TESTS  ?= ucs bts
CAL_SEEDS  ?= 1 2 3
CAL_SPEED  ?= 0.025
CAL_SPEEDS ?= 0.1 0.05 0.025 0.0125
CAL_XI     ?= 0.05
CAL_THREADS ?= 1
CAL_SNAPSHOTS ?= 6

CAL_RUNS := $(foreach t,$(CAL_TESTS),$(foreach s,$(CAL_SEEDS),$(CAL)/$(t)/v$(CAL_SPEED)_s$(s)) \
              $(foreach v,$(CAL_SPEEDS),$(CAL)/$(t)/v$(v)_s1) $(foreach x,$(CAL_XI),$(CAL)/$(t)/v$(CAL_SPEED)_s1_xi$(x)))
CAL_OUTPUTS := $(sort $(addsuffix /strength.json,$(CAL_RUNS)))
# Keep the runs and the assemblies (make would delete them as intermediates of strength.json).
CAL_SEED_LIST := $(sort 1 $(CAL_SEEDS))
.SECONDARY: $(sort $(addsuffix /test.h5,$(CAL_RUNS))) $(foreach s,$(CAL_SEED_LIST),$(CAL)/seed$(s)/packing.h5 $(CAL)/seed$(s)/assembly.h5)

.PHONY: calibration dag-calibration
ifeq ($(origin BIN),command line)
calibration: dag-calibration
else
calibration: build
	@$(MAKE) --no-print-directory -f Makefile.workflow dag-calibration
endif

dag-calibration: $(CAL)/report.md

$(CAL)/report.md: $(CAL_OUTPUTS) pipelines/calibration.py pipelines/script_io.py
	$(CAL_PY) pipelines/calibration.py $(CAL) $(CAL_SPEED)

.SECONDEXPANSION:
# Pieces of a run directory's name: <test>/v<V>_s<S>[_xi<X>].
cal_test = $(notdir $(patsubst %/,%,$(dir $(1))))
cal_speed = $(word 1,$(subst _, ,$(patsubst v%,%,$(notdir $(1)))))
cal_seed = $(patsubst s%,%,$(word 2,$(subst _, ,$(notdir $(1)))))
cal_xi = $(patsubst xi%,%,$(word 3,$(subst _, ,$(notdir $(1)))))

$(CAL)/seed%/packing.h5: data/scenes/ucs$(CAL_SUFFIX).json $(BIN)/pack
	@mkdir -p $(@D)
	@$(CAL_TIMED) $@ $(BIN)/pack $< --seed $* -o $@

$(CAL)/seed%/assembly.h5: $(CAL)/seed%/packing.h5 data/scenes/ucs$(CAL_SUFFIX).json $(BIN)/bond
	@$(CAL_TIMED) $@ $(BIN)/bond data/scenes/ucs$(CAL_SUFFIX).json $< -o $@

$(CAL)/%/test.h5: $$(CAL)/seed$$(call cal_seed,$$*)/assembly.h5 data/scenes/$$(call cal_test,$$*)$$(CAL_SUFFIX).json $(BIN)/simulate
	@mkdir -p $(@D)
	@$(CAL_TIMED) $@ $(BIN)/simulate data/scenes/$(call cal_test,$*)$(CAL_SUFFIX).json $< -o $@ \
	  --threads $(CAL_THREADS) --snapshots $(CAL_SNAPSHOTS) --set loading.platen_speed=$(call cal_speed,$*) \
	  $(if $(call cal_xi,$*),--set numerics.time_step_factor=$(call cal_xi,$*))

$(CAL)/%/strength.json: $(CAL)/%/test.h5 $(BIN)/measure-strength
	@$(BIN)/measure-strength $< -o $@

# Calibration of the bond strengths (docs/workflow.md "Calibration of the bond strengths"): the
# bond tensile strength S_T (S_S = S_T, S_C = the scene's S_C / S_T × S_T) at which the CAL_TARGET
# test of CAL_SIZE on packing seed(s) CAL_SEEDS gives CAL_TARGET_MPA within CAL_TOLERANCE; every
# trial a real platen test at CAL_SPEED (pipelines/calibrate_strength.py). Resumes: a rerun reuses
# the finished trials.
#   make -f Makefile.workflow calibrate-strength CAL_TARGET=ucs CAL_TARGET_MPA=27.9 CAL_SEEDS=1
# Layout under $(CAL)/search-<test>/: trial_<k>/s<S>/{test.h5,strength.json,run.json}, search.json,
# report.md.
CAL_TARGET     ?=
CAL_TARGET_MPA ?=
CAL_TOLERANCE  ?= 0.02
CAL_MAX_TRIALS ?= 8
CAL_SEARCH_SET ?=
CAL_SEARCH     ?= $(CAL)/search-$(CAL_TARGET)
CAL_SEARCH_PY  := pipelines/calibrate_strength.py

.PHONY: calibrate-strength dag-calibrate-strength
# Bad input stops here, before any build or run (exit 2 naming the variable and the value).
ifneq ($(filter calibrate-strength dag-calibrate-strength,$(MAKECMDGOALS)),)
cal_search_error := $(shell $(CAL_PY) $(CAL_SEARCH_PY) --check --test '$(CAL_TARGET)' \
  --target-mpa '$(CAL_TARGET_MPA)' --scene 'data/scenes/$(CAL_TARGET)$(CAL_SUFFIX).json' --seeds '$(CAL_SEEDS)' 2>&1 >/dev/null)
ifneq ($(strip $(cal_search_error)),)
$(error $(cal_search_error))
endif
endif

ifeq ($(origin BIN),command line)
calibrate-strength: dag-calibrate-strength
else
calibrate-strength: build
	@$(MAKE) --no-print-directory -f Makefile.workflow dag-calibrate-strength
endif

dag-calibrate-strength: $(foreach s,$(CAL_SEEDS),$(CAL)/seed$(s)/assembly.h5) $(BIN)/simulate $(BIN)/measure-strength
	$(CAL_PY) $(CAL_SEARCH_PY) --bin $(BIN) --test $(CAL_TARGET) --target-mpa $(CAL_TARGET_MPA) \
	  --scene data/scenes/$(CAL_TARGET)$(CAL_SUFFIX).json --seeds "$(CAL_SEEDS)" --assembly-dir $(CAL) \
	  --speed $(CAL_SPEED) --threads $(CAL_THREADS) --tolerance $(CAL_TOLERANCE) --max-trials $(CAL_MAX_TRIALS) \
	  --out $(CAL_SEARCH) $(foreach kv,$(CAL_SEARCH_SET),--set $(kv))
