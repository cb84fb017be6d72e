cmake_policy(SET CMP0057 NEW)  # if(... IN_LIST ...)
# Generated headers and the runtime need C++17; built as C++14 (issue 24:
# the power-optimal header failed on std::is_trivially_copyable_v, the others
# built with warnings) each must stop at once with an #error that says so,
# and built as C++17 not trip it. The generated headers are the golden files,
# which the golden_files test holds equal to a fresh compile. About 2 s.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(runtime ${SOURCE_DIR}/runtime/include)
file(GLOB runtime_headers ${runtime}/ambc/*.hpp)
set(generated ${SOURCE_DIR}/generated)
set(headers ${runtime_headers}
  ${generated}/radial8_power/radial8_power.hpp
  ${generated}/radial8_power/radial8_power_bias.hpp
  ${generated}/radial8_power/radial8_power_power_optimal.hpp
  ${generated}/thrust/thrust_dynamics.hpp)
foreach(header ${headers})
  get_filename_component(dir ${header} DIRECTORY)
  get_filename_component(name ${header} NAME_WE)
  # What a controller's source does: include it.
  set(source ${WORK_DIR}/${name}.cpp)
  file(WRITE ${source} "#include \"${header}\"\n")
  # (-Wfatal-errors: the first error is all a reader sees, and it must say why)
  execute_process(COMMAND ${CXX} -std=c++14 -fsyntax-only -Wfatal-errors -I${runtime} -I${dir} ${source}
                  RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 120)
  string(REGEX MATCH "error: [^\n]*" first "${err}")
  if(rc EQUAL 0 OR NOT first MATCHES "^error: (#error )?\"[^\"]* needs C\\+\\+17 or later: compile with -std=c\\+\\+17")
    message(FATAL_ERROR "${header} as C++14: exit ${rc}, first error '${first}', expected the #error naming C++17:\n${err}")
  endif()
  # As C++17 the guard lets it through (the round-trip tests build the
  # generated headers with the controller's flags; here the runtime alone).
  if(header IN_LIST runtime_headers)
    execute_process(COMMAND ${CXX} -std=c++17 -fsyntax-only -Wall -Wextra -Werror -I${runtime} ${source}
                    RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 120)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${header} as C++17 failed:\n${err}")
    endif()
  endif()
endforeach()
list(LENGTH headers count)
message(STATUS "${count} headers refuse C++14 with their #error; the runtime's build as C++17")
