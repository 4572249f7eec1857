# experiments: strategies wired into trials, the CLI and the micro-benchmarks.
add_library(aspomdp_experiments
  experiment.cpp
  trial_runner.cpp)
add_library(aspomdp::experiments ALIAS aspomdp_experiments)
# -Wno-restrict: GCC 12 reports a false positive for string concatenation (GCC bug 105329).
target_compile_options(aspomdp_experiments PRIVATE -Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
target_link_libraries(aspomdp_experiments PUBLIC aspomdp::sim TBB::tbb)
target_compile_definitions(aspomdp_experiments PRIVATE ASPOMDP_GIT_REVISION="${ASPOMDP_GIT_REVISION}")

add_executable(aspomdp
  cli/main.cpp
  cli/kb_commands.cpp
  cli/trial_command.cpp
  cli/run_command.cpp)
target_link_libraries(aspomdp PRIVATE aspomdp::experiments CLI11::CLI11)
target_compile_options(aspomdp PRIVATE -Wall -Wextra)
target_compile_definitions(aspomdp PRIVATE
  ASPOMDP_VERSION="${PROJECT_VERSION}"
  ASPOMDP_GIT_REVISION="${ASPOMDP_GIT_REVISION}")

if(ASPOMDP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
