# Compiles every spec with the real ambc binary, three times at once (three
# processes side by side), and compares every run with the checked-in golden
# files in generated/. Then the same for specs made here from a fixed seed
# (rings of 6 to 12 poles at odd angles, series horseshoes, amplifiers, rotors
# and closed loops no spec in specs/ has), which have no golden copy: their
# three runs must agree byte for byte. An order that depends on addresses,
# hashes or threads (GiNaC's term order, issue 24) shows up as a difference.
file(REMOVE_RECURSE ${WORK_DIR})
set(runs a b c)

# Runs `ambc compile SPECS -o WORK_DIR/<run>` for every run at once.
function(compile_side_by_side spec_paths)
  set(commands "")
  foreach(run ${runs})
    # -q: nothing on stdout, which execute_process pipes into the next command's stdin.
    list(APPEND commands COMMAND ${AMBC} compile ${spec_paths} -q -o ${WORK_DIR}/${run})
  endforeach()
  execute_process(${commands} RESULTS_VARIABLE codes ERROR_VARIABLE err)
  foreach(code ${codes})
    if(NOT code EQUAL 0)
      message(FATAL_ERROR "ambc compile failed (${codes}): ${err}")
    endif()
  endforeach()
endfunction()

set(spec_paths "")
foreach(spec ${SPECS})
  list(APPEND spec_paths ${SOURCE_DIR}/specs/${spec}.yaml)
endforeach()
compile_side_by_side("${spec_paths}")
# `ambc outputs` (what ambc_generate() declares, decided without solving)
# names exactly the files the compile wrote.
foreach(spec ${SPECS})
  execute_process(COMMAND ${AMBC} outputs ${SOURCE_DIR}/specs/${spec}.yaml -o ${WORK_DIR}/a
                  RESULT_VARIABLE rc OUTPUT_VARIABLE listed ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ambc outputs ${spec} failed (${rc}): ${err}")
  endif()
  string(STRIP "${listed}" listed)
  string(REPLACE "\n" ";" listed "${listed}")
  list(SORT listed)
  file(GLOB written ${WORK_DIR}/a/${spec}/*)
  list(SORT written)
  if(NOT listed STREQUAL written)
    message(FATAL_ERROR "${spec}: ambc outputs lists [${listed}] but ambc compile wrote [${written}]")
  endif()
endforeach()
# Every file of every spec: same set of files, same bytes.
set(count 0)
foreach(spec ${SPECS})
  file(GLOB golden_files RELATIVE ${SOURCE_DIR}/generated/${spec} ${SOURCE_DIR}/generated/${spec}/*)
  if(NOT golden_files)
    message(FATAL_ERROR "no golden files for ${spec} (run: cmake --build <build> --target update-golden)")
  endif()
  foreach(run ${runs})
    file(GLOB fresh_files RELATIVE ${WORK_DIR}/${run}/${spec} ${WORK_DIR}/${run}/${spec}/*)
    if(NOT fresh_files STREQUAL golden_files)
      message(FATAL_ERROR "${spec}: ambc compile wrote [${fresh_files}] but generated/ holds [${golden_files}].\n"
                          "If the change is intended: cmake --build <build> --target update-golden, and review the diff.")
    endif()
    foreach(file ${golden_files})
      set(golden ${SOURCE_DIR}/generated/${spec}/${file})
      set(fresh ${WORK_DIR}/${run}/${spec}/${file})
      execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${golden} ${fresh} RESULT_VARIABLE differs)
      if(differs)
        message(FATAL_ERROR "${fresh} differs from the golden ${golden}.\n"
                            "If the change is intended: cmake --build <build> --target update-golden, and review the diff.")
      endif()
      math(EXPR count "${count} + 1")
    endforeach()
  endforeach()
endforeach()
message(STATUS "${count} generated files equal their golden copies")

# ---- specs made here ---------------------------------------------------------
# A digit string from the seed, then numbers read off it: the same specs on
# every run and machine (string(RANDOM) with RANDOM_SEED is CMake's own generator).
string(RANDOM LENGTH 400 ALPHABET 0123456789 RANDOM_SEED 24 digits)
set(position 0)
macro(next_digit out)
  string(SUBSTRING "${digits}" ${position} 1 ${out})
  math(EXPR position "${position} + 1")
endmacro()

set(random_dir ${WORK_DIR}/random_specs)
file(MAKE_DIRECTORY ${random_dir})
set(random_paths "")
set(random_names "")
set(pole_counts 6 8 12 8 6 10)
set(index 0)
foreach(count ${pole_counts})
  math(EXPR index "${index} + 1")
  next_digit(d1)
  next_digit(d2)
  next_digit(d3)
  next_digit(d4)
  next_digit(d5)
  # An angle no ring of specs/ starts at (1 to 89 degrees), gap 0.4 to 1.3 mm,
  # turns 100 to 190, area 2 to 6.5 cm^2.
  math(EXPR angle "1 + (${d1}${d2} * 89) / 100")
  set(name rnd${index})
  set(sets "")
  set(currents "")
  math(EXPR pairs "${count} / 2")
  foreach(p RANGE 1 ${pairs})
    math(EXPR first "2 * ${p} - 1")
    math(EXPR second "2 * ${p}")
    list(APPEND sets "[${first}, -${second}]")
    list(APPEND currents "Ib")
  endforeach()
  string(REPLACE ";" ", " sets "${sets}")
  string(REPLACE ";" ", " currents "${currents}")
  set(loop "")
  if(NOT d5 LESS 3)
    # A PD-like loop over a low pass beside the amplifier (stable or not: either compiles, the unstable one with a warning).
    set(loop "sensor: {gain: 1${d3}000}\ncontroller: {transfer_function: (0.${d4}5 + 1.${d1}e-4*s)/(1 + s/3${d2}00)/(1 + s/2e4)}\n")
  endif()
  file(WRITE ${random_dir}/${name}.yaml
"name: ${name}
parameters: {g0: 0.${d2}4e-3 + 0.4e-3, A: (2 + 0.${d3}5*4.5)*1e-4, N: 100 + 10*${d4}, Ib: g0*1.2/(4*mu0*N)}
dofs: [x, y]
poles:
  - ring: {count: ${count}, first_angle: ${angle}*deg + pi/${count}, gap: g0 - x*cos(theta) - y*sin(theta), area: A, turns: N}
coils:
  sets: [${sets}]
  resistance: 0.${d5}5 + 0.1
amplifier: {voltage_gain: 0.1*(4000*s + 5${d1}000)/s, current_gain: (4000*s + 5${d1}000)/s, sense_resistance: 0.1, bus_voltage: 150, sample_rate: 1${d2}000}
operating_point: {currents: [${currents}]}
plant: {inertia: [${d3}.5 + 1, ${d3}.5 + 1]}
${loop}")
  list(APPEND random_paths ${random_dir}/${name}.yaml)
  list(APPEND random_names ${name})
endforeach()
compile_side_by_side("${random_paths}")
set(count 0)
foreach(spec ${random_names})
  file(GLOB files RELATIVE ${WORK_DIR}/a/${spec} ${WORK_DIR}/a/${spec}/*)
  if(NOT files)
    message(FATAL_ERROR "${spec}: ambc compile wrote nothing")
  endif()
  foreach(run b c)
    file(GLOB other RELATIVE ${WORK_DIR}/${run}/${spec} ${WORK_DIR}/${run}/${spec}/*)
    if(NOT other STREQUAL files)
      message(FATAL_ERROR "${spec}: run ${run} wrote [${other}], run a [${files}]")
    endif()
    foreach(file ${files})
      execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK_DIR}/a/${spec}/${file} ${WORK_DIR}/${run}/${spec}/${file}
                      RESULT_VARIABLE differs)
      if(differs)
        message(FATAL_ERROR "${spec}/${file} differs between two runs of the same compile "
                            "(${WORK_DIR}/a and ${WORK_DIR}/${run}; the spec: ${random_dir}/${spec}.yaml)")
      endif()
      math(EXPR count "${count} + 1")
    endforeach()
  endforeach()
endforeach()
message(STATUS "${count} files of ${index} specs made here agree between runs")
