# The test firmware, cross-built: for every variant source of tests/qemu/variants
# and every build below, a static library of the variant (what bench/ links
# alone, one entry point at a time, to size it) and an ELF of it with the
# harness (tests/qemu/target), run under qemu-system-arm. Configured by
# tests/qemu/run.cmake with -DCMAKE_TOOLCHAIN_FILE=arm-none-eabi.cmake.
cmake_minimum_required(VERSION 3.25)
project(ambc_firmware C CXX)

set(AMBC_SOURCE_DIR "" CACHE PATH "The ambc source tree")
if(NOT EXISTS ${AMBC_SOURCE_DIR}/generated/radial8/radial8.hpp)
  message(FATAL_ERROR "AMBC_SOURCE_DIR=${AMBC_SOURCE_DIR} is not the ambc source tree")
endif()
set(qemu ${AMBC_SOURCE_DIR}/tests/qemu)

# Cores: each with its machine in QEMU (tests/qemu/run.cmake) and linker script.
set(core_m4f -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
set(core_m7 -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16)
set(core_m3 -mcpu=cortex-m3 -mthumb -mfloat-abi=soft)
set(board_m4f mps2-an386)
set(board_m7 mps2-an500)
set(board_m3 lm3s6965evb)
# Builds: a core, and whether GCC may fuse a multiply and an add into one
# rounding (its default for C++, -ffp-contract=fast) or not (off: the same
# roundings as the host's build, bit for bit).
set(AMBC_FIRMWARE_BUILDS "m4f-exact,m4f-fma,m7-exact,m7-fma,m3-exact" CACHE STRING "<core>-<exact|fma>,...")
# The power-optimal tables take 244 KiB in float, 734 KiB with double's:
# more than lm3s6965evb's 256 KiB of flash.
set(AMBC_FIRMWARE_M3_EXCLUDE "^radial8_power" CACHE STRING "Variant sources (regex) too big for the M3 part")

# What a controller build demands of the generated code (docs/firmware.md
# says why each): C++17 without exceptions or RTTI, every warning an error,
# -Wdouble-promotion so that float code does no double arithmetic, and
# -fno-math-errno so that sqrt is the FPU's instruction, not a call that
# sets errno. -ffunction-sections/-fdata-sections let bench/ link one entry
# point alone; -fstack-usage and -fcallgraph-info=su give its static stack.
set(common_flags -O2 -Wall -Wextra -Wdouble-promotion -Werror -fno-math-errno
    -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su)
set(cxx_flags -std=c++17 -fno-exceptions -fno-rtti)
set(c_flags -std=c99)
set(link_flags --specs=rdimon.specs -nostartfiles -L${qemu}/target -Wl,--gc-sections)

file(GLOB variant_sources CONFIGURE_DEPENDS ${qemu}/variants/*.cpp ${qemu}/variants/*.c)
set(harness_sources ${qemu}/target/startup.c ${qemu}/target/semihosting.c ${qemu}/target/counter.c
    ${qemu}/target/main.c ${qemu}/harness/empty.c)
set(include_dirs ${AMBC_SOURCE_DIR}/generated ${AMBC_SOURCE_DIR}/runtime/include ${qemu}/harness ${qemu}/target)

set(manifest "")
string(REPLACE "," ";" builds "${AMBC_FIRMWARE_BUILDS}")
foreach(build ${builds})
  string(REGEX MATCH "^[^-]+" core ${build})
  string(REGEX REPLACE "^[^-]+-" "" contraction ${build})
  if(NOT DEFINED core_${core} OR NOT contraction MATCHES "^(exact|fma)$")
    message(FATAL_ERROR "unknown firmware build ${build}: <m4f|m7|m3>-<exact|fma>")
  endif()
  set(flags ${core_${core}} ${common_flags})
  if(contraction STREQUAL "exact")
    list(APPEND flags -ffp-contract=off)
  endif()
  add_library(harness-${build} OBJECT ${harness_sources})
  target_include_directories(harness-${build} PRIVATE ${include_dirs})
  target_compile_options(harness-${build} PRIVATE ${flags} ${c_flags})
  foreach(source ${variant_sources})
    get_filename_component(variant ${source} NAME_WE)
    if(core STREQUAL "m3" AND variant MATCHES "${AMBC_FIRMWARE_M3_EXCLUDE}")
      continue()
    endif()
    set(name ${variant}-${build})
    add_library(${name} STATIC ${source})
    target_include_directories(${name} PRIVATE ${include_dirs})
    target_compile_options(${name} PRIVATE ${flags} $<$<COMPILE_LANGUAGE:CXX>:${cxx_flags}>
                           $<$<COMPILE_LANGUAGE:C>:${c_flags}>)
    set_target_properties(${name} PROPERTIES ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
    # The registry of this ELF: its one variant source.
    set(AMBC_QEMU_REGISTRY_DECLARATIONS
        "const struct ambc_qemu_entry* const* ambc_qemu_entries_${variant}(unsigned* count);")
    set(AMBC_QEMU_REGISTRY_ENTRIES "    {\"${variant}\", ambc_qemu_entries_${variant}},\n")
    configure_file(${qemu}/registry.c.in ${CMAKE_BINARY_DIR}/registry/${name}.c @ONLY)
    add_executable(${name}.elf ${CMAKE_BINARY_DIR}/registry/${name}.c $<TARGET_OBJECTS:harness-${build}>)
    target_include_directories(${name}.elf PRIVATE ${include_dirs})
    target_compile_options(${name}.elf PRIVATE ${flags} ${c_flags})
    target_link_libraries(${name}.elf PRIVATE ${name})
    target_link_options(${name}.elf PRIVATE ${core_${core}} ${link_flags} -T ${board_${core}}.ld)
    set_target_properties(${name}.elf PROPERTIES OUTPUT_NAME ${name} SUFFIX .elf
                          RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/elf
                          LINK_DEPENDS "${qemu}/target/sections.ld;${qemu}/target/${board_${core}}.ld")
    # variant build core board flags...: what run.cmake and bench/ read back.
    string(REPLACE ";" " " core_flags "${core_${core}}")
    string(APPEND manifest "${variant}|${build}|${core}|${contraction}|${board_${core}}|${core_flags}\n")
  endforeach()
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/manifest.txt "${manifest}")
