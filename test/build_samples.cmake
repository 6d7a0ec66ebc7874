# Installs pcl_greenseg into a scratch prefix, builds samples/ against the installed package
# as a separate project (what a user's find_package(pcl_greenseg) does), and runs both
# samples on a real frame.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCLOUD=... -DTRANSFORM=... -P build_samples.cmake
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR CLOUD TRANSFORM)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "build_samples.cmake needs -D${var}=...")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "failed (${status}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/samples" -B "${WORK_DIR}/build" "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build" -j 2)
run("${WORK_DIR}/build/greenseg_pipeline_sample" "${CLOUD}")
run("${WORK_DIR}/build/greenseg_compose_stages" "${CLOUD}" "${TRANSFORM}")
