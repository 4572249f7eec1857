# The libFuzzer target (clang only): configure with -DASPOMDP_FUZZ=ON and clang++-14, and
# compile everything with -fsanitize=fuzzer-no-link,address,undefined; scripts/fuzz does this.
add_executable(aspomdp_fuzz_parsers parsers_fuzzer.cpp)
target_link_libraries(aspomdp_fuzz_parsers PRIVATE aspomdp::experiments aspomdp_warnings)
target_compile_definitions(aspomdp_fuzz_parsers PRIVATE ASPOMDP_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")
target_link_options(aspomdp_fuzz_parsers PRIVATE -fsanitize=fuzzer)
