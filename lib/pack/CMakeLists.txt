# pack uses bond's cell list, and the pack tool reports bond's coordination.
dembreak_component(pack
  SOURCES container.cpp pack.cpp soft_spheres.cpp
  DEPS dembreak::core dembreak::bond)
