# results/<scene>/report.md (pipelines/report.py): the scene, the packing and bonding figures,
# every case, the master curve beside the paper's values, the figures, provenance and cost.

$(RESULTS)/report.md: $(SCENE_FILE) $(RESULTS)/packing.h5 $(RESULTS)/assembly.h5 $(call case_files,$(CASES)) \
                      $(RESULTS)/master-curve.json $(FIGURES) $(PIPE)/report.py $(PIPE)/script_io.py
	@$(PY) $(PIPE)/report.py $(SCENE_FILE) $(RESULTS) $(CASES) -o $@
