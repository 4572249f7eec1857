include(GoogleTest)

add_executable(aspomdp_tests
  test_asp.cpp
  test_kb_behaviours.cpp
  test_kb_equivalence.cpp
  test_kb_input.cpp
  test_prior.cpp
  test_scene_pomdp.cpp
  test_cli.cpp
  test_belief.cpp
  test_bounds.cpp
  test_search_policy.cpp
  test_lookahead.cpp
  test_perception.cpp
  test_pouct.cpp
  test_sim.cpp
  test_statistics.cpp
  test_strategy.cpp
  test_metareasoning.cpp
  test_experiment.cpp
  test_paper.cpp
  test_own_kb.cpp
  test_scaleout.cpp)
target_link_libraries(aspomdp_tests PRIVATE aspomdp::experiments GTest::gtest_main Boost::headers aspomdp_warnings)
# Tests build settings by naming only the leading fields ({0.4} = knowledge 0.4).
target_compile_options(aspomdp_tests PRIVATE -Wno-missing-field-initializers)
target_compile_definitions(aspomdp_tests PRIVATE
  ASPOMDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ASPOMDP_CLI="$<TARGET_FILE:aspomdp>")
add_dependencies(aspomdp_tests aspomdp)
gtest_discover_tests(aspomdp_tests DISCOVERY_TIMEOUT 60)

# The floors (tests/check_core_layering.cmake): core free of the simulator, and within core
# each folder using only those below it. The second test runs the check on a folder built to
# break two floors: it must fail, or the check checks nothing.
add_test(NAME layering
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_layering.cmake)
add_test(NAME layering_catches_a_break
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering_violation
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_layering.cmake)
set_tests_properties(layering_catches_a_break PROPERTIES WILL_FAIL TRUE)

# The seeded mutation fuzzer over the shipped configurations (tests/fuzz/mutate_configs.py):
# a few hundred mutated files through prior, answer-set, trial and run; every command must end
# in exit 0 or in one clear line and exit 2, with nothing left behind.
add_test(NAME mutation_fuzzer_over_shipped_configs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/mutate_configs.py
          --cli $<TARGET_FILE:aspomdp> --configs ${PROJECT_SOURCE_DIR}/configs --seed 1 --cases 400
          --timeout 120 --keep ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mutation_fuzzer_over_shipped_configs PROPERTIES TIMEOUT 900)
add_test(NAME fuzzer_checker_catches_misbehaviour
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/test_mutate_configs.py)

# The Python module (python/) against the CLI, and the Fig. 5 example written with it.
if(TARGET aspomdp_python)
  set(python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "ASPOMDP_CLI=$<TARGET_FILE:aspomdp>"
                 "ASPOMDP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_test(NAME python_module COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py)
  # docs/python-and-cpp.md's guarantees: bad values named, Ctrl-C for the main thread's call
  # alone, no folder left.
  add_test(NAME python_module_guarantees
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module_guarantees.py)
  # The example as a user runs it: without PYTHONPATH it finds the module this tree built in
  # build/python (given one only when the build is elsewhere).
  if(CMAKE_BINARY_DIR STREQUAL "${PROJECT_SOURCE_DIR}/build")
    set(fig5_env "ASPOMDP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  else()
    set(fig5_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  endif()
  add_test(NAME python_fig5_example
    COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONPATH ${fig5_env}
            /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/examples/fig5.py 20 ${CMAKE_CURRENT_BINARY_DIR}/fig5_python.png)
  set_tests_properties(python_module python_module_guarantees PROPERTIES ENVIRONMENT "${python_env}")
  set_tests_properties(python_module python_module_guarantees python_fig5_example PROPERTIES
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 300)
  set_tests_properties(python_fig5_example PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*fig5_python.png")
endif()

# The style CI keeps: clang-format's layout, no function over 60 lines or complexity 15, and the
# Python as black lays it out and clean under flake8 (scripts/check-style; clang-format-14,
# pmccabe, black and flake8 come from scripts/setup).
add_test(NAME style COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-style)
# scripts/build and scripts/test take --jobs N (or ASPOMDP_JOBS) and refuse anything but a
# positive whole number before they configure or build anything.
add_test(NAME build_scripts_refuse_bad_jobs
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/scripts_refuse_bad_jobs.sh ${PROJECT_SOURCE_DIR})

# The C++ snippets of README.md and of every docs/*.md page compiled with the build's flags and
# their Python snippets run, so a recipe cannot call what does not exist; a failure names the
# page and line (tests/readme_snippets.py, which finds the pages itself).
if(TARGET aspomdp_python)
  set(readme_python "")
else()
  set(readme_python --no-python)
endif()
add_test(NAME readme_snippets
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_snippets.py ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
          ${readme_python})

# scripts/claims.py's verdict rules and columns on synthetic results (pandas, /usr/bin/python3).
add_test(NAME claims_script COMMAND ${CMAKE_COMMAND} -E env "ASPOMDP_CLI=$<TARGET_FILE:aspomdp>"
         /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_claims.py)

# scripts/robustness: a study's points run with their overrides, kept while unchanged.
add_test(NAME robustness_script COMMAND ${CMAKE_COMMAND} -E env "ASPOMDP_CLI=$<TARGET_FILE:aspomdp>"
         /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_robustness.py)

# scripts/bench_runs.py on two copies of the CLI and tiny runs: columns, load, medians of five,
# byte-identity, the reproduction's totals, a refused configuration; scripts/bench's bad input.
add_test(NAME bench_runs_script COMMAND ${CMAKE_COMMAND} -E env "ASPOMDP_CLI=$<TARGET_FILE:aspomdp>"
         /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_bench_runs.py)
set_tests_properties(bench_runs_script PROPERTIES TIMEOUT 120)

# scripts/script_io.py: every script's outputs replaced whole or not at all, and its refusals.
add_test(NAME script_io_python COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_script_io.py)

# scripts/plot_figures.py on synthetic results: every figure written, missing inputs skipped
# (matplotlib and Pillow, /usr/bin/python3; aspomdp for the parameters' defaults).
add_test(NAME plot_figures_script COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_plot_figures.py)
set_tests_properties(plot_figures_script PROPERTIES ENVIRONMENT "ASPOMDP_CLI=$<TARGET_FILE:aspomdp>")

# scripts/plot on a user's own runs of aspomdp: a figure a metric, and a folder with no experiment refused.
add_test(NAME plot_own_sweep COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_plot_sweep.py)
set_tests_properties(plot_own_sweep PROPERTIES TIMEOUT 300 ENVIRONMENT "ASPOMDP_CLI=$<TARGET_FILE:aspomdp>")

# Traces with --trace-belief and scripts/plot-trace (matplotlib and Pillow, /usr/bin/python3).
add_test(NAME plot_trace COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_plot_trace.py)
set_tests_properties(plot_trace PROPERTIES TIMEOUT 300
  ENVIRONMENT "ASPOMDP_CLI=$<TARGET_FILE:aspomdp>;ASPOMDP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# The installed libraries from another CMake project: find_package(aspomdp), aspomdp::core and
# aspomdp::experiments.
add_test(NAME installed_library_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DCLI=$<TARGET_FILE:aspomdp>
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
          "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.cmake)
set_tests_properties(installed_library_consumer PROPERTIES TIMEOUT 600)
