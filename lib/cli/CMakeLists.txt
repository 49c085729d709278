dembreak_component(cli
  SOURCES tool.cpp progress.cpp
  DEPS dembreak::core dembreak::io CLI11::CLI11)
