# No user file lost (issue 24): what `ambc compile` and `ambc report --html`
# find where they write, and what they do with it. ambc removes or replaces
# only what it can prove it wrote; everything else is refused with a message
# and left as it was. And an interrupted compile (SIGINT while it writes)
# leaves no staging folder, and one while report --html draws its figures
# leaves no gnuplot folder. About 3 s.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(expect_run expected_rc)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  if(NOT rc STREQUAL expected_rc)
    message(FATAL_ERROR "expected exit ${expected_rc}, got ${rc}: ${ARGN}\nstdout: ${out}\nstderr: ${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

function(expect_match text regex what)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: expected /${regex}/ in:\n${text}")
  endif()
endfunction()

# Every entry under a folder, recursively, with each file's content: to
# compare a tree before and after.
function(snapshot dir var)
  file(GLOB_RECURSE files LIST_DIRECTORIES true RELATIVE ${dir} ${dir}/*)
  list(SORT files)
  set(text "")
  foreach(f ${files})
    if(IS_SYMLINK ${dir}/${f})
      file(READ_SYMLINK ${dir}/${f} target)
      string(APPEND text "|${f}->${target}")
    elseif(IS_DIRECTORY ${dir}/${f})
      string(APPEND text "|${f}/")
    else()
      file(READ ${dir}/${f} content HEX)
      string(MD5 sum "${content}")
      string(APPEND text "|${f}:${sum}")
    endif()
  endforeach()
  set(${var} "${text}" PARENT_SCOPE)
endfunction()

function(expect_unchanged dir before what)
  snapshot(${dir} now)
  if(NOT now STREQUAL before)
    message(FATAL_ERROR "${what} changed ${dir}:\nbefore ${before}\nafter  ${now}")
  endif()
endfunction()

# ambc's own temporaries: staging folders and their markers.
function(expect_no_staging dir what)
  file(GLOB left LIST_DIRECTORIES true ${dir}/tiny.tmp.[1-9]* ${dir}/*/*.tmp.*)
  list(FILTER left EXCLUDE REGEX "backup|999999999|tiny.tmp.4194304")
  if(left)
    message(FATAL_ERROR "${what}: staging left behind: ${left}")
  endif()
endfunction()

set(tiny_base "name: tiny\nparameters: {g0: 1.0e-3, N: 100}\ndofs: [x]\npoles:\n  - {gap: g0 - x, area: 1.0e-4, turns: N}\n  - {gap: g0 + x, area: 2.0e-4, turns: N}\n")
file(WRITE ${WORK_DIR}/tiny_bias.yaml "${tiny_base}iron: {saturation: 1.2}\n")
file(WRITE ${WORK_DIR}/tiny_plain.yaml "${tiny_base}")
set(out ${WORK_DIR}/out)
set(tiny ${out}/tiny)
expect_run(0 ${AMBC} compile -q ${WORK_DIR}/tiny_bias.yaml -o ${out})

# ---- <name>/ holds a directory of an output's name, with the user's file in it ----
file(REMOVE ${tiny}/tiny_bias.hpp)
file(MAKE_DIRECTORY ${tiny}/tiny_bias.hpp)
file(WRITE ${tiny}/tiny_bias.hpp/precious.txt "mine")
snapshot(${out} before)
foreach(spec tiny_plain tiny_bias)
  expect_run(1 ${AMBC} compile ${WORK_DIR}/${spec}.yaml -o ${out})
  expect_match("${last_err}" "it holds tiny_bias.hpp, a directory of an output's name, which ambc did not write"
               "a directory named as an output (${spec})")
  expect_unchanged(${out} "${before}" "a refused compile (${spec})")
endforeach()
file(REMOVE_RECURSE ${tiny}/tiny_bias.hpp)

# ---- a link named as an output, a file ambc's temporaries' names once had ----------
file(WRITE ${WORK_DIR}/elsewhere.txt "mine")
file(CREATE_LINK ${WORK_DIR}/elsewhere.txt ${tiny}/tiny_bias.hpp SYMBOLIC)
snapshot(${out} before)
expect_run(1 ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${out})
expect_match("${last_err}" "it holds tiny_bias.hpp, a symbolic link of an output's name" "a link named as an output")
expect_unchanged(${out} "${before}" "a refused compile (link)")
file(REMOVE ${tiny}/tiny_bias.hpp)
file(WRITE ${tiny}/tiny.hpp.tmp.1.mynotes "my notes")
snapshot(${out} before)
expect_run(1 ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${out})
expect_match("${last_err}" "it holds tiny.hpp.tmp.1.mynotes, which ambc did not write" "a file named like an old temporary")
expect_unchanged(${out} "${before}" "a refused compile (old temporary's name)")
file(REMOVE ${tiny}/tiny.hpp.tmp.1.mynotes)
# The folder itself a link: refused, the target untouched.
file(RENAME ${tiny} ${WORK_DIR}/real_tiny)
file(CREATE_LINK ${WORK_DIR}/real_tiny ${tiny} SYMBOLIC)
snapshot(${WORK_DIR}/real_tiny before)
expect_run(1 ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${out})
expect_match("${last_err}" "tiny: it is a symbolic link" "the folder a link")
expect_unchanged(${WORK_DIR}/real_tiny "${before}" "a refused compile (folder a link)")
file(REMOVE ${tiny})
file(RENAME ${WORK_DIR}/real_tiny ${tiny})

# ---- the user's folders beside <name>/ that look like ambc's staging -----------------
# (no marker: not ambc's, whatever the process id in the name)
foreach(folder tiny.tmp.0.backup tiny.tmp.999999999 tiny.tmp.4194304)
  file(MAKE_DIRECTORY ${out}/${folder})
  file(WRITE ${out}/${folder}/tiny.hpp "mine")
endforeach()
file(WRITE ${out}/tiny.tmp.4194304.mynotes "mine")
snapshot(${out} before)
expect_run(0 ${AMBC} compile ${WORK_DIR}/tiny_bias.yaml -o ${out})
foreach(folder tiny.tmp.0.backup tiny.tmp.999999999 tiny.tmp.4194304)
  file(READ ${out}/${folder}/tiny.hpp kept)
  if(NOT kept STREQUAL "mine")
    message(FATAL_ERROR "a compile changed the user's ${folder}/tiny.hpp")
  endif()
endforeach()
if(NOT EXISTS ${out}/tiny.tmp.4194304.mynotes)
  message(FATAL_ERROR "a compile removed the user's tiny.tmp.4194304.mynotes")
endif()
expect_no_staging(${out} "a compile beside the user's folders")

# ---- a killed compile's staging: removed by the next, unless it holds a user's file ----
expect_run(0 ${AMBC} compile -q ${WORK_DIR}/tiny_bias.yaml -o ${out})
execute_process(COMMAND ${CMAKE_COMMAND} -E env AMBC_TEST_CRASH_AT=staging ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${out}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
file(GLOB killed LIST_DIRECTORIES true ${out}/tiny.tmp.[1-9]*)
list(FILTER killed EXCLUDE REGEX "999999999|4194304")
list(FILTER killed EXCLUDE REGEX "\\.ambc$")
list(LENGTH killed n)
if(NOT n EQUAL 1 OR NOT EXISTS ${killed}.ambc)
  message(FATAL_ERROR "a kill while staging left [${killed}] (rc ${rc}), expected one staging folder and its marker")
endif()
file(WRITE ${killed}/precious.txt "mine")
expect_run(0 ${AMBC} compile ${WORK_DIR}/tiny_bias.yaml -o ${out})
expect_match("${last_err}" "warning: left [^\n]*tiny.tmp.[0-9]+, a staging folder of ambc's, where it is" "a staging folder holding a user's file")
file(READ ${killed}/precious.txt kept)
if(NOT kept STREQUAL "mine")
  message(FATAL_ERROR "a compile removed a user's file from a stale staging folder")
endif()
file(REMOVE ${killed}/precious.txt)
expect_run(0 ${AMBC} compile ${WORK_DIR}/tiny_bias.yaml -o ${out})
if(EXISTS ${killed} OR EXISTS ${killed}.ambc)
  message(FATAL_ERROR "a killed run's staging folder survived the next compile")
endif()

# ---- SIGINT while writing: the staging folder goes, the old set stays whole ------------
snapshot(${tiny} with_bias)
foreach(point staging staged)
  # (env --default-signal: a test run in the background starts with SIGINT ignored)
  execute_process(COMMAND env --default-signal=INT AMBC_TEST_SIGNAL_AT=${point} ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${out}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err TIMEOUT 60)
  if(rc STREQUAL "0" OR NOT rc MATCHES "[A-Za-z]")  # a signal, not an exit status
    message(FATAL_ERROR "SIGINT at '${point}': exit ${rc}, expected death by the signal: ${err}")
  endif()
  expect_no_staging(${out} "SIGINT at '${point}'")
  expect_unchanged(${tiny} "${with_bias}" "SIGINT at '${point}'")
endforeach()
execute_process(COMMAND env --default-signal=INT AMBC_TEST_SIGNAL_AT=published ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${out}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET TIMEOUT 60)
expect_no_staging(${out} "SIGINT after publishing")
if(EXISTS ${tiny}/tiny_bias.hpp OR NOT EXISTS ${tiny}/tiny.hpp)
  message(FATAL_ERROR "SIGINT after publishing: not the new set")
endif()

# ---- -o a file: refused before any solving -----------------------------------------
file(WRITE ${WORK_DIR}/afile "mine")
expect_run(1 ${AMBC} compile --verbose ${WORK_DIR}/tiny_bias.yaml -o ${WORK_DIR}/afile)
expect_match("${last_err}" "afile: it exists and is not a directory" "-o a file")
if(last_err MATCHES "solving")
  message(FATAL_ERROR "-o a file: refused only after solving:\n${last_err}")
endif()

# ---- report --html: its own index.html replaced, anyone else's refused ---------------
set(html ${WORK_DIR}/html)
file(MAKE_DIRECTORY ${html})
file(WRITE ${html}/index.html "<p>my page</p>\n")
expect_run(1 ${AMBC} report ${WORK_DIR}/tiny_plain.yaml --html ${html})
expect_match("${last_err}" "index.html: a file ambc did not write is there" "a user's index.html")
file(READ ${html}/index.html kept)
if(NOT kept STREQUAL "<p>my page</p>\n")
  message(FATAL_ERROR "a user's index.html changed")
endif()
file(REMOVE ${html}/index.html)
expect_run(0 ${AMBC} report ${WORK_DIR}/tiny_plain.yaml --html ${html})
expect_run(0 ${AMBC} report ${WORK_DIR}/tiny_plain.yaml --html ${html})  # its own: replaced
file(READ ${html}/index.html page)
expect_match("${page}" "<!-- ambc fingerprint: [0-9a-f]+ -->\n$" "the page's fingerprint")
file(APPEND ${html}/index.html "<!-- my edit -->\n")
snapshot(${html} before)
expect_run(1 ${AMBC} report ${WORK_DIR}/tiny_plain.yaml --html ${html})
expect_match("${last_err}" "edited since ambc wrote it" "an edited index.html")
expect_unchanged(${html} "${before}" "a refused report (edited page)")
file(GLOB left ${html}/*.tmp.*)
if(left)
  message(FATAL_ERROR "report --html left ${left}")
endif()

# ---- SIGINT while report --html draws: gnuplot's folder goes, no page is written ------
# (a 2-dof ring, whose report draws a polar figure with gnuplot)
file(WRITE ${WORK_DIR}/ring.yaml "name: ring
parameters: {g0: 1.0e-3, N: 100}
dofs: [x, y]
poles:
  - ring: {count: 8, first_angle: 0, gap: g0 - x*cos(theta) - y*sin(theta), area: 1.0e-4, turns: N}
iron: {saturation: 1.2}
")
set(plot_tmp ${WORK_DIR}/plot_tmp)
set(plot_html ${WORK_DIR}/plot_html)
file(MAKE_DIRECTORY ${plot_tmp})
execute_process(COMMAND env --default-signal=INT TMPDIR=${plot_tmp} AMBC_TEST_SIGNAL_AT=plotting
                        ${AMBC} report ${WORK_DIR}/ring.yaml --html ${plot_html}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err TIMEOUT 120)
if(rc STREQUAL "0" OR NOT rc MATCHES "[A-Za-z]")  # a signal, not an exit status
  message(FATAL_ERROR "SIGINT while plotting: exit ${rc}, expected death by the signal: ${err}")
endif()
file(GLOB left LIST_DIRECTORIES true ${plot_tmp}/*)
if(left)
  message(FATAL_ERROR "SIGINT while plotting left ${left}")
endif()
if(EXISTS ${plot_html}/index.html)
  message(FATAL_ERROR "SIGINT while plotting wrote ${plot_html}/index.html")
endif()
message(STATUS "compile and report --html remove and replace only their own files")
