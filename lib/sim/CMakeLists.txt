dembreak_component(sim
  SOURCES adjacency.cpp assembly.cpp model.cpp bond_kernel.cpp contact_kernel.cpp checkpoint.cpp energy_ledger.cpp abort_policy.cpp explain.cpp engine.cpp impact.cpp impact_file.cpp run_simulate.cpp loading.cpp
  DEPS dembreak::core dembreak::io dembreak::geometry dembreak::physics OpenMP::OpenMP_CXX)
# The bond and contact kernels' loops must be if-converted to run in SIMD lanes: -fno-trapping-math
# lets the compiler evaluate a division the scalar code guards (IEEE results are unchanged).
set_source_files_properties(bond_kernel.cpp contact_kernel.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
