# Installs the build tree BUILD_DIR into WORK/prefix, builds tests/consumer against that prefix
# alone, and runs it on the Fig. 2 KB: the paper's alpha = [0.250, 1.141, 0.375] and prior
# [0.142, 0.646, 0.212] must come out.
# Usage: cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK=... [-DCXX_FLAGS=... -DLINKER_FLAGS=...] -P check.cmake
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
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${WORK}/prefix "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
run(${CMAKE_COMMAND} --build ${WORK}/build)
run(${WORK}/build/fig2_prior ${SOURCE_DIR}/configs/example_fig2.json)
if(NOT output MATCHES "alpha 0.250 1.141 0.375\nprior 0.142 0.646 0.212\n")
  message(FATAL_ERROR "unexpected output:\n${output}")
endif()
message(STATUS "consumer: ${output}")
