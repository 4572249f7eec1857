# experiments: the CLI and the micro-benchmarks (later also strategies, sweeps, writers).
add_executable(aspomdp
  cli/main.cpp
  cli/kb_commands.cpp)
target_link_libraries(aspomdp PRIVATE aspomdp::core CLI11::CLI11)
target_compile_options(aspomdp PRIVATE -Wall -Wextra)
target_compile_definitions(aspomdp PRIVATE
  ASPOMDP_VERSION="${PROJECT_VERSION}"
  ASPOMDP_GIT_REVISION="${ASPOMDP_GIT_REVISION}")

if(ASPOMDP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
