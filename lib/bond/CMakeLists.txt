dembreak_component(bond
  SOURCES bond.cpp
  DEPS dembreak::core)
