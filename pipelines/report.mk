# results/<scene>/report.md (pipelines/report.py): the scene, the packing and bonding figures of
# every body, every case (with its statistics over the seeds), the master curve beside the paper's
# values, the figures, provenance and cost.

$(RESULTS)/report.md: $(SCENE_FILE) $(SEEDS_STAMP) $(BODIES:%=%/packing.h5) $(BODIES:%=%/assembly.h5) \
                      $(call case_files,$(RUNS)) $(RESULTS)/statistics.json $(FIGURES) $(PIPE)/report.py \
                      $(PIPE)/stats.py $(PIPE)/script_io.py
	@$(PY) $(PIPE)/report.py $(SCENE_FILE) $(RESULTS) -o $@
