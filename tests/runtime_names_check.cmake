cmake_policy(SET CMP0057 NEW)  # if(... IN_LIST ...)
# A spec's name becomes `namespace ambc::<name>` in every header it gets, so
# a name the runtime declares in namespace ambc must be refused, and every
# other name must give headers that compile (issue 24: `state_space_step`
# compiled, its headers did not). NAMES is the build's list
# (generated_include/runtime_names.inc, from cmake/runtime_names.cmake);
# this test does not trust it:
#  1. it holds the names the issue found missing from the old hand-kept list;
#  2. ambc refuses each of its names as a spec's name;
#  3. every function, type and namespace name this test finds in the runtime
#     headers by its own scan (namespace ambc or ambc::detail alike) is, as a
#     spec's name, either refused or compiled into headers (base, bias,
#     power-optimal, dynamics) that a C++17 compiler builds without warning.
# About 10 s: one check, one compile of every spec that passed it, one g++ run.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/specs)

file(STRINGS ${NAMES} lines REGEX "^\"[A-Za-z_0-9]+\",$")
set(listed "")
foreach(line ${lines})
  string(REGEX REPLACE "^\"([A-Za-z_0-9]+)\",$" "\\1" name "${line}")
  list(APPEND listed ${name})
endforeach()
foreach(name Matrix Vector detail multiply quadratic_form hermite_polar capacity_polar CapacitySegments
             state_space_step state_space_output padded_lane_count default_segment_buckets)
  if(NOT name IN_LIST listed)
    message(FATAL_ERROR "${NAMES} lacks the runtime name '${name}': ${listed}")
  endif()
endforeach()

# The test's own scan: names declared by `struct|class|namespace|using NAME`
# and functions `inline|constexpr ... NAME(`.
set(scanned "")
file(GLOB headers ${SOURCE_DIR}/runtime/include/ambc/*.hpp)
foreach(header ${headers})
  file(READ ${header} text)
  string(REGEX REPLACE "//[^\n]*" "" text "${text}")
  string(REGEX MATCHALL "(struct|class|namespace|using)[ \t]+[A-Za-z_][A-Za-z0-9_]*" declared "${text}")
  foreach(d ${declared})
    string(REGEX REPLACE "^[a-z]+[ \t]+" "" name "${d}")
    list(APPEND scanned ${name})
  endforeach()
  string(REGEX MATCHALL "(inline|constexpr)[^;{}()=]*[ *&]+[A-Za-z_][A-Za-z0-9_]*\\(" functions "${text}")
  foreach(f ${functions})
    string(REGEX REPLACE ".*[ *&]([A-Za-z_][A-Za-z0-9_]*)\\($" "\\1" name "${f}")
    list(APPEND scanned ${name})
  endforeach()
endforeach()
list(REMOVE_ITEM scanned ambc std)  # `namespace ambc` itself; `using std::...`
set(names ${listed} ${scanned})
list(REMOVE_DUPLICATES names)
list(SORT names)
list(LENGTH scanned scanned_count)
if(scanned_count LESS 30)
  message(FATAL_ERROR "the scan found only ${scanned_count} names in the runtime headers: ${scanned}")
endif()

# One spec per name, asking for every header a spec can get.
set(specs "")
foreach(name ${names})
  file(WRITE ${WORK_DIR}/specs/${name}.yaml "name: ${name}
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
  resistance: 0.5
  sets: [[1, -2], [3, -4]]
iron: {saturation: 1.2}
inverse: {kind: power_optimal, bias: {scheme: NSNS, magnitude: 1}, force_max: 10, magnitudes: 9}
amplifier: {voltage_gain: 2*(100*s + 300)/s, current_gain: (100*s + 300)/(0.5*s), sense_resistance: 0.5,
            bus_voltage: 100, sample_rate: 10000}
operating_point: {currents: [1, 1]}
plant: {inertia: [3]}
")
  list(APPEND specs ${WORK_DIR}/specs/${name}.yaml)
endforeach()

# 2. and which are refused: one check of them all (it reports every spec's errors).
execute_process(COMMAND ${AMBC} check -q ${specs} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
set(accepted "")
foreach(name ${names})
  string(FIND "${err}" "specs/${name}.yaml:" at)
  if(at EQUAL -1)
    list(APPEND accepted ${name})
  elseif(name IN_LIST listed)
    string(REGEX MATCH "specs/${name}\\.yaml:[0-9]+:[0-9]+: error: '${name}' is a name of the ambc runtime" refused "${err}")
    if(NOT refused)
      message(FATAL_ERROR "the runtime name '${name}' is not refused as such:\n${err}")
    endif()
  endif()
  if(name IN_LIST listed AND at EQUAL -1)
    message(FATAL_ERROR "ambc check accepts a spec named '${name}', which the runtime declares in namespace ambc")
  endif()
endforeach()
list(LENGTH accepted accepted_count)
if(accepted_count EQUAL 0)
  message(FATAL_ERROR "every spec was refused: the test spec itself is wrong:\n${err}")
endif()

# 3. The accepted names compile, and so do their headers, all in one program.
set(accepted_specs "")
set(program "")
foreach(name ${accepted})
  list(APPEND accepted_specs ${WORK_DIR}/specs/${name}.yaml)
  foreach(header ${name}.hpp ${name}_bias.hpp ${name}_power_optimal.hpp ${name}_dynamics.hpp)
    string(APPEND program "#include \"${name}/${header}\"\n")
  endforeach()
endforeach()
execute_process(COMMAND ${AMBC} compile -q ${accepted_specs} -o ${WORK_DIR}/out RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 600)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ambc compile of the specs that check accepted failed (${rc}):\n${err}")
endif()
string(APPEND program "int main() { return 0; }\n")
file(WRITE ${WORK_DIR}/all_names.cpp "${program}")
execute_process(COMMAND ${CXX} -std=c++17 -fsyntax-only -Wall -Wextra -Werror -pedantic -Wshadow
                        -I${SOURCE_DIR}/runtime/include -I${WORK_DIR}/out ${WORK_DIR}/all_names.cpp
                RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 600)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "headers of specs named like runtime names do not compile:\n${err}")
endif()
list(LENGTH names count)
list(LENGTH listed listed_count)
message(STATUS "${listed_count} runtime names refused; ${count} names from the runtime headers tried, "
               "${accepted_count} accepted and their headers compiled")
