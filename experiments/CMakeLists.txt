# experiments: strategies wired into trials, the CLI and the micro-benchmarks.
add_library(aspomdp_experiments
  config.cpp
  experiment.cpp
  budget.cpp
  files.cpp
  metrics.cpp
  outputs.cpp
  parameters.cpp
  run_bounds.cpp
  stats.cpp
  strategy.cpp
  trial_runner.cpp
  strategies/builtin.cpp
  strategies/compose.cpp
  strategies/asp_only.cpp
  strategies/pomdp_only.cpp
  strategies/asp_pomdp.cpp
  strategies/dynamic_kb.cpp
  strategies/trust_factor.cpp
  strategies/heuristic.cpp
  strategies/search_policies.cpp
  pipeline/checkpoint.cpp
  pipeline/cluster.cpp
  pipeline/pipeline.cpp
  pipeline/run_identity.cpp
  pipeline/shards.cpp
  pipeline/until.cpp
  kb_report.cpp
  pouct_convergence.cpp
  trial_request.cpp)
add_library(aspomdp::experiments ALIAS aspomdp_experiments)
target_link_libraries(aspomdp_experiments PUBLIC aspomdp::sim TBB::tbb
  PRIVATE $<BUILD_INTERFACE:aspomdp_warnings> $<BUILD_INTERFACE:aspomdp_revision>)
# Installed beside core and sim: the trial runner, the strategies and the experiment pipeline
# (a C++ program runs a trial or a sweep as the CLI does), as aspomdp::experiments.
set_target_properties(aspomdp_experiments PROPERTIES EXPORT_NAME experiments)
install(TARGETS aspomdp_experiments EXPORT aspomdpTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aspomdp/experiments
        FILES_MATCHING PATTERN "*.hpp" PATTERN "cli" EXCLUDE PATTERN "bench" EXCLUDE)

add_executable(aspomdp
  cli/main.cpp
  cli/kb_commands.cpp
  cli/kernel_command.cpp
  cli/convergence_command.cpp
  cli/trial_command.cpp
  cli/run_command.cpp
  cli/mpi_cluster.cpp)
target_link_libraries(aspomdp PRIVATE aspomdp::experiments CLI11::CLI11 aspomdp_warnings)
# MPI builds in when found (Debian: libopenmpi-dev, installed by scripts/setup); without it
# `run --mpi` is a clear error.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_link_libraries(aspomdp PRIVATE MPI::MPI_CXX)
  target_compile_definitions(aspomdp PRIVATE ASPOMDP_HAVE_MPI=1)
endif()
target_compile_definitions(aspomdp PRIVATE ASPOMDP_VERSION="${PROJECT_VERSION}")
# `cmake --install build --prefix P`: the program as P/bin/aspomdp (the KB axioms and the
# policy kernel are compiled in, so it needs no file of this tree) and the Slurm recipe beside it
# as P/bin/aspomdp-slurm-array, which finds the program in its own folder.
install(TARGETS aspomdp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/slurm-array.sh DESTINATION ${CMAKE_INSTALL_BINDIR}
        RENAME aspomdp-slurm-array)

if(ASPOMDP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
