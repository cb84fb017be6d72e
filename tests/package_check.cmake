# cmake --install ambc into a fresh prefix, then build a standalone project
# that uses find_package(ambc) and ambc_generate(), change its spec, and check
# that the build regenerates the header.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed")
endif()
file(READ ${SOURCE_DIR}/specs/radial8.yaml spec)
string(REPLACE "name: radial8" "name: consumer_bearing" spec "${spec}")
file(WRITE ${WORK_DIR}/bearing.yaml "${spec}")

function(build_and_run expected)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package_consumer -B ${WORK_DIR}/build -G Ninja
                          -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DSPEC=${WORK_DIR}/bearing.yaml
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring the consumer failed:\n${out}\n${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building the consumer failed:\n${out}\n${err}")
  endif()
  execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "${expected}")
    message(FATAL_ERROR "consumer printed '${out}', expected '${expected}'")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

build_and_run("turns 200.0 force_x")
set(first "${last_out}")
string(REPLACE "N: 200 " "N: 250 " spec "${spec}")
file(WRITE ${WORK_DIR}/bearing.yaml "${spec}")
build_and_run("turns 250.0 force_x")
if(first STREQUAL last_out)
  message(FATAL_ERROR "the force did not change with the spec")
endif()
message(STATUS "installed package works: ${first} -> ${last_out}")

# examples/controller against the same fresh install: the closed loop through coil failures.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/controller -B ${WORK_DIR}/controller -G Ninja
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring examples/controller failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/controller RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building examples/controller failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${WORK_DIR}/controller/controller RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "examples/controller failed:\n${out}")
endif()
message(STATUS "examples/controller:\n${out}")
