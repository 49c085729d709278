# Google Benchmark kernels: every bench/<component>/*.cpp becomes build/bench/bench_<component>_<name>,
# linked with that component. Benchmarks are measurements, not tests (no CTest registration).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(stem ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(component ${dir} NAME)
  set(target bench_${component}_${stem})
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE dembreak::${component} benchmark::benchmark)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
