dembreak_component(physics
  SOURCES ebpm.cpp hertz_mindlin.cpp time_step.cpp
  DEPS dembreak::core)
