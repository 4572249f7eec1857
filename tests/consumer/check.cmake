# Installs the build tree BUILD_DIR into WORK/prefix, builds tests/consumer against that prefix
# alone, and runs it: on the Fig. 2 KB the paper's alpha = [0.250, 1.141, 0.375] and prior
# [0.142, 0.646, 0.212] must come out; a trial must equal the installed `aspomdp trial`'s and a
# 3-trial sweep's trials.csv must equal the installed `aspomdp run`'s byte for byte. The
# installed Slurm recipe, run with nothing of this tree on its PATH, finds the program beside it;
# the installed Python module (when the build has one) gives the Fig. 2 prior.
# Usage: cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK=... -DCLI=... [-DCXX_FLAGS=... -DLINKER_FLAGS=...] -P check.cmake
# (the build's own flags: a sanitizer build's library needs its runtime in the consumer too)
file(REMOVE_RECURSE ${WORK})
function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "failed (${status}): ${ARGV}\n${out}\n${err}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/prefix)
set(CLI ${WORK}/prefix/bin/aspomdp)  # the installed program, from here on
foreach(file bin/aspomdp bin/aspomdp-slurm-array)
  if(NOT EXISTS ${WORK}/prefix/${file})
    message(FATAL_ERROR "cmake --install put no ${file} into the prefix")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${WORK}/prefix "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
run(${CMAKE_COMMAND} --build ${WORK}/build)
run(${WORK}/build/fig2_prior ${SOURCE_DIR}/configs/example_fig2.json)
if(NOT output MATCHES "alpha 0.250 1.141 0.375\nprior 0.142 0.646 0.212\n")
  message(FATAL_ERROR "unexpected output:\n${output}")
endif()
message(STATUS "consumer: ${output}")

set(domain ${SOURCE_DIR}/configs/domain_paper.json)
run(${WORK}/build/run_trial ${domain} ${SOURCE_DIR}/configs/smoke.json ${WORK}/library_run)
set(library "${output}")
run(${CLI} trial --config ${domain} --strategy asp_pomdp --seed 1 --trial 0)
set(cli "")
foreach(key time scenes)
  string(JSON value GET "${output}" ${key})
  string(APPEND cli "${key} ${value}\n")
endforeach()
foreach(key reported_cell true_cell)  # the CLI prints a cell as {"index", "room", "x", "y"}
  string(JSON value GET "${output}" ${key} index)
  string(APPEND cli "${key} ${value}\n")
endforeach()
if(NOT library STREQUAL cli)
  message(FATAL_ERROR "the library's trial differs from the CLI's:\n${library}CLI:\n${cli}")
endif()
run(${CLI} run ${SOURCE_DIR}/configs/smoke.json --trials 3 --threads 1 --quiet --out ${WORK}/cli_run)
file(READ ${WORK}/library_run/smoke/trials.csv library_csv)
file(READ ${WORK}/cli_run/smoke/trials.csv cli_csv)
if(NOT library_csv STREQUAL cli_csv)
  message(FATAL_ERROR "the library's sweep differs from `aspomdp run`'s trials.csv")
endif()
message(STATUS "consumer: the trial (${library}) and the sweep's trials.csv equal the CLI's")

# The installed recipe's steps as an array task and the merge job run them, from the spool
# folder with only the system's programs on the PATH.
set(recipe ${WORK}/prefix/bin/aspomdp-slurm-array)
foreach(k 0 1)
  run(${CMAKE_COMMAND} -E env --unset=ASPOMDP PATH=/usr/bin:/bin SLURM_ARRAY_TASK_ID=${k}
      ${recipe} shard ${SOURCE_DIR}/configs/smoke.json 2 ${WORK}/slurm_run --trials 3 --threads 1)
endforeach()
run(${CMAKE_COMMAND} -E env --unset=ASPOMDP PATH=/usr/bin:/bin
    ${recipe} merge ${SOURCE_DIR}/configs/smoke.json 2 ${WORK}/slurm_run)
file(READ ${WORK}/slurm_run/smoke/trials.csv slurm_csv)
if(NOT slurm_csv STREQUAL cli_csv)
  message(FATAL_ERROR "the installed Slurm recipe's merged trials.csv differs from `aspomdp run`'s")
endif()
message(STATUS "consumer: the installed Slurm recipe found the installed program and merged")

# (no ";" in the program: CMake would split the argument there)
set(python_dir ${WORK}/prefix/lib/python3/dist-packages)
if(EXISTS ${python_dir}/aspomdp/__init__.py)
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${python_dir} /usr/bin/python3 -c
      "import aspomdp\nprint(' '.join(f'{p:.3f}' for p in aspomdp.prior('${SOURCE_DIR}/configs/example_fig2.json', 'printer')['prior']))")
  if(NOT output STREQUAL "0.142 0.646 0.212\n")
    message(FATAL_ERROR "the installed Python module's prior: ${output}")
  endif()
  message(STATUS "consumer: the installed Python module gives the Fig. 2 prior ${output}")
endif()
