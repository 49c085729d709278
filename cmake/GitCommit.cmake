# Regenerates build/generated/git_commit.cpp on every build, rewriting it only when the commit
# (or the dirty flag) changed, so provenance names the commit the binaries were built from.
set(DEMBREAK_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${DEMBREAK_GENERATED_DIR})
add_custom_target(dembreak_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${DEMBREAK_GENERATED_DIR}/git_commit.cpp
          -P ${CMAKE_SOURCE_DIR}/cmake/WriteGitCommit.cmake
  BYPRODUCTS ${DEMBREAK_GENERATED_DIR}/git_commit.cpp
  COMMENT "" VERBATIM)
