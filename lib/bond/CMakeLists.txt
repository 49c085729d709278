dembreak_component(bond
  SOURCES bond.cpp run_bond.cpp
  DEPS dembreak::core dembreak::io dembreak::geometry)
