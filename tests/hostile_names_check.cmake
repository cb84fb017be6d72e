# Hostile spec file names and titles (issue 24): a file name or title is
# text, and stays text in every file ambc writes for a tool. Each case runs
# the generated files through their tool (the C++ compiler, Octave, gmsh and
# GetDP) and asserts that nothing ran and nothing changed meaning: the files
# under a hostile name equal those under the plain name but for the shown
# name, the header compiles with -Werror (and -trigraphs), and no marker file
# appears. About 5 s of CPU (16 s of wall time on a busy 2-core machine), most
# of it the one `ambc fem` run.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# Names may hold ';', which a CMake list splits: they are passed to
# execute_process quoted, never through a list.
function(check_exit rc expected what out err)
  if(NOT rc STREQUAL expected)
    message(FATAL_ERROR "${what}: expected exit ${expected}, got ${rc}\nstdout: ${out}\nstderr: ${err}")
  endif()
endfunction()

# What generated text shows of a file name: the base name, each character
# outside A-Z a-z 0-9 . _ + - as '_' (ASCII names here: one byte, one '_').
function(shown_name name out_var)
  string(REGEX REPLACE "[^A-Za-z0-9._+-]" "_" shown "${name}")
  set(${out_var} "${shown}" PARENT_SCOPE)
endfunction()

# A file written under the hostile name equals the one under the plain name
# once the shown name is read back as the plain one, and shows the name.
function(expect_same_but_name plain_file hostile_file plain_name shown)
  file(READ "${plain_file}" plain)
  file(READ "${hostile_file}" hostile)
  string(FIND "${hostile}" "${shown}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${hostile_file} does not show the spec's name as ${shown}")
  endif()
  string(REPLACE "${shown}" "${plain_name}" back "${hostile}")
  if(NOT back STREQUAL plain)
    execute_process(COMMAND diff "${plain_file}" "${hostile_file}" OUTPUT_VARIABLE difference)
    message(FATAL_ERROR "${hostile_file} differs from ${plain_file} beyond the name:\n${difference}")
  endif()
endfunction()

# The JSON report holds the full name, escaped: it reads back exactly.
function(expect_json_spec json_file name)
  file(READ "${json_file}" json)
  string(JSON spec GET "${json}" spec)
  if(NOT spec STREQUAL name)
    message(FATAL_ERROR "${json_file}: spec is '${spec}', not the file's name '${name}'")
  endif()
endfunction()

# ---- C++: a name with a namespace and a #define on lines of their own -------
set(cxx_name "q\nnamespace ambc { namespace quad4 { inline constexpr int injected_by_filename = 42; } }\n#define AMBC_INJECT_TAIL .yaml")
shown_name("${cxx_name}" cxx_shown)
file(READ ${SOURCE_DIR}/specs/quad4.yaml quad4)
file(MAKE_DIRECTORY ${WORK_DIR}/cxx/plain ${WORK_DIR}/cxx/hostile)
file(WRITE "${WORK_DIR}/cxx/plain/quad4.yaml" "${quad4}")
file(WRITE "${WORK_DIR}/cxx/hostile/${cxx_name}" "${quad4}")
foreach(kind plain hostile)
  if(kind STREQUAL plain)
    set(spec "${WORK_DIR}/cxx/plain/quad4.yaml")
  else()
    set(spec "${WORK_DIR}/cxx/hostile/${cxx_name}")
  endif()
  execute_process(COMMAND ${AMBC} check "${spec}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  check_exit("${rc}" 0 "check of the ${kind} quad4" "${out}" "${err}")
  execute_process(COMMAND ${AMBC} compile "${spec}" -o ${WORK_DIR}/cxx/out_${kind}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  check_exit("${rc}" 0 "compile of the ${kind} quad4" "${out}" "${err}")
endforeach()
expect_same_but_name(${WORK_DIR}/cxx/out_plain/quad4/quad4.hpp ${WORK_DIR}/cxx/out_hostile/quad4/quad4.hpp quad4.yaml "${cxx_shown}")
expect_json_spec(${WORK_DIR}/cxx/out_hostile/quad4/quad4.json "${cxx_name}")
# The header compiles as the controller build takes it, and what the name
# spelled is not code: the constant defined here would be a redefinition,
# and the macro would be defined.
file(WRITE ${WORK_DIR}/cxx/use.cpp [=[
#include "quad4/quad4.hpp"
#ifdef AMBC_INJECT_TAIL
#error "the spec's file name defined a macro"
#endif
namespace ambc::quad4 {
inline constexpr int injected_by_filename = 1;
}
int main() { return ambc::quad4::injected_by_filename == 1 && ambc::quad4::pole_count == 4 ? 0 : 1; }
]=])
foreach(standard "-std=c++20" "-std=c++17;-trigraphs")
  execute_process(COMMAND ${CXX} ${standard} -Wall -Wextra -Werror -pedantic -fsyntax-only
                          -I${WORK_DIR}/cxx/out_hostile -I${SOURCE_DIR}/runtime/include ${WORK_DIR}/cxx/use.cpp
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  check_exit("${rc}" 0 "${CXX} ${standard} on quad4.hpp under the hostile name" "${out}" "${err}")
endforeach()

# ---- Octave: a name with a system() call on a line of its own ---------------
set(m_name "t\nsystem('id > PWNED.txt');\n%.yaml")
shown_name("${m_name}" m_shown)
file(READ ${SOURCE_DIR}/specs/thrust.yaml thrust)
file(MAKE_DIRECTORY ${WORK_DIR}/octave/plain ${WORK_DIR}/octave/hostile)
file(WRITE "${WORK_DIR}/octave/plain/thrust.yaml" "${thrust}")
file(WRITE "${WORK_DIR}/octave/hostile/${m_name}" "${thrust}")
execute_process(COMMAND ${AMBC} compile ${WORK_DIR}/octave/plain/thrust.yaml -o ${WORK_DIR}/octave/out_plain
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
check_exit("${rc}" 0 "compile of the plain thrust" "${out}" "${err}")
execute_process(COMMAND ${AMBC} compile "${WORK_DIR}/octave/hostile/${m_name}" -o ${WORK_DIR}/octave/out_hostile
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
check_exit("${rc}" 0 "compile of the hostile thrust" "${out}" "${err}")
foreach(file thrust.hpp thrust_dynamics.hpp thrust_dynamics.m)
  expect_same_but_name(${WORK_DIR}/octave/out_plain/thrust/${file} ${WORK_DIR}/octave/out_hostile/thrust/${file}
                       thrust.yaml "${m_shown}")
endforeach()
expect_json_spec(${WORK_DIR}/octave/out_hostile/thrust/thrust.json "${m_name}")
if(OCTAVE)
  # Both models in one Octave, the hostile one first, from its own folder
  # (where system() would write PWNED.txt): the same struct, and no file.
  execute_process(COMMAND ${OCTAVE} --no-gui --norc --quiet --eval
                    "cd('${WORK_DIR}/octave/out_hostile/thrust'); a = thrust_dynamics(); cd('${WORK_DIR}/octave/out_plain/thrust'); clear('thrust_dynamics'); b = thrust_dynamics(); if ~isequal(a, b), error('the models differ'); end; disp(size(a.Ki))"
                  WORKING_DIRECTORY ${WORK_DIR}/octave
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  check_exit("${rc}" 0 "Octave on thrust_dynamics.m" "${out}" "${err}")
  file(GLOB_RECURSE pwned ${WORK_DIR}/octave/PWNED.txt ${WORK_DIR}/octave/*/PWNED.txt)
  if(pwned)
    message(FATAL_ERROR "Octave ran the spec's file name as code: ${pwned}")
  endif()
  if(NOT out MATCHES "1 +2")
    message(FATAL_ERROR "Octave did not show thrust's Ki (1 x 2): ${out}")
  endif()
else()
  message(STATUS "no Octave: thrust_dynamics.m not run")
endif()

# ---- Titles and labels: refused where a comment cannot carry them ----------
# (one spec each, the message positioned on the value), and carried
# unchanged where it can: quotes, a backslash inside, %, HTML.
set(refused
  "title: \"ends in a backslash \\\\\"|'title' ends in a backslash, which would continue a C or C\\+\\+ comment"
  "title: \"a backslash and a space \\\\ \"|'title' ends in a backslash"
  "title: \"trigraph ??/\"|'title' contains '\\?\\?', which starts a trigraph"
  "title: \"closes */ a block comment\"|'title' contains '\\*/', which closes a block comment"
  "title: \"right-to-left \\u202E override\"|'title' contains the bidirectional formatting character U\\+202E"
  "title: \"next line \\u0085 here\"|'title' must be one line without control characters")
string(REGEX MATCH "\ntitle: [^\n]*\n" quad4_title "${quad4}")
string(REGEX MATCH "\ntitle: [^\n]*\n" thrust_title "${thrust}")
set(k 0)
foreach(case IN LISTS refused)
  string(FIND "${case}" "|" bar)
  string(SUBSTRING "${case}" 0 ${bar} line)
  math(EXPR after "${bar} + 1")
  string(SUBSTRING "${case}" ${after} -1 pattern)
  string(REPLACE "${quad4_title}" "\n${line}\n" spec "${quad4}")
  file(WRITE ${WORK_DIR}/titles/refused${k}.yaml "${spec}")
  foreach(command check compile)
    set(output "")
    if(command STREQUAL compile)
      set(output -o ${WORK_DIR}/titles/out${k})
    endif()
    execute_process(COMMAND ${AMBC} ${command} ${WORK_DIR}/titles/refused${k}.yaml ${output}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
    check_exit("${rc}" 2 "${command} with ${line}" "${out}" "${err}")
    if(NOT err MATCHES "refused${k}.yaml:[0-9]+:[0-9]+: error: ${pattern}")
      message(FATAL_ERROR "${command} with ${line}: expected a positioned '${pattern}', got: ${err}")
    endif()
  endforeach()
  if(EXISTS ${WORK_DIR}/titles/out${k})
    message(FATAL_ERROR "a refused title (${line}) wrote output")
  endif()
  math(EXPR k "${k} + 1")
endforeach()

set(title [=[quotes " and ', a \ inside, ?/ and ? ?, 50% of /2, <b>&amp;</b>, {{name}}, `id`, $(id) end]=])
string(REPLACE "\\" "\\\\" yaml_title "${title}")
string(REPLACE "\"" "\\\"" yaml_title "${yaml_title}")
string(REPLACE "${thrust_title}" "\ntitle: \"${yaml_title}\"\n" spec "${thrust}")
string(REPLACE "label: magnet 1 inner" "label: \"${yaml_title}\"" spec "${spec}")
file(WRITE ${WORK_DIR}/titles/tricky.yaml "${spec}")
execute_process(COMMAND ${AMBC} compile ${WORK_DIR}/titles/tricky.yaml -o ${WORK_DIR}/titles/out_tricky
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
check_exit("${rc}" 0 "compile with a tricky title" "${out}" "${err}")
file(READ ${WORK_DIR}/titles/out_tricky/thrust/thrust.hpp header)
string(FIND "${header}" "// thrust.hpp: ${title}\n" at_title)
string(FIND "${header}" "[${title}]\n" at_label)
if(at_title EQUAL -1 OR at_label EQUAL -1)
  message(FATAL_ERROR "thrust.hpp does not carry the title and label unchanged:\n${header}")
endif()
file(READ ${WORK_DIR}/titles/out_tricky/thrust/thrust.json json)
string(JSON json_title GET "${json}" title)
if(NOT json_title STREQUAL title)
  message(FATAL_ERROR "thrust.json's title is '${json_title}'")
endif()
file(WRITE ${WORK_DIR}/titles/use.cpp "#include \"thrust/thrust_dynamics.hpp\"\nint main() { return ambc::thrust::dynamics::circuit_count == 2 ? 0 : 1; }\n")
foreach(standard "-std=c++20" "-std=c++17;-trigraphs")
  execute_process(COMMAND ${CXX} ${standard} -Wall -Wextra -Werror -pedantic -fsyntax-only
                          -I${WORK_DIR}/titles/out_tricky -I${SOURCE_DIR}/runtime/include ${WORK_DIR}/titles/use.cpp
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  check_exit("${rc}" 0 "${CXX} ${standard} on thrust headers with a tricky title" "${out}" "${err}")
endforeach()
# The HTML report shows them as text (entities), the spec by its shown name.
execute_process(COMMAND ${AMBC} report ${WORK_DIR}/titles/tricky.yaml --html ${WORK_DIR}/titles/html
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
check_exit("${rc}" 0 "report --html with a tricky title" "${out}" "${err}")
file(READ ${WORK_DIR}/titles/html/index.html page)
set(html_title [=[quotes &quot; and &#39;, a \ inside, ?/ and ? ?, 50% of /2, &lt;b&gt;&amp;amp;&lt;/b&gt;, {{name}}, `id`, $(id) end]=])
string(FIND "${page}" "<h1>thrust: ${html_title}</h1>" at)
if(at EQUAL -1)
  message(FATAL_ERROR "index.html does not show the title as text: expected <h1>thrust: ${html_title}</h1>")
endif()
if(OCTAVE)
  execute_process(COMMAND ${OCTAVE} --no-gui --norc --quiet --eval "m = thrust_dynamics(); disp(size(m.Ki))"
                  WORKING_DIRECTORY ${WORK_DIR}/titles/out_tricky/thrust
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  check_exit("${rc}" 0 "Octave on thrust_dynamics.m with a tricky title" "${out}" "${err}")
endif()

# ---- gmsh and GetDP: a name with a SystemCall on a line of its own ----------
# The one finite-element run (--small, no convergence solve, a coarse mesh).
# gmsh's SystemCall runs the shell, which expands TMPDIR: the marker would
# be ${WORK_DIR}/fem/tmp_x.
set(fem_name "f\nSystemCall \"id > \${TMPDIR}_x\";\nx.yaml")
shown_name("${fem_name}" fem_shown)
file(MAKE_DIRECTORY ${WORK_DIR}/fem/tmp)
file(READ ${SOURCE_DIR}/specs/radial8_fem.yaml radial8_fem)
file(WRITE "${WORK_DIR}/fem/${fem_name}" "${radial8_fem}")
execute_process(COMMAND ${CMAKE_COMMAND} -E env TMPDIR=${WORK_DIR}/fem/tmp
                        ${AMBC} fem "${WORK_DIR}/fem/${fem_name}" --small --no-convergence --mesh 0.5 -o ${WORK_DIR}/fem/out
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
if(EXISTS ${WORK_DIR}/fem/tmp_x)
  message(FATAL_ERROR "gmsh or GetDP ran the spec's file name as code (${WORK_DIR}/fem/tmp_x exists)")
endif()
check_exit("${rc}" 0 "ambc fem under the hostile name" "${out}" "${err}")
foreach(file model.geo model.pro)
  file(STRINGS ${WORK_DIR}/fem/out/${file} first LIMIT_COUNT 1)
  string(FIND "${first}" "// ${fem_shown}: 2-D " at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "${file} starts '${first}', not with the shown name ${fem_shown}")
  endif()
  file(STRINGS ${WORK_DIR}/fem/out/${file} calls REGEX "^ *SystemCall")
  if(calls)
    message(FATAL_ERROR "${file} carries the name's SystemCall: ${calls}")
  endif()
endforeach()
expect_json_spec(${WORK_DIR}/fem/out/fem.json "${fem_name}")
message(STATUS "hostile file names and titles stay text (C++, Octave, gmsh, GetDP)")
