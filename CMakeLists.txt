cmake_minimum_required(VERSION 3.22)
project(aspomdp VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ASPOMDP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ASPOMDP_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(ASPOMDP_FUZZ "Build the libFuzzer target for the parsers (clang; see scripts/fuzz)" OFF)
option(ASPOMDP_BUILD_PYTHON "Build the Python module (pybind11) into build/python/" ON)
# The libraries also go into the Python module, a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Boost 1.74 REQUIRED)

# Debian's gringo package ships the clingo 5.4 C API library but no header; core/ declares
# the functions it uses itself (see core/kb/clingo_c_api.hpp).
find_library(CLINGO_LIBRARY NAMES clingo libclingo.so.3 libclingo.so.3.0 REQUIRED)
add_library(clingo::clingo UNKNOWN IMPORTED)
set_target_properties(clingo::clingo PROPERTIES IMPORTED_LOCATION "${CLINGO_LIBRARY}")
find_program(CLINGO_EXECUTABLE clingo)

# Warnings, set once for every target of ours. -Wno-restrict: GCC 12 false positive on string
# concatenation (GCC bug 105329).
add_library(aspomdp_warnings INTERFACE)
target_compile_options(aspomdp_warnings INTERFACE -Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# The git revision (with "-dirty" for uncommitted changes) is stamped into every results JSON
# and `aspomdp --version`. It is read at every build, not only at configure time.
set(ASPOMDP_REVISION_HEADER ${CMAKE_BINARY_DIR}/generated/aspomdp_revision.hpp)
add_custom_target(aspomdp_revision_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${ASPOMDP_REVISION_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${ASPOMDP_REVISION_HEADER}
  COMMENT "Reading the git revision")
add_library(aspomdp_revision INTERFACE)
add_dependencies(aspomdp_revision aspomdp_revision_stamp)
target_include_directories(aspomdp_revision INTERFACE ${CMAKE_BINARY_DIR}/generated)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(experiments)
if(ASPOMDP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(ASPOMDP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ASPOMDP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
