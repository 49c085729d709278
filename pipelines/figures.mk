# The paper's figures, redrawn from the DAG's files (pipelines/figures.py extracts the data,
# pipelines/<figure>.gp draws it with gnuplot as PNG and SVG). Figs 13, 18, 19 and 20 are drawn
# from statistics.json (every seed: the mean of each case with its 95 % interval when there are
# several seeds); Figs 5, 6, 8 and 17 show the cases of one body ($(FIRST_BODY), pipeline.mk).

.PHONY: dag-figures
FIGURE_NAMES := fig05_failure_modes fig06_bond_breakage fig08_velocity_stress fig13_damage_ratio fig17_size_distribution fig18_breakage_ratio \
                fig19_damage_vs_breakage fig20_master_curve
FIGURES := $(foreach f,$(FIGURE_NAMES),$(FIG)/$(f).png $(FIG)/$(f).svg)

dag-figures: $(FIGURES)

# Fig. 5 reads the broken-bond history of the normal impacts (the steepest angle of the sweep).
$(FIG)/fig05_failure_modes.png $(FIG)/fig05_failure_modes.svg: $(NORMAL_CASES:%=$(FIRST_BODY)/%/impact.h5)
# Fig. 6 (paper Figs 6–7) reads the normal impacts at the slowest and the fastest speed of the sweep,
# Fig. 8 (paper Figs 8–11) every angle at the fastest speed.
$(FIG)/fig06_bond_breakage.png $(FIG)/fig06_bond_breakage.svg: $(EXTREME_NORMAL_CASES:%=$(FIRST_BODY)/%/impact.h5)
$(FIG)/fig08_velocity_stress.png $(FIG)/fig08_velocity_stress.svg: $(FASTEST_CASES:%=$(FIRST_BODY)/%/impact.h5)
$(FIG)/fig17_size_distribution.png $(FIG)/fig17_size_distribution.svg: $(CASES:%=$(FIRST_BODY)/%/psd.json)
$(foreach f,fig13_damage_ratio fig18_breakage_ratio fig19_damage_vs_breakage fig20_master_curve,$(FIG)/$(f).png $(FIG)/$(f).svg): \
  $(RESULTS)/statistics.json

$(FIG)/%.png $(FIG)/%.svg: $(SCENE_FILE) $(PIPE)/%.gp $(PIPE)/figure_style.gp $(PIPE)/figures.py $(PIPE)/script_io.py | $(FIG)
	@$(PY) $(PIPE)/figures.py $* $(FIG) $(filter %.json %.h5,$(filter-out $(SCENE_FILE),$^))
