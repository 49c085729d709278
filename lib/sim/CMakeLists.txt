dembreak_component(sim
  SOURCES assembly.cpp neighbors.cpp engine.cpp impact_file.cpp
  DEPS dembreak::core dembreak::io dembreak::physics dembreak::analysis OpenMP::OpenMP_CXX)
