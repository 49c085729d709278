dembreak_component(sim
  SOURCES assembly.cpp neighbors.cpp model.cpp energy_ledger.cpp abort_policy.cpp explain.cpp engine.cpp impact.cpp impact_file.cpp run_simulate.cpp
  DEPS dembreak::core dembreak::io dembreak::physics OpenMP::OpenMP_CXX)
