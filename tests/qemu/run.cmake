# The firmware_qemu test (tests/qemu/CMakeLists.txt): builds every variant
# for every firmware build, runs each ELF once in QEMU on inputs the host
# draws (float and double: hardware float on M4F, hardware double on M7,
# software double on M4F and both in software on M3), and compares every
# result with the host's build: bit for bit for the -exact builds, within
# the stated bounds for the -fma ones.
# Expects HOST, SOURCE_DIR, QEMU, GENERATOR, LAUNCHER, WORK_DIR.
include(${CMAKE_CURRENT_LIST_DIR}/firmware.cmake)
string(TIMESTAMP started "%s")
set(samples 33)
ambc_firmware_build("m4f-exact;m4f-fma;m7-exact;m7-fma;m3-exact" manifest)
string(TIMESTAMP built "%s")

set(inputs ${WORK_DIR}/inputs.bin)
execute_process(COMMAND ${HOST} inputs float,double ${samples} ${inputs} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "ambc_qemu_host inputs failed")
endif()

set(failures 0)
set(runs 0)
foreach(line ${manifest})
  string(REPLACE "|" ";" fields "${line}")
  list(GET fields 0 variant)
  list(GET fields 1 build)
  list(GET fields 3 contraction)
  list(GET fields 4 board)
  set(results ${WORK_DIR}/results-${variant}-${build}.bin)
  file(REMOVE ${results})
  ambc_firmware_run(${board} ${WORK_DIR}/firmware/elf/${variant}-${build}.elf FALSE "results;${inputs};${results}")
  execute_process(COMMAND ${HOST} compare ${inputs} ${results} ${variant} ${contraction}
                  RESULT_VARIABLE status OUTPUT_VARIABLE report ERROR_VARIABLE report)
  message("${build} (${board}):\n${report}")
  math(EXPR runs "${runs} + 1")
  if(NOT status EQUAL 0)
    math(EXPR failures "${failures} + 1")
  endif()
endforeach()
# The cost figures are deterministic: the same ELF counted twice under
# -icount shift=0 writes the same bytes, counts and results alike, and the
# counter calibrates to a whole number of instructions a tick (checked by costs).
set(cost_inputs ${WORK_DIR}/inputs-cost.bin)
execute_process(COMMAND ${HOST} inputs float 3 ${cost_inputs} RESULT_VARIABLE status)
foreach(k 1 2)
  ambc_firmware_run(mps2-an386 ${WORK_DIR}/firmware/elf/radial8-m4f-fma.elf TRUE
                    "cost;${cost_inputs};${WORK_DIR}/cost-${k}.bin;0;2")
  file(SHA256 ${WORK_DIR}/cost-${k}.bin cost_hash_${k})
endforeach()
execute_process(COMMAND ${HOST} costs ${WORK_DIR}/cost.md ${WORK_DIR}/cost.json ${cost_inputs} test
                        "M4F float|m4f|float|${WORK_DIR}/cost-1.bin|none|none"
                RESULT_VARIABLE status)
math(EXPR runs "${runs} + 1")
if(NOT cost_hash_1 STREQUAL cost_hash_2 OR NOT status EQUAL 0)
  message("cost figures: two runs differ, or the counter's calibration is off")
  math(EXPR failures "${failures} + 1")
else()
  file(STRINGS ${WORK_DIR}/cost.md force_row REGEX "^\\| radial8 \\| `force` ")
  message("cost figures: two counted runs identical; ${force_row}")
endif()
string(TIMESTAMP finished "%s")
math(EXPR build_seconds "${built} - ${started}")
math(EXPR run_seconds "${finished} - ${built}")
message("firmware_qemu: ${runs} ELFs run, ${failures} failed; ${build_seconds} s to build, ${run_seconds} s to run and compare")
if(failures GREATER 0 OR runs EQUAL 0)
  message(FATAL_ERROR "firmware_qemu failed")
endif()
