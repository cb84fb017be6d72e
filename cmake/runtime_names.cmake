# Writes OUT: every name the runtime (runtime/include/ambc/*.hpp) declares in
# namespace ambc, one "name", a line, for the spec reader, which refuses each
# as a spec's name (a spec called so would put `namespace ambc::<name>` over
# it, compiler/frontend/reader_core.cpp). Run at build time:
#   cmake -DCXX=<compiler> -DCXX_ID=<GNU|Clang> -DINCLUDE_DIR=<runtime/include>
#         -DWORK_DIR=<scratch> -DOUT=<file.inc> -P runtime_names.cmake
# The compiler decides, not a parse of our own: every identifier in the
# headers is a candidate, and two probes, each after all the runtime headers,
# declare it in namespace ambc, one candidate a line:
#   namespace ambc { namespace NAME {} }   clashes with any type, function,
#                                           variable or template called NAME;
#   namespace ambc { extern int NAME; }    clashes with a namespace called NAME
#                                           (and the rest, but a variable may
#                                           share a class's name);
# a candidate whose line the compiler rejects is a runtime name. Each probe
# line sits inside `#ifndef NAME`, so a macro is no candidate; keywords and
# reserved identifiers are left out before (refused as names anyway).
# Like compiler/frontend/standard_macros.inc, which scripts/standard-macros.sh
# derives from the standard headers with the compiler's preprocessor.
file(GLOB headers ${INCLUDE_DIR}/ambc/*.hpp)
list(SORT headers)
set(candidates "")
foreach(header ${headers})
  file(READ ${header} text)
  string(REGEX REPLACE "//[^\n]*" "" text "${text}")
  string(REGEX REPLACE "/\\*([^*]|\\*+[^*/])*\\*+/" "" text "${text}")
  string(REGEX REPLACE "\"([^\"\\\\]|\\\\.)*\"" "" text "${text}")
  string(REGEX REPLACE "'([^'\\\\]|\\\\.)*'" "" text "${text}")
  # (a number's exponent, 1e10, is matched too: a harmless candidate)
  string(REGEX MATCHALL "[A-Za-z_][A-Za-z0-9_]*" words "${text}")
  list(APPEND candidates ${words})
endforeach()
list(REMOVE_DUPLICATES candidates)
set(keywords alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t char16_t char32_t
  class compl concept const consteval constexpr constinit const_cast continue co_await co_return co_yield decltype
  default defined delete do double dynamic_cast else enum explicit export extern false final float for friend goto if
  import inline int long module mutable namespace new noexcept not not_eq nullptr operator or or_eq override private
  protected public register reinterpret_cast requires return short signed sizeof static static_assert static_cast
  struct switch template this thread_local throw true try typedef typeid typename union unsigned using virtual void
  volatile wchar_t while xor xor_eq include pragma once ifdef ifndef endif elif error line undef define)
list(REMOVE_ITEM candidates ${keywords})
list(FILTER candidates EXCLUDE REGEX "^_[A-Z_]|__")
list(SORT candidates)

set(prologue "")
foreach(header ${headers})
  get_filename_component(name ${header} NAME)
  string(APPEND prologue "#include \"ambc/${name}\"\n")
endforeach()
string(REGEX MATCHALL "\n" prologue_lines "${prologue}")
list(LENGTH prologue_lines first_line)  # the line before the first probe's #ifndef

if(CXX_ID STREQUAL "GNU")
  set(all_errors -fmax-errors=0)
elseif(CXX_ID MATCHES "Clang")
  set(all_errors -ferror-limit=0)
else()
  set(all_errors "")
endif()

file(MAKE_DIRECTORY ${WORK_DIR})
set(names "")
foreach(probe namespace variable)
  if(probe STREQUAL "namespace")
    set(form "namespace ambc { namespace @NAME@ {} }")
  else()
    set(form "namespace ambc { extern int @NAME@; }")
  endif()
  set(source "${prologue}")
  foreach(candidate ${candidates})
    string(REPLACE "@NAME@" "${candidate}" line "${form}")
    string(APPEND source "#ifndef ${candidate}\n${line}\n#endif\n")
  endforeach()
  set(file ${WORK_DIR}/probe_${probe}.cpp)
  file(WRITE ${file} "${source}")
  execute_process(COMMAND ${CXX} -std=c++17 -fsyntax-only ${all_errors} -I${INCLUDE_DIR} ${file}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX MATCHALL "probe_${probe}\\.cpp:[0-9]+:[0-9]+: error" errors "${err}")
  if(NOT rc EQUAL 0 AND NOT errors)
    message(FATAL_ERROR "the runtime headers do not compile on their own (${CXX}):\n${err}")
  endif()
  foreach(e ${errors})
    string(REGEX REPLACE "^[^:]*:([0-9]+):.*" "\\1" line "${e}")
    math(EXPR index "(${line} - ${first_line} - 2) / 3")
    math(EXPR expected "${first_line} + 3 * ${index} + 2")
    if(NOT line EQUAL expected)
      message(FATAL_ERROR "a probe error outside a probe line (${CXX}): ${e}\n${err}")
    endif()
    list(GET candidates ${index} name)
    list(APPEND names ${name})
  endforeach()
endforeach()
list(REMOVE_DUPLICATES names)
list(SORT names)
list(LENGTH names count)
# The runtime declares its vectors, matrices and look-ups there: far more than ten.
if(count LESS 10)
  message(FATAL_ERROR "only ${count} runtime names found (${names}): the probe is broken\n${err}")
endif()

set(body "// Generated at build time by cmake/runtime_names.cmake from runtime/include/ambc/*.hpp\n")
string(APPEND body "// (do not edit): every name the runtime declares in namespace ambc, as the compiler sees it.\n")
foreach(name ${names})
  string(APPEND body "\"${name}\",\n")
endforeach()
file(WRITE ${OUT}.tmp "${body}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
