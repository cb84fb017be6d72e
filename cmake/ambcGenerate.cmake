# ambc_generate(TARGET <target> SPECS <spec.yaml>... [OUTPUT_DIR <dir>])
#
# Runs `ambc compile` on each spec at build time (again whenever the spec or
# the compiler changes) and makes the generated headers and the ambc runtime
# available to <target>: `#include "<name>/<name>.hpp"`, where <name> is the
# spec's top-level `name:`. Like protobuf_generate, the headers land in the
# build tree (default ${CMAKE_CURRENT_BINARY_DIR}/ambc_generated).
function(ambc_generate)
  cmake_parse_arguments(ARG "" "TARGET;OUTPUT_DIR" "SPECS" ${ARGN})
  if(NOT ARG_TARGET)
    message(FATAL_ERROR "ambc_generate: TARGET is required")
  endif()
  if(NOT TARGET ${ARG_TARGET})
    message(FATAL_ERROR "ambc_generate: ${ARG_TARGET} is not a target")
  endif()
  if(NOT ARG_SPECS)
    message(FATAL_ERROR "ambc_generate: SPECS is empty")
  endif()
  if(NOT ARG_OUTPUT_DIR)
    set(ARG_OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/ambc_generated)
  endif()
  if(TARGET ambc::ambc)
    set(compiler ambc::ambc)
  elseif(TARGET ambc)
    set(compiler ambc)  # inside ambc's own build tree
  else()
    message(FATAL_ERROR "ambc_generate: no ambc executable target (find_package(ambc) first)")
  endif()

  set(headers "")
  foreach(spec ${ARG_SPECS})
    get_filename_component(spec_path ${spec} ABSOLUTE)
    if(NOT EXISTS ${spec_path})
      message(FATAL_ERROR "ambc_generate: spec ${spec_path} does not exist")
    endif()
    # The output is named after the spec's `name:`; read it now so the build knows its outputs.
    file(STRINGS ${spec_path} name_line REGEX "^name:[ \t]*[A-Za-z_][A-Za-z0-9_]*" LIMIT_COUNT 1)
    if(NOT name_line)
      message(FATAL_ERROR "ambc_generate: ${spec_path} has no top-level 'name: <identifier>' line")
    endif()
    string(REGEX REPLACE "^name:[ \t]*([A-Za-z_][A-Za-z0-9_]*).*" "\\1" name "${name_line}")
    set(header ${ARG_OUTPUT_DIR}/${name}/${name}.hpp)
    add_custom_command(
      OUTPUT ${header} ${ARG_OUTPUT_DIR}/${name}/${name}.json
      COMMAND ${compiler} compile ${spec_path} -o ${ARG_OUTPUT_DIR}
      DEPENDS ${spec_path} ${compiler}
      COMMENT "ambc compile ${spec}"
      VERBATIM)
    list(APPEND headers ${header})
  endforeach()
  target_sources(${ARG_TARGET} PRIVATE ${headers})
  target_include_directories(${ARG_TARGET} PRIVATE ${ARG_OUTPUT_DIR})
  if(TARGET ambc::runtime)
    target_link_libraries(${ARG_TARGET} PRIVATE ambc::runtime)
  endif()
endfunction()
