find_package(benchmark REQUIRED)

add_executable(bench_kb bench_kb.cpp)
target_link_libraries(bench_kb PRIVATE aspomdp::core benchmark::benchmark)
target_compile_definitions(bench_kb PRIVATE
  ASPOMDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CLINGO_EXECUTABLE="${CLINGO_EXECUTABLE}")

add_executable(bench_search bench_search.cpp)
target_link_libraries(bench_search PRIVATE aspomdp::experiments benchmark::benchmark)
target_compile_definitions(bench_search PRIVATE ASPOMDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_metareasoning bench_metareasoning.cpp)
target_link_libraries(bench_metareasoning PRIVATE aspomdp::core benchmark::benchmark)
