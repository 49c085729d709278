# Pattern rules of the workflow. Outputs depend on the scene file and on the tool binaries, so
# editing the scene or rebuilding a tool reruns exactly what it affects.

$(RESULTS):
	mkdir -p $@

$(RESULTS)/packing.h5: $(SCENE_FILE) $(BIN)/pack | $(RESULTS)
	$(LAUNCH) $(BIN)/pack $(SCENE_FILE) -o $@

$(RESULTS)/assembly.h5: $(SCENE_FILE) $(RESULTS)/packing.h5 $(BIN)/bond
	$(LAUNCH) $(BIN)/bond $(SCENE_FILE) $(RESULTS)/packing.h5 -o $@

pipeline: $(RESULTS)/assembly.h5
