# The firmware cost table (bench/qemu_costs.md, .json): for every entry
# point of tests/qemu/variants, in float on Cortex-M4F, in double on M4F
# (software double: what firmware must not do) and in double on Cortex-M7,
# built as a controller would be (GCC's defaults: fused multiply-adds),
#   instructions per call under qemu-system-arm -icount shift=0, net of an
#     empty call (min-max over the first inputs the firmware test draws);
#   flash: the entry point linked alone with --gc-sections (-e <its symbol>),
#     code (.text, .ARM.exidx) + tables and constants (.rodata, .data);
#   stack: the deepest word a call dirtied (painted), and in parentheses GCC's
#     static figure (-fstack-usage frames summed along -fcallgraph-info's deepest path);
#   + - * /: operations of one call counted with bench/flop_count.hpp where its
#     scalar can stand in for T.
# These numbers depend on the code and the compiler, not on the machine or its load.
# Run: cmake --build build --target bench-qemu-costs (about two minutes on two cores).
# Expects HOST, SOURCE_DIR, QEMU, GENERATOR, LAUNCHER, WORK_DIR, OUT_DIR.
include(${SOURCE_DIR}/tests/qemu/firmware.cmake)
ambc_firmware_build("m4f-fma;m7-fma" manifest)

set(samples 33)
foreach(real float double)
  execute_process(COMMAND ${HOST} inputs ${real} ${samples} ${WORK_DIR}/inputs-${real}.bin RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "ambc_qemu_host inputs failed")
  endif()
endforeach()
execute_process(COMMAND ${HOST} inputs float,double ${samples} ${WORK_DIR}/inputs.bin)
execute_process(COMMAND ${HOST} symbols OUTPUT_VARIABLE symbols RESULT_VARIABLE status)
string(REPLACE "\n" ";" symbols "${symbols}")

# label, build, real type, inputs measured, instruction budget per measurement
set(columns "M4F float|m4f-fma|float|8|20000000" "M4F double|m4f-fma|double|2|4000000"
            "M7 double|m7-fma|double|8|20000000")
set(column_arguments "")
find_program(SIZE arm-none-eabi-size REQUIRED)
foreach(column ${columns})
  string(REPLACE "|" ";" fields "${column}")
  list(GET fields 0 label)
  list(GET fields 1 build)
  list(GET fields 2 real)
  list(GET fields 3 measured)
  list(GET fields 4 budget)
  string(MAKE_C_IDENTIFIER "${label}" tag)
  set(results "")
  set(graphs "")
  set(sizes "")
  foreach(line ${manifest})
    string(REPLACE "|" ";" m "${line}")
    list(GET m 0 variant)
    list(GET m 1 m_build)
    list(GET m 4 board)
    list(GET m 5 core_flags)
    if(NOT m_build STREQUAL build)
      continue()
    endif()
    set(out ${WORK_DIR}/cost-${tag}-${variant}.bin)
    message(STATUS "${label}: ${variant}")
    ambc_firmware_run(${board} ${WORK_DIR}/firmware/elf/${variant}-${build}.elf TRUE
                      "cost;${WORK_DIR}/inputs-${real}.bin;${out};${budget};${measured}")
    list(APPEND results ${out})
    file(GLOB_RECURSE ci ${WORK_DIR}/firmware/CMakeFiles/${variant}-${build}.dir/*.ci)
    list(APPEND graphs ${ci})
    # Each entry point linked alone: what it takes of the flash.
    separate_arguments(core_flags UNIX_COMMAND "${core_flags}")
    foreach(s ${symbols})
      string(REPLACE " " ";" s "${s}")
      list(GET s 0 s_variant)
      list(GET s 1 s_real)
      list(GET s 2 symbol)
      if(NOT s_variant STREQUAL variant OR NOT s_real STREQUAL real)
        continue()
      endif()
      set(elf ${WORK_DIR}/size/${build}/${symbol}.elf)
      file(MAKE_DIRECTORY ${WORK_DIR}/size/${build})
      execute_process(
        COMMAND arm-none-eabi-g++ ${core_flags} --specs=rdimon.specs -nostartfiles
                -L${SOURCE_DIR}/tests/qemu/target -T ${board}.ld -Wl,--gc-sections -Wl,-e,${symbol}
                -Wl,--undefined=${symbol} ${WORK_DIR}/firmware/lib/lib${variant}-${build}.a -o ${elf}
        RESULT_VARIABLE status ERROR_VARIABLE log)
      if(NOT status EQUAL 0)
        message(FATAL_ERROR "linking ${symbol} alone failed:\n${log}")
      endif()
      execute_process(COMMAND ${SIZE} -A ${elf} OUTPUT_VARIABLE table)
      set(code 0)
      set(tables 0)
      string(REPLACE "\n" ";" table "${table}")
      foreach(row ${table})
        if(row MATCHES "^\\.(text|ARM\\.exidx|ARM\\.extab) +([0-9]+)")
          math(EXPR code "${code} + ${CMAKE_MATCH_2}")
        elseif(row MATCHES "^\\.(rodata|data) +([0-9]+)")
          math(EXPR tables "${tables} + ${CMAKE_MATCH_2}")
        endif()
      endforeach()
      string(APPEND sizes "${symbol} ${code} ${tables}\n")
    endforeach()
  endforeach()
  file(WRITE ${WORK_DIR}/sizes-${tag}.txt "${sizes}")
  string(REPLACE ";" "," results "${results}")
  string(REPLACE ";" "," graphs "${graphs}")
  string(REGEX MATCH "^[^-]+" core ${build})
  list(APPEND column_arguments "${label}|${core}|${real}|${results}|${WORK_DIR}/sizes-${tag}.txt|${graphs}")
endforeach()

execute_process(COMMAND arm-none-eabi-g++ --version OUTPUT_VARIABLE compiler)
string(REGEX MATCH "^[^\n]*" compiler "${compiler}")
execute_process(COMMAND ${HOST} costs ${OUT_DIR}/qemu_costs.md ${OUT_DIR}/qemu_costs.json ${WORK_DIR}/inputs.bin
                        "${compiler}" ${column_arguments}
                RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "ambc_qemu_host costs failed")
endif()
