dembreak_component(io
  SOURCES hdf5.cpp atomic_file.cpp json_io.cpp provenance.cpp vtu.cpp
  DEPS dembreak::core hdf5::hdf5)
