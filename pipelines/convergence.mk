# Speed versus accuracy (docs/speed-accuracy.md): one impact case run while one knob at a
# time is varied, tabulated with its cost. Included by Makefile.workflow (SCENE, RESULTS, BIN).
#   make -f Makefile.workflow convergence SCENE=demo                 # the full study (hours)
#   make -f Makefile.workflow convergence SCENE=tiny CONVERGENCE=tiny # the CI version (< 1 min)
#   make -f Makefile.workflow convergence CONV_KNOBS=xi               # one knob only
#   make -f Makefile.workflow convergence CONV_V=12 CONV_RES='8 14' CONV_SEEDS_14='1 2'  # a piece
# A DAG of files like the sweep: every run writes atomically, so an interrupted study resumes
# where it stopped (-j2 runs two simulations at a time; CONV_THREADS threads each).
#
# Layout under $(CONV)/ (= $(RESULTS)/convergence, or $(RESULTS)/convergence/tiny):
#   xi<X>/v<V>_a<A>/{impact.h5,fragments.h5,sizes.h5,psd.json}  time-step factor ξ (Eq. 16)
#   xi<X>/v<V>_a<A>/abort.json                                  ξ past the limit: the run must fail
#   res<K>_s<S>/{packing,assembly}.h5, res<K>_s<S>/v<V>_a<A>/...  resolution R/r̄ = K, pack seed S
#   sw-<name>/v<V>_a<A>/...                                     one physics switch changed
#   table.md, table.csv, convergence.png                        the result (pipelines/convergence.py)

CONVERGENCE ?= full
CONV_PY     ?= /usr/bin/python3
CONV_PIPE   ?= pipelines
CONV_TIMED  ?= $(CONV_PY) $(CONV_PIPE)/timed.py
CONV_SCENE  ?= data/scenes/$(SCENE).json
CONV_V      ?= 40
CONV_THREADS ?= 1
CONV_KNOBS  ?= xi res sw

ifeq ($(CONVERGENCE),tiny)
CONV        ?= $(RESULTS)/convergence/tiny
CONV_ANGLES ?= 90
CONV_XI     ?= 0.1 0.3
CONV_XI_BAD ?= 1
CONV_RES    ?= 5 7
CONV_SEEDS  ?= 1
CONV_SWITCHES ?= base no-rolling
CONV_END    ?= 5e-5
else
CONV        ?= $(RESULTS)/convergence
CONV_ANGLES ?= 60 90
CONV_XI     ?= 0.02 0.05 0.1 0.2 0.3 0.5
CONV_XI_BAD ?= 1
CONV_RES    ?= 8 11 14 20 28 35
CONV_SEEDS  ?= 1 2 3
CONV_SWITCHES ?= base no-rolling no-friction no-pp-friction gravity clip-normal
CONV_END    ?=
endif

CONV_CASES := $(foreach a,$(CONV_ANGLES),v$(CONV_V)_a$(a))
conv_case_outputs = $(foreach c,$(CONV_CASES),$(1)/$(c)/psd.json)
# The resolution knob may run fewer angles (it is the expensive one): CONV_RES_ANGLES.
CONV_RES_ANGLES ?= $(CONV_ANGLES)
conv_res_outputs = $(foreach a,$(CONV_RES_ANGLES),$(1)/v$(CONV_V)_a$(a)/psd.json)

CONV_XI_DIRS  := $(foreach x,$(CONV_XI),$(CONV)/xi$(x))
# Seeds per resolution: CONV_SEEDS, or CONV_SEEDS_<K> for one K (e.g. CONV_SEEDS_35=1).
CONV_RES_DIRS := $(foreach k,$(CONV_RES),$(foreach s,$(or $(CONV_SEEDS_$(k)),$(CONV_SEEDS)),$(CONV)/res$(k)_s$(s)))
CONV_SW_DIRS  := $(foreach w,$(CONV_SWITCHES),$(CONV)/sw-$(w))
CONV_OUTPUTS := \
  $(if $(filter xi,$(CONV_KNOBS)),$(foreach d,$(CONV_XI_DIRS),$(call conv_case_outputs,$(d))) \
                                  $(foreach c,$(CONV_CASES),$(CONV)/xi$(CONV_XI_BAD)/$(c)/abort.json)) \
  $(if $(filter res,$(CONV_KNOBS)),$(foreach d,$(CONV_RES_DIRS),$(call conv_res_outputs,$(d)))) \
  $(if $(filter sw,$(CONV_KNOBS)),$(foreach d,$(CONV_SW_DIRS),$(call conv_case_outputs,$(d))))

# Keep the intermediate files of every run (make would delete them as intermediates).
.SECONDARY: $(foreach o,$(filter %/psd.json,$(CONV_OUTPUTS)),$(addprefix $(dir $(o)),impact.h5 fragments.h5 sizes.h5)) \
            $(foreach d,$(CONV_RES_DIRS),$(d)/packing.h5 $(d)/assembly.h5)

# What each switch sets (--set of simulate); base is the scene as it is.
conv_sw_base           :=
conv_sw_no-rolling     := --set contact.particle_particle.rolling_friction=0 --set contact.particle_plate.rolling_friction=0
conv_sw_no-friction    := --set contact.particle_particle.static_friction=0 --set contact.particle_plate.static_friction=0 \
                          --set contact.particle_particle.rolling_friction=0 --set contact.particle_plate.rolling_friction=0
conv_sw_no-pp-friction := --set contact.particle_particle.static_friction=0 --set contact.particle_particle.rolling_friction=0
conv_sw_gravity        := --set impact.gravity=[0,0,-9.81]
conv_sw_clip-normal    := --set contact.particle_particle.clip_normal_force=true --set contact.particle_plate.clip_normal_force=true

.PHONY: convergence dag-convergence
ifeq ($(origin BIN),command line)
convergence: dag-convergence
else
convergence: build
	@$(MAKE) --no-print-directory -f Makefile.workflow dag-convergence SCENE=$(SCENE) CONVERGENCE=$(CONVERGENCE)
endif

dag-convergence: $(CONV)/table.md

$(CONV)/table.md $(CONV)/table.csv $(CONV)/convergence.png &: $(CONV_OUTPUTS) $(CONV_PIPE)/convergence.py
	@$(CONV_PY) $(CONV_PIPE)/convergence.py $(CONV) $(CONV_OUTPUTS)

# --- the assemblies: the scene's own (shared with the sweep), and one per resolution and seed ---
conv_assembly = $(if $(filter res%,$(1)),$(CONV)/$(1)/assembly.h5,$(RESULTS)/assembly.h5)
conv_dir_of   = $(firstword $(subst /, ,$(patsubst $(CONV)/%,%,$(1))))

conv_res_k    = $(patsubst res%,%,$(firstword $(subst _s, ,$(1))))
conv_res_seed = $(lastword $(subst _s, ,$(1)))
# r_min = R/K × (r_min/r̄ of the scene), r̄ = (r_min + r_max)/2 of the uniform distribution.
conv_res_set = $(shell $(CONV_PY) -c "import json; a=json.load(open('$(CONV_SCENE)'))['assembly']; \
  m=(a['particle_radius_min']+a['particle_radius_max'])/2; f=a['radius']/$(1)/m; \
  print('--set assembly.particle_radius_min=%.6g --set assembly.particle_radius_max=%.6g' % \
  (a['particle_radius_min']*f, a['particle_radius_max']*f))")

# The solid fraction: the scene's where pack reaches it, else the highest of φ − 0.02, − 0.04, …
# that it reaches (the wall costs more at small R/r̄); the table reports the φ of each packing.
conv_phis = $(shell $(CONV_PY) -c "import json; p=json.load(open('$(CONV_SCENE)'))['assembly']['solid_fraction']; \
  print(' '.join('%.2f' % (p - 0.02 * i) for i in range(8)))")

.SECONDEXPANSION:
$(CONV)/res%/packing.h5: $(CONV_SCENE) $(BIN)/pack
	@mkdir -p $(@D)
	@for phi in $(conv_phis); do \
	  if $(CONV_TIMED) $@ $(BIN)/pack $(CONV_SCENE) $(call conv_res_set,$(call conv_res_k,res$*)) \
	       --set assembly.solid_fraction=$$phi --seed $(call conv_res_seed,res$*) -o $@; then exit 0; fi; \
	  echo "convergence: $@: pack did not reach phi = $$phi, trying 0.02 lower" >&2; \
	done; exit 1

$(CONV)/res%/assembly.h5: $(CONV_SCENE) $(CONV)/res%/packing.h5 $(BIN)/bond
	@$(CONV_TIMED) $@ $(BIN)/bond $(CONV_SCENE) $(call conv_res_set,$(call conv_res_k,res$*)) $(@D)/packing.h5 -o $@

# --- one run: simulate with the knob's settings, then the analysis chain ---------------------
conv_knob_set = $(strip \
  $(if $(filter xi%,$(1)),--set numerics.time_step_factor=$(patsubst xi%,%,$(1))) \
  $(if $(filter res%,$(1)),$(call conv_res_set,$(call conv_res_k,$(1)))) \
  $(if $(filter sw-%,$(1)),$(conv_sw_$(patsubst sw-%,%,$(1)))) \
  $(if $(CONV_END),--end-time $(CONV_END)))
conv_case_v = $(patsubst v%,%,$(firstword $(subst _a, ,$(notdir $(1)))))
conv_case_a = $(lastword $(subst _a, ,$(notdir $(1))))

$(CONV)/%/impact.h5: $(CONV_SCENE) $$(call conv_assembly,$$(call conv_dir_of,$$@)) $(BIN)/simulate
	@mkdir -p $(@D)
	@$(CONV_TIMED) $@ $(BIN)/simulate $(CONV_SCENE) $(call conv_assembly,$(call conv_dir_of,$@)) \
	  --velocity $(call conv_case_v,$(@D)) --angle $(call conv_case_a,$(@D)) --threads $(CONV_THREADS) \
	  $(call conv_knob_set,$(call conv_dir_of,$@)) -o $@

# ξ past the stable limit: the run must stop with exit 1 and say why; abort.json records it.
$(CONV)/%/abort.json: $(CONV_SCENE) $$(call conv_assembly,$$(call conv_dir_of,$$@)) $(BIN)/simulate
	@mkdir -p $(@D)
	@$(CONV_PY) $(CONV_PIPE)/convergence.py --expect-abort $@ -- $(BIN)/simulate $(CONV_SCENE) \
	  $(call conv_assembly,$(call conv_dir_of,$@)) --velocity $(call conv_case_v,$(@D)) \
	  --angle $(call conv_case_a,$(@D)) --threads $(CONV_THREADS) $(call conv_knob_set,$(call conv_dir_of,$@)) \
	  -o $(@D)/impact.h5

$(CONV)/%/fragments.h5: $(CONV)/%/impact.h5 $(BIN)/label-fragments
	@$(CONV_TIMED) $@ $(BIN)/label-fragments $< -o $@

$(CONV)/%/sizes.h5: $(CONV)/%/impact.h5 $(CONV)/%/fragments.h5 $(BIN)/fit-ellipsoid
	@$(CONV_TIMED) $@ $(BIN)/fit-ellipsoid $(@D)/impact.h5 $(@D)/fragments.h5 -o $@

$(CONV)/%/psd.json: $(CONV)/%/impact.h5 $(CONV)/%/fragments.h5 $(CONV)/%/sizes.h5 $(BIN)/size-distribution
	@$(CONV_TIMED) $@ $(BIN)/size-distribution $(@D)/impact.h5 $(@D)/fragments.h5 $(@D)/sizes.h5 -o $@
