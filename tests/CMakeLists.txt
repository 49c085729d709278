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
    # A test links the component its file name starts with (analysis_*, pack_*, bond_*, fit_*, geometry_*);
    # the others test the foundation and the engine (lib/sim and what it builds on).
    string(REGEX MATCH "^(slow_)?(analysis|pack|bond|fit|geometry)_" prefix ${stem})
    if(prefix)
      string(REGEX REPLACE "^slow_|_$" "" component ${prefix})
      set(components dembreak::${component})
      # pack and bond are separate components (pack must not depend on bond), but their tests bond
      # real packings, so both link the two.
      if(component STREQUAL "pack" OR component STREQUAL "bond")
        set(components dembreak::pack dembreak::bond)
      endif()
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
list(FILTER tool_tests EXCLUDE REGEX "/lib\\.sh$")  # the helpers the scripts source
foreach(script ${tool_tests})
  get_filename_component(stem ${script} NAME_WE)
  add_test(NAME tools:${stem} COMMAND bash ${script} ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
  if(stem MATCHES "^slow_")  # long fault and endurance runs: ctest -L slow
    set_tests_properties(tools:${stem} PROPERTIES LABELS slow TIMEOUT 3600)
  else()
    set_tests_properties(tools:${stem} PROPERTIES LABELS tools)
  endif()
endforeach()

file(GLOB e2e_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.sh)
foreach(script ${e2e_tests})
  get_filename_component(stem ${script} NAME_WE)
  add_test(NAME e2e:${stem} COMMAND bash ${script} ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e:${stem} PROPERTIES LABELS e2e TIMEOUT 1200)
endforeach()

# Fuzz harnesses (tests/fuzz): replayed over their seed corpora and kept findings in every build,
# fuzzed for real with -DDEMBREAK_FUZZ=ON (label "fuzz").
add_subdirectory(fuzz)

# The include graph of lib/ against the component table of docs/architecture.md ("Components"),
# and the check itself on a skeleton with one forbidden edge.
add_test(NAME architecture:include-graph COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/include-graph ${PROJECT_SOURCE_DIR})
add_test(NAME architecture:include-graph-self-test
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/include-graph --self-test ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture:include-graph architecture:include-graph-self-test PROPERTIES LABELS architecture)

# Reference data per force law (tests/reference/README.md): one JSON per law, one CTest test per
# file named after its law (bond:ebpm, contact:hertz-mindlin, plate:hertz-mindlin).
add_executable(reference_runner reference/runner.cpp)
target_link_libraries(reference_runner PRIVATE dembreak::physics nlohmann_json::nlohmann_json)
set_target_properties(reference_runner PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
file(GLOB reference_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.json)
foreach(file ${reference_files})
  file(READ ${file} text)
  string(JSON law GET "${text}" law)
  add_test(NAME ${law} COMMAND reference_runner ${file})
  set_tests_properties(${law} PROPERTIES LABELS reference)
endforeach()

# The single-node SLURM test (root, slurm-wlm and munge; a few minutes): labels slurm and slow, so
# the default suite (ctest -LE slow) leaves it out; run it with ctest -L slurm or
# make -f Makefile.workflow test-slurm.
add_test(NAME slurm:cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/slurm/cluster.sh ${CMAKE_BINARY_DIR}/bin
                                    ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm:cluster PROPERTIES LABELS "slurm;slow" TIMEOUT 1800)
