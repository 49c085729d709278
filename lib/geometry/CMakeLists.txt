# Spatial search shared by pack, bond and sim (docs/architecture.md, "Components").
dembreak_component(geometry
  SOURCES cell_list.cpp pairs.cpp
  DEPS dembreak::core)
