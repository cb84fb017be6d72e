# The command line as a user meets it. SPEC names the good spec it compiles
# (default radial8), with POLES and COILS its pole and independent-current counts.
if(NOT SPEC)
  set(SPEC radial8)
  set(POLES 8)
  set(COILS 7)
endif()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(expect_run expected_rc)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "expected exit ${expected_rc}, got ${rc}: ${ARGN}\nstdout: ${out}\nstderr: ${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

# check: a good spec passes, a bad one gives file:line:col and exit 2.
expect_run(0 ${AMBC} check ${SOURCE_DIR}/specs/${SPEC}.yaml)
if(NOT last_out MATCHES "ok: ${POLES} poles, ${COILS} independent currents, 2 dofs")
  message(FATAL_ERROR "unexpected check output: ${last_out}")
endif()
file(WRITE ${WORK_DIR}/bad.yaml "name: bad\nparameters: {g0: 1.0e-3}\ndofs: [x]\npoles:\n  - {gap: g0 - x, area: -1, turns: 10}\n  - {gap: g0 + x, area: 1, turns: 10}\n")
expect_run(2 ${AMBC} check ${WORK_DIR}/bad.yaml)
if(NOT last_err MATCHES "bad.yaml:5:[0-9]+: error: pole 1 has a non-positive area")
  message(FATAL_ERROR "unexpected diagnostic: ${last_err}")
endif()

# compile: nothing is written when any spec is bad, and earlier output survives.
expect_run(2 ${AMBC} compile ${WORK_DIR}/bad.yaml -o ${WORK_DIR}/out_none)
if(EXISTS ${WORK_DIR}/out_none)
  message(FATAL_ERROR "a failed compile created ${WORK_DIR}/out_none")
endif()
expect_run(0 ${AMBC} compile ${SOURCE_DIR}/specs/${SPEC}.yaml -o ${WORK_DIR}/out)
file(READ ${WORK_DIR}/out/${SPEC}/${SPEC}.hpp before)
expect_run(2 ${AMBC} compile ${SOURCE_DIR}/specs/${SPEC}.yaml ${WORK_DIR}/bad.yaml -o ${WORK_DIR}/out)
file(READ ${WORK_DIR}/out/${SPEC}/${SPEC}.hpp after)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "a failed compile changed earlier output")
endif()
file(GLOB leftovers ${WORK_DIR}/out/${SPEC}/*.tmp*)
if(leftovers)
  message(FATAL_ERROR "temporary files left behind: ${leftovers}")
endif()

# An error found only after derivation (no current pushes the dof) is a spec
# error too: exit 2, file:line:col at the dof, nothing written.
expect_run(2 ${AMBC} compile ${SOURCE_DIR}/tests/bad/dof_forces_cancel.yaml -o ${WORK_DIR}/out_singular)
if(NOT last_err MATCHES "dof_forces_cancel.yaml:3:8: error: no current makes a force on dof 'x'")
  message(FATAL_ERROR "unexpected diagnostic: ${last_err}")
endif()
if(EXISTS ${WORK_DIR}/out_singular)
  message(FATAL_ERROR "a singular spec's compile created ${WORK_DIR}/out_singular")
endif()

# compile into a path that cannot be a directory: exit 1, a message, no crash.
file(WRITE ${WORK_DIR}/not_a_dir "")
expect_run(1 ${AMBC} compile ${SOURCE_DIR}/specs/${SPEC}.yaml -o ${WORK_DIR}/not_a_dir)
if(NOT last_err MATCHES "ambc: error:")
  message(FATAL_ERROR "unexpected message for an unwritable output: ${last_err}")
endif()

# report --json: one object with the contract's keys.
expect_run(0 ${AMBC} report ${SOURCE_DIR}/specs/${SPEC}.yaml --json)
foreach(key name dofs coils poles V K X)
  string(JSON value ERROR_VARIABLE missing GET "${last_out}" ${key})
  if(missing)
    message(FATAL_ERROR "report --json lacks '${key}': ${missing}")
  endif()
endforeach()
string(JSON coils GET "${last_out}" coils)
string(JSON rows LENGTH "${last_out}" V)
if(NOT coils EQUAL COILS OR NOT rows EQUAL POLES)
  message(FATAL_ERROR "report --json: coils=${coils}, V rows=${rows}")
endif()

# a missing spec file: exit 2 and the file named.
expect_run(2 ${AMBC} check ${WORK_DIR}/no_such.yaml)
if(NOT last_err MATCHES "no_such.yaml")
  message(FATAL_ERROR "unexpected message for a missing file: ${last_err}")
endif()
message(STATUS "command line behaves")
