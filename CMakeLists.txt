cmake_minimum_required(VERSION 3.25)
project(dembreak VERSION 0.1.0 LANGUAGES C CXX)

# One build for the library, the tools, the tests and the benchmarks (DESIGN §1).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DEMBREAK_WERROR "Treat warnings as errors (on in CI)" OFF)
option(DEMBREAK_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(DEMBREAK_BENCHMARKS "Build the Google Benchmark kernels in bench/" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast)
# sqrt as one instruction (no errno; dembreak never reads errno). IEEE results are unchanged.
add_compile_options(-fno-math-errno)
# No fused multiply-add contraction: the bond kernel runs on AVX-512, AVX2 or SSE2 (target clones,
# lib/sim/bond_kernel.cpp) and must round identically on each, so results do not depend on the CPU.
add_compile_options(-ffp-contract=off)
if(DEMBREAK_WERROR)
  add_compile_options(-Werror)
endif()
if(DEMBREAK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
find_package(GSL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(GTest REQUIRED)

include(cmake/GitCommit.cmake)

enable_testing()
add_subdirectory(lib)
add_subdirectory(tools)
add_subdirectory(tests)
if(DEMBREAK_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()
