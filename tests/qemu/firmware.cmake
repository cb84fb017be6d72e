# What tests/qemu/run.cmake (the test) and bench/qemu_costs.cmake (the cost
# table) share: the cross build of firmware/ and one run of an ELF in QEMU.
# Expects SOURCE_DIR, WORK_DIR, QEMU, GENERATOR and LAUNCHER (may be empty).

# Configures (once) and builds firmware/ in ${WORK_DIR}/firmware for BUILDS;
# sets ${out} to the manifest's lines: variant|build|core|contraction|board|core flags.
function(ambc_firmware_build builds out)
  set(dir ${WORK_DIR}/firmware)
  set(launcher "")
  if(LAUNCHER)
    set(launcher -DCMAKE_C_COMPILER_LAUNCHER=${LAUNCHER} -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
  endif()
  string(REPLACE ";" "," builds_argument "${builds}")
  execute_process(
    COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/qemu/firmware -B ${dir} -G ${GENERATOR}
            -DCMAKE_TOOLCHAIN_FILE=${SOURCE_DIR}/tests/qemu/firmware/arm-none-eabi.cmake
            -DAMBC_SOURCE_DIR=${SOURCE_DIR} "-DAMBC_FIRMWARE_BUILDS=${builds_argument}" ${launcher}
    RESULT_VARIABLE status OUTPUT_VARIABLE log ERROR_VARIABLE log)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "configuring the firmware failed:\n${log}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${dir} -j 2
                  RESULT_VARIABLE status OUTPUT_VARIABLE log ERROR_VARIABLE log)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "building the firmware failed:\n${log}")
  endif()
  file(STRINGS ${dir}/manifest.txt lines)
  set(${out} "${lines}" PARENT_SCOPE)
endfunction()

# Runs ${elf} on ${board} with the semihosting command line ${arguments}
# (a list), under -icount shift=0 if ${counted}; fails the script on a
# non-zero exit or a time-out.
function(ambc_firmware_run board elf counted arguments)
  set(semihosting "enable=on,target=native")
  foreach(a ${arguments})
    if(a MATCHES "[ ,]")
      message(FATAL_ERROR "semihosting argument '${a}' has a space or comma (move the build directory?)")
    endif()
    string(APPEND semihosting ",arg=${a}")
  endforeach()
  set(icount "")
  if(counted)
    set(icount -icount shift=0)
  endif()
  execute_process(
    COMMAND ${QEMU} -M ${board} -nographic -monitor none -serial none ${icount}
            -semihosting-config ${semihosting} -kernel ${elf}
    TIMEOUT 300 RESULT_VARIABLE status OUTPUT_VARIABLE log ERROR_VARIABLE log)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${elf} on ${board}: exit ${status}\n${log}")
  endif()
endfunction()
