# libFuzzer harnesses of the readers (docs/testing.md, "Fuzzing"). Each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput; tests/fuzz/<name>/ is its seed corpus and tests/data/bad/fuzz_<name>_*
# the findings kept as regression inputs.
#  - every build: fuzz_replay_<name> runs each seed and finding once (CTest fuzz-replay:<name>,
#    label unit);
#  - -DDEMBREAK_FUZZ=ON (clang): fuzz_<name> is a libFuzzer binary, and CTest fuzz:<name> (label
#    fuzz) runs it on a fixed number of inputs mutated from the seeds with the fixed seed 1
#    (smoke.sh: nothing timed but a 5-s hang limit; fails only on a finding in dembreak; smoke_runs_<name> below, each ≈ 10–30 s under ASan).
#    The search for new findings is scripts/fuzz-run.
set(harnesses scene packing assembly impact fragments sizes psd master_curve)
set(harness_libs_scene dembreak::core)
set(harness_libs_packing dembreak::bond dembreak::io)
set(harness_libs_assembly dembreak::sim)
set(harness_libs_impact dembreak::analysis)
set(harness_libs_fragments dembreak::analysis)
set(harness_libs_sizes dembreak::analysis)
set(harness_libs_psd dembreak::fit)
set(harness_libs_master_curve dembreak::fit)
# Inputs per smoke run: the harnesses differ by two orders of magnitude in speed (an assembly
# input runs the whole validation of a body, a psd.json input is one small JSON file).
set(smoke_runs_scene 20000)
set(smoke_runs_packing 2000)
set(smoke_runs_assembly 3000)
set(smoke_runs_impact 2000)
set(smoke_runs_fragments 1000)
set(smoke_runs_sizes 2000)
set(smoke_runs_psd 20000)
set(smoke_runs_master_curve 4000)
foreach(h ${harnesses})
  file(GLOB findings CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/bad/fuzz_${h}_*)
  list(FILTER findings EXCLUDE REGEX "\\.expect$")
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/${h})

  add_executable(fuzz_replay_${h} fuzz_${h}.cpp replay_main.cpp)
  target_link_libraries(fuzz_replay_${h} PRIVATE ${harness_libs_${h}})
  target_compile_definitions(fuzz_replay_${h} PRIVATE DEMBREAK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(fuzz_replay_${h} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME fuzz-replay:${h} COMMAND fuzz_replay_${h} ${corpus} ${findings})
  set_tests_properties(fuzz-replay:${h} PROPERTIES LABELS unit ENVIRONMENT "HDF5_USE_FILE_LOCKING=FALSE")

  if(DEMBREAK_FUZZ)
    add_executable(fuzz_${h} fuzz_${h}.cpp)
    target_link_libraries(fuzz_${h} PRIVATE ${harness_libs_${h}})
    target_compile_definitions(fuzz_${h} PRIVATE DEMBREAK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${h} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    # A fixed-seed run of smoke_runs_<h> inputs; findings inside libhdf5 are reported, not failed.
    add_test(NAME fuzz:${h} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:fuzz_${h}> ${corpus}
                                    ${CMAKE_BINARY_DIR}/fuzz/smoke_${h} ${smoke_runs_${h}})
    set_tests_properties(fuzz:${h} PROPERTIES LABELS fuzz TIMEOUT 900)
  endif()
endforeach()
