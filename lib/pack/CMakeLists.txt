# pack uses geometry's cell grid; it does not depend on bond (docs/architecture.md, "Components").
dembreak_component(pack
  SOURCES container.cpp pack.cpp soft_spheres.cpp run_pack.cpp
  DEPS dembreak::core dembreak::io dembreak::geometry)
