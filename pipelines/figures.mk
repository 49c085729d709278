# The paper's figures, redrawn from the DAG's files (pipelines/figures.py extracts the data,
# pipelines/<figure>.gp draws it with gnuplot as PNG and SVG). Fig. 20 is drawn by
# fit-master-curve --plot with the master curve (pipeline.mk).

.PHONY: dag-figures
FIGURE_NAMES := fig05_failure_modes fig13_damage_ratio fig17_size_distribution fig18_breakage_ratio \
                fig19_damage_vs_breakage
FIGURES := $(foreach f,$(FIGURE_NAMES),$(FIG)/$(f).png $(FIG)/$(f).svg) $(FIG)/fig20_master_curve.png $(FIG)/fig20_master_curve.svg

dag-figures: $(FIGURES)

# Fig. 5 reads the broken-bond history of the normal impacts (the steepest angle of the sweep).
$(FIG)/fig05_failure_modes.png $(FIG)/fig05_failure_modes.svg: $(NORMAL_CASES:%=$(RESULTS)/%/impact.h5)
$(foreach f,$(filter-out fig05_%,$(FIGURE_NAMES)),$(FIG)/$(f).png $(FIG)/$(f).svg): $(PSDS)

$(FIG)/%.png $(FIG)/%.svg: $(SCENE_FILE) $(PIPE)/%.gp $(PIPE)/figure_style.gp $(PIPE)/figures.py $(PIPE)/script_io.py | $(FIG)
	@$(PY) $(PIPE)/figures.py $* $(FIG) $(filter %.json %.h5,$(filter-out $(SCENE_FILE),$^))
