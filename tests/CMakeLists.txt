include(GoogleTest)
# Unit and verification tests: every tests/{unit,verification}/*.cpp is one GoogleTest binary,
# labelled by its folder. Files named slow_*.cpp (paper-size runs) carry the label "slow" instead and
# are left out of the default suite (ctest -LE slow); run them with ctest -L slow.
function(dembreak_gtest_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  foreach(src ${sources})
    get_filename_component(stem ${src} NAME_WE)
    set(target ${folder}_${stem})
    add_executable(${target} ${src})
    # A test links the component its file name starts with (analysis_*, pack_*, bond_*, fit_*);
    # the others test the foundation and the engine (lib/sim and what it builds on).
    string(REGEX MATCH "^(slow_)?(analysis|pack|bond|fit)_" prefix ${stem})
    if(prefix)
      string(REGEX REPLACE "^slow_|_$" "" component ${prefix})
      set(components dembreak::${component})
    else()
      set(components dembreak::sim)
    endif()
    target_link_libraries(${target} PRIVATE ${components} dembreak::cli GTest::gtest GTest::gtest_main GSL::gsl)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    target_compile_definitions(${target} PRIVATE DEMBREAK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 DEMBREAK_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
    # One label per test (gtest_discover_tests flattens a list value): the folder, or "slow".
    set(label ${folder})
    if(stem MATCHES "^slow_")
      set(label slow)
    endif()
    gtest_discover_tests(${target} TEST_PREFIX "${folder}:" PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()
dembreak_gtest_folder(unit)
dembreak_gtest_folder(verification)

# CLI tests from the outside (tests/tools/*.sh): input, expected output, stderr and exit status.
file(GLOB tool_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.sh)
foreach(script ${tool_tests})
  get_filename_component(stem ${script} NAME_WE)
  add_test(NAME tools:${stem} COMMAND bash ${script} ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools:${stem} PROPERTIES LABELS tools)
endforeach()

file(GLOB e2e_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.sh)
foreach(script ${e2e_tests})
  get_filename_component(stem ${script} NAME_WE)
  add_test(NAME e2e:${stem} COMMAND bash ${script} ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e:${stem} PROPERTIES LABELS e2e TIMEOUT 1200)
endforeach()

# The single-node SLURM test (root, slurm-wlm and munge; a few minutes): labels slurm and slow, so
# the default suite (ctest -LE slow) leaves it out; run it with ctest -L slurm or
# make -f Makefile.workflow test-slurm.
add_test(NAME slurm:cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/slurm/cluster.sh ${CMAKE_BINARY_DIR}/bin
                                    ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm:cluster PROPERTIES LABELS "slurm;slow" TIMEOUT 1800)
