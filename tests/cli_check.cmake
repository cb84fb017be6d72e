# The command line as a user meets it. SPEC names the good spec it compiles
# (default radial8), with POLES, COILS and CURRENTS its pole, coil and
# independent-current counts.
if(NOT SPEC)
  set(SPEC radial8)
  set(POLES 8)
  set(COILS 8)
  set(CURRENTS 7)
endif()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(expect_run expected_rc)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL expected_rc)
    message(FATAL_ERROR "expected exit ${expected_rc}, got ${rc}: ${ARGN}\nstdout: ${out}\nstderr: ${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

# A run that must die (the write hooks below kill it): any failure will do.
function(expect_killed)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(rc STREQUAL "0")
    message(FATAL_ERROR "expected a killed run, got exit 0: ${ARGN}")
  endif()
endfunction()

function(expect_match text regex what)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: expected /${regex}/ in:\n${text}")
  endif()
endfunction()

function(expect_no_match text regex what)
  if(text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: did not expect /${regex}/ in:\n${text}")
  endif()
endfunction()

# Every file of a folder with its content, to compare a set before and after.
function(snapshot dir var)
  file(GLOB files RELATIVE ${dir} ${dir}/*)
  list(SORT files)
  set(text "${files}")
  foreach(f ${files})
    file(READ ${dir}/${f} content HEX)
    string(MD5 sum "${content}")
    string(APPEND text "|${f}:${sum}")
  endforeach()
  set(${var} "${text}" PARENT_SCOPE)
endfunction()

function(expect_no_temporaries dir)
  file(GLOB left LIST_DIRECTORIES true ${dir}/*.tmp.* ${dir}/*/*.tmp.*)
  if(left)
    message(FATAL_ERROR "temporaries left behind: ${left}")
  endif()
endfunction()

set(good ${SOURCE_DIR}/specs/${SPEC}.yaml)

# This test's own small spec, fast to compile:
# A 2-pole, 1-dof actuator: with iron.saturation it asks for a bias header
# (written even though these coils cannot be linearized), without it not.
set(tiny_base "name: tiny\nparameters: {g0: 1.0e-3, N: 100}\ndofs: [x]\npoles:\n  - {gap: g0 - x, area: 1.0e-4, turns: N}\n  - {gap: g0 + x, area: 2.0e-4, turns: N}\n")
file(WRITE ${WORK_DIR}/tiny_bias.yaml "${tiny_base}iron: {saturation: 1.2}\n")
file(WRITE ${WORK_DIR}/tiny_plain.yaml "${tiny_base}")
string(REPLACE "N: 100" "N: 120" tiny_other "${tiny_base}")
file(WRITE ${WORK_DIR}/tiny_other.yaml "${tiny_other}")

# ---- check: parse and validate, no solving -----------------------------------
expect_run(0 ${AMBC} check ${good})
expect_match("${last_out}" "ok: ${POLES} poles, ${COILS} coils, ${CURRENTS} independent currents, 2 dofs" "check")
file(WRITE ${WORK_DIR}/bad.yaml "name: bad\nparameters: {g0: 1.0e-3}\ndofs: [x]\npoles:\n  - {gap: g0 - x, area: -1, turns: 10}\n  - {gap: g0 + x, area: 1, turns: 10}\n")
expect_run(2 ${AMBC} check ${WORK_DIR}/bad.yaml)
expect_match("${last_err}" "bad.yaml:5:[0-9]+: error: pole 1 has a non-positive area" "diagnostic")
# A 12-pole ring under `faults: all` (4095 failure cases to solve at compile
# time): check derives and checks the model, and solves none of them.
file(READ ${SOURCE_DIR}/specs/radial8.yaml ring)
string(REPLACE "count: 8" "count: 12" ring "${ring}")
string(REGEX REPLACE "faults: [^\n]*" "faults: all" ring "${ring}")
file(WRITE ${WORK_DIR}/ring12.yaml "${ring}")
expect_run(0 ${AMBC} check --verbose ${WORK_DIR}/ring12.yaml)
expect_match("${last_err}" "deriving the model" "check --verbose")
expect_no_match("${last_err}" "solving" "check must not solve")
expect_match("${last_out}" "ok: 12 poles, 12 coils" "check of the 12-pole ring")

# ---- exit codes: 0 ok, 1 I/O, 2 bad spec, 64 usage ---------------------------
expect_run(64 ${AMBC})
expect_match("${last_err}" "no command given" "no arguments")
expect_run(0 ${AMBC} help)
expect_match("${last_out}" "Exit status:.*64" "ambc help")
expect_run(0 ${AMBC} --help)
expect_match("${last_out}" "Exit status:.*0   success.*1   .*2   .*64  " "ambc --help")
expect_run(0 ${AMBC} help compile)
expect_match("${last_out}" "--output" "ambc help compile")
expect_run(0 ${AMBC} --version)
expect_run(64 ${AMBC} frobnicate ${good})
expect_match("${last_err}" "unknown command 'frobnicate'" "unknown command")
expect_run(64 ${AMBC} check --no-such-option ${good})
expect_run(64 ${AMBC} report ${good} ${good})
expect_run(64 ${AMBC} compile)
# (through sh: an empty argument does not survive a CMake list)
expect_run(64 sh -c "exec \"$0\" compile \"$1\" -o ''" ${AMBC} ${good})
expect_match("${last_err}" "-o: the directory name is empty" "-o \"\"")
expect_run(64 ${AMBC} compile --quiet --verbose ${good} -o ${WORK_DIR}/never)
# A spec that cannot be read is an I/O error, named.
expect_run(1 ${AMBC} check ${WORK_DIR}/no_such.yaml)
expect_match("${last_err}" "no_such.yaml" "a missing file")

# ---- a failed write to standard output is an error ---------------------------
foreach(command "report;${WORK_DIR}/tiny_bias.yaml;--json" "check;${good}" "outputs;${good}")
  execute_process(COMMAND ${AMBC} ${command} OUTPUT_FILE /dev/full RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 1 OR NOT err MATCHES "cannot write to standard output: No space left on device")
    message(FATAL_ERROR "ambc ${command} > /dev/full: exit ${rc}, stderr: ${err}")
  endif()
endforeach()

# ---- compile: nothing is written when any spec is bad, earlier output survives
expect_run(2 ${AMBC} compile ${WORK_DIR}/bad.yaml -o ${WORK_DIR}/out_none)
if(EXISTS ${WORK_DIR}/out_none)
  message(FATAL_ERROR "a failed compile created ${WORK_DIR}/out_none")
endif()
# (--verbose: every stage on stderr as it begins and ends; the solve is the
# one long stage, so the default shows it too once it passes a second.)
expect_run(0 ${AMBC} compile --verbose ${good} -o ${WORK_DIR}/out/)
expect_match("${last_err}" "ambc: ${SPEC}: solving the bias linearization[^\n]*\\.\\.\\." "--verbose: a stage begins")
expect_match("${last_err}" "ambc: ${SPEC}: solving the bias linearization[^\n]* done \\([0-9.]+ s\\)" "--verbose: and ends")
# -o with a trailing slash: clean paths in what it prints.
expect_match("${last_out}" "wrote ${WORK_DIR}/out/${SPEC}/${SPEC}.hpp" "-o DIR/")
expect_no_match("${last_out}" "//" "-o DIR/")
file(READ ${WORK_DIR}/out/${SPEC}/${SPEC}.hpp before)
expect_run(2 ${AMBC} compile ${good} ${WORK_DIR}/bad.yaml -o ${WORK_DIR}/out)
file(READ ${WORK_DIR}/out/${SPEC}/${SPEC}.hpp after)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "a failed compile changed earlier output")
endif()
expect_no_temporaries(${WORK_DIR}/out)

# An error found only after derivation (no current pushes the dof) is a spec
# error too: exit 2, file:line:col at the dof, nothing written.
expect_run(2 ${AMBC} compile ${SOURCE_DIR}/tests/bad/dof_forces_cancel.yaml -o ${WORK_DIR}/out_singular)
expect_match("${last_err}" "dof_forces_cancel.yaml:3:8: error: no current makes a force on dof 'x'" "singular spec")
if(EXISTS ${WORK_DIR}/out_singular)
  message(FATAL_ERROR "a singular spec's compile created ${WORK_DIR}/out_singular")
endif()

# compile into a path that cannot be a directory: exit 1, a message, no crash.
file(WRITE ${WORK_DIR}/not_a_dir "")
expect_run(1 ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${WORK_DIR}/not_a_dir)
expect_match("${last_err}" "ambc: error:" "unwritable output")

# ---- report --json: one object with the contract's keys ----------------------
expect_run(0 ${AMBC} report ${good} --json)
foreach(key name dofs coils independent_currents poles V K X)
  string(JSON value ERROR_VARIABLE missing GET "${last_out}" ${key})
  if(missing)
    message(FATAL_ERROR "report --json lacks '${key}': ${missing}")
  endif()
endforeach()
string(JSON coils GET "${last_out}" coils)
string(JSON currents GET "${last_out}" independent_currents)
string(JSON rows LENGTH "${last_out}" V)
if(NOT coils EQUAL COILS OR NOT currents EQUAL CURRENTS OR NOT rows EQUAL POLES)
  message(FATAL_ERROR "report --json: coils=${coils}, independent_currents=${currents}, V rows=${rows}")
endif()

# ---- outputs: the files compile writes, known without solving ----------------
expect_run(0 ${AMBC} outputs ${good} -o ${WORK_DIR}/out/)
string(STRIP "${last_out}" listed)
string(REPLACE "\n" ";" listed "${listed}")
file(GLOB written ${WORK_DIR}/out/${SPEC}/*)
list(SORT listed)
list(SORT written)
if(NOT listed STREQUAL written)
  message(FATAL_ERROR "ambc outputs: [${listed}], compile wrote [${written}]")
endif()

# ---- a spec's files as one set -----------------------------------------------
set(sets ${WORK_DIR}/sets)
set(tiny ${sets}/tiny)

# --quiet: nothing on stdout or stderr when all is well.
expect_run(0 ${AMBC} compile -q ${WORK_DIR}/tiny_bias.yaml -o ${sets})
if(NOT last_out STREQUAL "" OR NOT last_err STREQUAL "")
  message(FATAL_ERROR "compile --quiet printed:\n${last_out}\n${last_err}")
endif()
if(NOT EXISTS ${tiny}/tiny_bias.hpp)
  message(FATAL_ERROR "no tiny_bias.hpp: ${last_out}")
endif()
file(READ ${tiny}/tiny_bias.hpp bias_header)
expect_match("${bias_header}" "base_case_linearized = false" "an infeasible bias header says so")

# Unchanged content keeps its time stamp (a build does not redo what includes it).
execute_process(COMMAND touch -d @1000000000 ${tiny}/tiny.hpp ${tiny}/tiny_bias.hpp)
expect_run(0 ${AMBC} compile ${WORK_DIR}/tiny_bias.yaml -o ${sets})
expect_match("${last_out}" "unchanged ${tiny}/tiny.hpp" "an unchanged file")
execute_process(COMMAND stat -c %Y ${tiny}/tiny.hpp OUTPUT_VARIABLE stamp OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT stamp STREQUAL "1000000000")
  message(FATAL_ERROR "an unchanged tiny.hpp got a new time stamp (${stamp})")
endif()

# An output the spec no longer asks for is removed, and the compile says so.
expect_run(0 ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${sets})
if(EXISTS ${tiny}/tiny_bias.hpp)
  message(FATAL_ERROR "the stale tiny_bias.hpp survived a compile without iron.saturation")
endif()
expect_match("${last_err}" "warning: removed ${tiny}/tiny_bias.hpp" "a removed output")
expect_no_temporaries(${sets})

# A file ambc did not write is never replaced away.
file(WRITE ${tiny}/notes.txt "mine")
snapshot(${tiny} kept)
expect_run(1 ${AMBC} compile ${WORK_DIR}/tiny_bias.yaml -o ${sets})
expect_match("${last_err}" "notes.txt, which ambc did not write" "a foreign file")
snapshot(${tiny} now)
if(NOT kept STREQUAL now)
  message(FATAL_ERROR "a refused compile changed ${tiny}")
endif()
file(REMOVE ${tiny}/notes.txt)

# What ambc may remove beside and inside the folder (killed runs' staging
# folders, and only those) is tests/output_safety_check.cmake's.

# Killed while writing (AMBC_TEST_CRASH_AT, a hook for this test only): before
# the new set takes the old one's place, the old set is whole; after, the new
# set is whole; never the new tiny.hpp beside the old tiny_bias.hpp. The next
# compile cleans up.
snapshot(${tiny} with_bias)
foreach(point staging staged)
  expect_killed(${CMAKE_COMMAND} -E env AMBC_TEST_CRASH_AT=${point} ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${sets})
  snapshot(${tiny} now)
  if(NOT now STREQUAL with_bias)
    message(FATAL_ERROR "killed at '${point}': the old set changed:\n${with_bias}\n${now}")
  endif()
endforeach()
expect_run(0 ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${sets})
expect_no_temporaries(${sets})
snapshot(${tiny} plain)
expect_run(0 ${AMBC} compile ${WORK_DIR}/tiny_bias.yaml -o ${sets})
expect_killed(${CMAKE_COMMAND} -E env AMBC_TEST_CRASH_AT=published ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${sets})
snapshot(${tiny} now)
if(NOT now STREQUAL plain)
  message(FATAL_ERROR "killed after publishing: not the whole new set:\n${plain}\n${now}")
endif()
expect_run(0 ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml -o ${sets})
expect_no_temporaries(${sets})

# The same spec twice, or two specs of one name: refused before anything is written.
expect_run(64 ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml ${WORK_DIR}/tiny_plain.yaml -o ${WORK_DIR}/twice)
expect_match("${last_err}" "is given twice" "the same spec twice")
expect_run(2 ${AMBC} compile ${WORK_DIR}/tiny_plain.yaml ${WORK_DIR}/tiny_other.yaml -o ${WORK_DIR}/twice)
expect_match("${last_err}" "tiny_other.yaml: error: its name 'tiny' is also that of" "two specs of one name")
if(EXISTS ${WORK_DIR}/twice)
  message(FATAL_ERROR "a refused compile created ${WORK_DIR}/twice")
endif()

# A full disk (here the file size limit, which fails a write as a full disk
# does) gives its reason and leaves the old set.
snapshot(${tiny} plain)
execute_process(COMMAND sh -c "trap '' XFSZ; ulimit -f 8; exec \"$0\" compile \"$1\" -o \"$2\"" ${AMBC} ${WORK_DIR}/tiny_other.yaml ${sets}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "cannot write ${tiny}/tiny[^ ]*: File too large")
  message(FATAL_ERROR "a write over the size limit: exit ${rc}, stderr: ${err}")
endif()
snapshot(${tiny} now)
if(NOT now STREQUAL plain)
  message(FATAL_ERROR "a failed write changed the old set")
endif()
expect_no_temporaries(${sets})
# ---- fem: needs a geometry, names a missing solver ---------------------------
expect_run(0 ${AMBC} help fem)
expect_match("${last_out}" "--mesh" "ambc help fem")
expect_run(2 ${AMBC} fem ${WORK_DIR}/tiny_bias.yaml -o ${WORK_DIR}/fem_never)
expect_match("${last_err}" "needs a `geometry:` block" "fem without geometry")
expect_run(1 ${CMAKE_COMMAND} -E env PATH=/nonexistent ${AMBC} fem ${SOURCE_DIR}/specs/radial8_fem.yaml --small
           -o ${WORK_DIR}/fem_never)
expect_match("${last_err}" "gmsh is not installed" "fem without gmsh")
if(EXISTS ${WORK_DIR}/fem_never)
  message(FATAL_ERROR "a failed ambc fem left ${WORK_DIR}/fem_never")
endif()
message(STATUS "command line behaves")
