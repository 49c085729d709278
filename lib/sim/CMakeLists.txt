dembreak_component(sim
  SOURCES assembly.cpp engine.cpp impact_file.cpp
  DEPS dembreak::core dembreak::io dembreak::geometry dembreak::physics dembreak::analysis OpenMP::OpenMP_CXX)
