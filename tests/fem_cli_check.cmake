# `ambc fem` as a user meets it when things go wrong (issue 24): bad options
# and output folders refused before any solving, geometry that no mesh could
# resolve refused at its position, and gmsh runs that fail, hang or are
# interrupted leave no process and no temporary behind. gmsh here is a fake
# (a shell script first on PATH) that fails, or hangs with a child of its
# own, so that none of this needs a real mesh: about 5 s. The real gmsh and
# GetDP leave nothing either: tests/unit/test_fem.cpp checks its TMPDIR.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/tmp ${WORK_DIR}/fake)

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

function(expect_no_match text regex what)
  if(text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: did not expect /${regex}/ in:\n${text}")
  endif()
endfunction()

# Nothing of ambc's in its temporary directory, and no fake gmsh (nor its
# child) still running.
function(expect_nothing_left what)
  file(GLOB left LIST_DIRECTORIES true ${WORK_DIR}/tmp/*)
  if(left)
    message(FATAL_ERROR "${what}: left in TMPDIR: ${left}")
  endif()
  if(EXISTS ${WORK_DIR}/fake/pids)
    file(STRINGS ${WORK_DIR}/fake/pids pids)
    foreach(pid ${pids})
      # (a zombie, killed and not yet reaped by whoever adopted it, has ended)
      execute_process(COMMAND ps -o stat= -p ${pid} OUTPUT_VARIABLE state ERROR_QUIET)
      string(STRIP "${state}" state)
      if(state AND NOT state MATCHES "^Z")
        execute_process(COMMAND kill -9 ${pid})
        message(FATAL_ERROR "${what}: process ${pid} of the fake gmsh still runs (${state})")
      endif()
    endforeach()
    file(REMOVE ${WORK_DIR}/fake/pids)
  endif()
endfunction()

# The fake gmsh: FAKE_GMSH=fail prints an error and exits 1; FAKE_GMSH=hang
# starts a child and waits for it, for ten minutes. Each notes its pids.
file(WRITE ${WORK_DIR}/fake/gmsh "#!/bin/sh
echo $$ >> \"${WORK_DIR}/fake/pids\"
if [ \"$FAKE_GMSH\" = fail ]; then echo 'Error   : fake gmsh: cannot mesh this'; exit 1; fi
sleep 600 &
echo $! >> \"${WORK_DIR}/fake/pids\"
wait
")
file(CHMOD ${WORK_DIR}/fake/gmsh PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
set(env ${CMAKE_COMMAND} -E env TMPDIR=${WORK_DIR}/tmp "PATH=${WORK_DIR}/fake:$ENV{PATH}")

# A spec with a cross-section and no B_sat: nothing to solve before the FE check.
set(base "name: femcli
parameters: {g0: 1.0e-3, A: 4.91e-4, N: 200, L: 24.55e-3}
dofs: [x, y]
poles:
  - ring: {count: 8, first_angle: 0, gap: g0 - x*cos(theta) - y*sin(theta), area: A, turns: N}
geometry:
  rotor_radius: 40e-3
  shaft_radius: 20e-3
  pole_width: A/L
  slot_depth: 25e-3
  back_iron: 20e-3
  stack_length: L
")
file(WRITE ${WORK_DIR}/femcli.yaml "${base}")
set(spec ${WORK_DIR}/femcli.yaml)

# ---- the command line ----------------------------------------------------------
expect_run(64 sh -c "exec \"$0\" fem \"$1\" -o ''" ${AMBC} ${spec})
expect_match("${last_err}" "-o: the directory name is empty" "fem -o ''")
foreach(option "--mesh;nan" "--mesh;inf" "--mesh;-nan" "--displacement;nan" "--displacement;1e999" "--time-limit;nan"
               "--time-limit;0")
  expect_run(64 ${AMBC} fem ${spec} ${option})
  expect_match("${last_err}" "is not a number from" "fem ${option}")
endforeach()

# ---- output folders: checked before solving --------------------------------------
file(WRITE ${WORK_DIR}/afile "mine")
expect_run(1 ${env} FAKE_GMSH=fail ${AMBC} fem ${spec} -o ${WORK_DIR}/afile)
expect_match("${last_err}" "afile: it exists and is not a directory" "fem -o afile")
if(EXISTS ${WORK_DIR}/fake/pids)
  message(FATAL_ERROR "fem -o afile ran gmsh before it refused the folder")
endif()
file(MAKE_DIRECTORY ${WORK_DIR}/mine)
file(WRITE ${WORK_DIR}/mine/model.geo "// my own model\n")
expect_run(1 ${env} FAKE_GMSH=fail ${AMBC} fem ${spec} -o ${WORK_DIR}/mine)
expect_match("${last_err}" "cannot write [^\n]*mine/model.geo: a file ambc did not write is there" "a user's model.geo")
if(EXISTS ${WORK_DIR}/fake/pids)
  message(FATAL_ERROR "fem with a user's model.geo ran gmsh before it refused the folder")
endif()
file(READ ${WORK_DIR}/mine/model.geo kept)
if(NOT kept STREQUAL "// my own model\n")
  message(FATAL_ERROR "a user's model.geo changed: ${kept}")
endif()
expect_nothing_left("refused folders")

# ---- geometry that no mesh resolves: exit 2, at its value --------------------------
foreach(case "slot_depth: 25e-3;slot_depth: 1e9;10:15: error: geometry: slot_depth of 1e\\+09 m makes the cross-section"
             "back_iron: 20e-3;back_iron: 1e-9;11:14: error: geometry: back_iron of 1e-09 m is less than 1/50"
             "pole_width: A/L;pole_width: 1e-9;9:15: error: geometry: pole_width of 1e-09 m is less than 1/50")
  list(GET case 0 from)
  list(GET case 1 to)
  list(GET case 2 expected)
  string(REPLACE "${from}" "${to}" text "${base}")
  file(WRITE ${WORK_DIR}/bad_geometry.yaml "${text}")
  expect_run(2 ${AMBC} check ${WORK_DIR}/bad_geometry.yaml)
  expect_match("${last_err}" "bad_geometry.yaml:${expected}" "check ${to}")
  expect_run(2 ${env} FAKE_GMSH=fail ${AMBC} fem ${WORK_DIR}/bad_geometry.yaml -o ${WORK_DIR}/never)
  expect_match("${last_err}" "bad_geometry.yaml:${expected}" "fem ${to}")
endforeach()
string(REGEX REPLACE "geometry:.*" "" no_geometry "${base}")
file(WRITE ${WORK_DIR}/no_geometry.yaml "${no_geometry}")
expect_run(2 ${AMBC} fem ${WORK_DIR}/no_geometry.yaml -o ${WORK_DIR}/never)
expect_match("${last_err}" "no_geometry.yaml:1:1: error: `ambc fem` needs a `geometry:` block" "fem without geometry")
if(EXISTS ${WORK_DIR}/never OR EXISTS ${WORK_DIR}/fake/pids)
  message(FATAL_ERROR "a refused geometry wrote output or ran gmsh")
endif()

# ---- gmsh fails: exit 1, a message that names the point, not a folder gone by then --
expect_run(1 ${env} FAKE_GMSH=fail ${AMBC} fem ${spec} --small -j 1 -o ${WORK_DIR}/never)
expect_match("${last_err}" "gmsh failed \\(exit status 1\\) while meshing operating point 'nominal, bias'" "gmsh fails")
expect_match("${last_err}" "fake gmsh: cannot mesh this" "gmsh fails: its output")
expect_no_match("${last_err}" "ambc-fem-" "gmsh fails: the message names a deleted folder")
expect_nothing_left("gmsh fails")

# ---- gmsh hangs: stopped at the time limit, with its child -------------------------
string(TIMESTAMP started "%s")
expect_run(1 ${env} FAKE_GMSH=hang ${AMBC} fem ${spec} --small -j 1 --time-limit 1 -o ${WORK_DIR}/never)
string(TIMESTAMP ended "%s")
expect_match("${last_err}" "gmsh ran longer than its time limit of 1 s while meshing operating point" "gmsh hangs")
math(EXPR took "${ended} - ${started}")
if(took GREATER 30)
  message(FATAL_ERROR "a 1 s time limit took ${took} s")
endif()
expect_nothing_left("gmsh hangs")

# ---- SIGTERM and SIGINT while gmsh runs: ambc ends by the signal, nothing stays ----
# (env --default-signal: a background job of sh starts with SIGINT ignored; the
# pid file is read through cat, so that its absence counts 0 lines and does
# not end the wait at once, as `wc -l < missing` did when the machine was slow)
foreach(signal TERM INT)
  execute_process(COMMAND sh -c "
      env --default-signal=INT TMPDIR='${WORK_DIR}/tmp' PATH=\"${WORK_DIR}/fake:$PATH\" FAKE_GMSH=hang \
        '${AMBC}' fem '${spec}' --small -j 2 -o '${WORK_DIR}/never' 2>/dev/null &
      ambc=$!
      n=0
      while [ $n -lt 300 ] && [ \"$(cat '${WORK_DIR}/fake/pids' 2>/dev/null | wc -l)\" -lt 4 ]; do sleep 0.1; n=$((n+1)); done
      kill -${signal} $ambc
      wait $ambc
      echo \"status $?\""
    OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  if(signal STREQUAL "TERM")
    expect_match("${out}" "status 143" "ambc fem killed by SIGTERM (${err})")
  else()
    expect_match("${out}" "status 130" "ambc fem interrupted by SIGINT (${err})")
  endif()
  expect_nothing_left("SIG${signal} during gmsh")
endforeach()
if(EXISTS ${WORK_DIR}/never)
  message(FATAL_ERROR "a failed ambc fem left ${WORK_DIR}/never")
endif()
message(STATUS "ambc fem refuses bad input and leaves nothing behind")
