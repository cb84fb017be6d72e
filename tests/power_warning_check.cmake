# A power-optimal table whose force range drives a flux to B_sat (issue 24:
# compile said nothing, only the JSON had saturates_within_force_max): compile
# and report warn at the spec's `inverse:`, positioned, and the text report
# has a power-optimal section that says where; a table within saturation
# gets no warning. A one-dof spec of 33 nodes: about 2 s.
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

# Opposed horseshoes with 5 A of bias: pole 1 reaches B_sat = 1.2 T at 100.2 N.
set(spec "name: saturating
parameters: {g0: 1.0e-3, A: 1.0e-4, N: 100}
dofs: [x]
pole_defaults: {area: A, turns: N}
poles:
  - {gap: g0 - x}
  - {gap: g0 - x}
  - {gap: g0 + x}
  - {gap: g0 + x}
circuits: [[1, 2], [3, 4]]
coils:
  sets: [[1, -2], [3, -4]]
iron: {saturation: 1.2}
inverse: {kind: power_optimal, bias: {scheme: NSNS, magnitude: 5}, force_max: 200, magnitudes: 17}
")
file(WRITE ${WORK_DIR}/saturating.yaml "${spec}")
string(REPLACE "force_max: 200" "force_max: 90" within "${spec}")
string(REPLACE "name: saturating" "name: within" within "${within}")
file(WRITE ${WORK_DIR}/within.yaml "${within}")

set(warning "saturating.yaml:14:10: warning: the power-optimal table's force range reaches saturation: for \\+x the currents "
            "drive pole 1 to B_sat at 100.2 N, below force_max \\(200 N\\)")
string(REPLACE ";" "" warning "${warning}")
expect_run(0 ${AMBC} compile -q ${WORK_DIR}/saturating.yaml -o ${WORK_DIR}/out)
expect_match("${last_err}" "${warning}" "compile of a saturating table")
expect_match("${last_err}" "lower force_max to at most 100.2 N, or add flux_limited: true" "the warning's advice")
expect_run(0 ${AMBC} report ${WORK_DIR}/saturating.yaml)
expect_match("${last_err}" "${warning}" "report of a saturating table")
expect_match("${last_out}" "\nPower-optimal inverse [^\n]*:\n  bias i_o \\(NSNS\\): {5, 5} A" "the text report's section")
expect_match("${last_out}" "saturation: WARNING: in 2 of 2 table directions the currents reach B_sat inside force_max; first for \\+x at 100.2 N \\(pole 1\\)"
             "the text report's saturation line")

expect_run(0 ${AMBC} compile -q ${WORK_DIR}/within.yaml -o ${WORK_DIR}/out)
if(NOT last_err STREQUAL "")
  message(FATAL_ERROR "a table within saturation warned:\n${last_err}")
endif()
expect_run(0 ${AMBC} report ${WORK_DIR}/within.yaml)
expect_match("${last_out}" "saturation: no flux reaches B_sat within force_max \\(90 N\\) in any of the 2 table directions"
             "the text report of a table within saturation")
message(STATUS "a saturating power-optimal table warns at its inverse")
