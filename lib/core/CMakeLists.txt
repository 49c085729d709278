configure_file(version.hpp.in ${DEMBREAK_GENERATED_DIR}/dembreak/version.hpp @ONLY)
dembreak_component(core
  SOURCES scene.cpp format.cpp sha256.cpp bond_network.cpp ${DEMBREAK_GENERATED_DIR}/git_commit.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json OpenSSL::Crypto)
target_include_directories(dembreak_core PUBLIC ${DEMBREAK_GENERATED_DIR})
add_dependencies(dembreak_core dembreak_git_commit)
