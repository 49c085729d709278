# The dembreak library: one static library per component (docs/architecture.md, "Components"),
# composed into the
# interface target dembreak::dembreak that the tools and tests link.
function(dembreak_component name)
  cmake_parse_arguments(C "" "" "SOURCES;DEPS" ${ARGN})
  add_library(dembreak_${name} STATIC ${C_SOURCES})
  target_include_directories(dembreak_${name} PUBLIC ${PROJECT_SOURCE_DIR}/lib)
  target_link_libraries(dembreak_${name} PUBLIC ${C_DEPS})
  add_library(dembreak::${name} ALIAS dembreak_${name})
endfunction()

foreach(component core io cli geometry pack bond physics sim analysis fit)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
    list(APPEND DEMBREAK_COMPONENTS dembreak::${component})
  endif()
endforeach()

add_library(dembreak INTERFACE)
target_link_libraries(dembreak INTERFACE ${DEMBREAK_COMPONENTS})
add_library(dembreak::dembreak ALIAS dembreak)
