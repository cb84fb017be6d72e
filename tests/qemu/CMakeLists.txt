# The generated code on Cortex-M, under QEMU (docs/firmware.md): every entry
# point of the variant sources in variants/ (today the C++ headers of
# radial8, radial8_power, radial16_series and thrust, from generated/) is
# cross-built for Cortex-M4F, M7 and M3 (firmware/), run bare-metal on
# inputs this host draws, and compared with this host's build of the same
# source: bit for bit with -ffp-contract=off, within the stated bounds with
# GCC's fused multiply-adds. A variant source added to variants/ (a C back
# end's, say) is built, run and compared with no change here.
find_program(AMBC_ARM_CXX arm-none-eabi-g++)
find_program(AMBC_ARM_CC arm-none-eabi-gcc)
find_program(AMBC_QEMU_ARM qemu-system-arm)
if(NOT AMBC_ARM_CXX OR NOT AMBC_ARM_CC OR NOT AMBC_QEMU_ARM)
  message(STATUS "No arm-none-eabi-g++/gcc or qemu-system-arm: the firmware_qemu test is not registered "
                 "(scripts/install-deps.sh installs them)")
  return()
endif()

file(GLOB AMBC_QEMU_VARIANTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/variants/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/variants/*.c)
set(registry_declarations "")
set(registry_entries "")
set(has_c_variant FALSE)
foreach(source ${AMBC_QEMU_VARIANTS})
  get_filename_component(variant ${source} NAME_WE)
  string(APPEND registry_declarations
         "const struct ambc_qemu_entry* const* ambc_qemu_entries_${variant}(unsigned* count);\n")
  string(APPEND registry_entries "    {\"${variant}\", ambc_qemu_entries_${variant}},\n")
  if(source MATCHES "\\.c$")
    set(has_c_variant TRUE)
  endif()
endforeach()
if(has_c_variant)
  enable_language(C)
endif()
set(AMBC_QEMU_REGISTRY_DECLARATIONS "${registry_declarations}")
set(AMBC_QEMU_REGISTRY_ENTRIES "${registry_entries}")
configure_file(registry.c.in ${CMAKE_CURRENT_BINARY_DIR}/registry.cpp @ONLY)

# The host's build of the variants: the firmware's flags but for the core,
# with -ffp-contract=off (x86-64 has no fused multiply-add at its baseline
# anyway) and -O2 as on the target. The harness's own C (the registry, the
# empty entry) builds as C++ here; ambc_qemu.h gives it C linkage.
add_executable(ambc_qemu_host host/ambc_qemu_host.cpp harness/empty.c ${CMAKE_CURRENT_BINARY_DIR}/registry.cpp
               ${AMBC_QEMU_VARIANTS})
set_source_files_properties(harness/empty.c PROPERTIES LANGUAGE CXX)
set_target_properties(ambc_qemu_host PROPERTIES CXX_STANDARD 17 CXX_EXTENSIONS OFF)
target_include_directories(ambc_qemu_host PRIVATE harness ${PROJECT_SOURCE_DIR}/generated ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(ambc_qemu_host PRIVATE ambc::runtime)
target_compile_definitions(ambc_qemu_host PRIVATE AMBC_QEMU_HOST)
set_source_files_properties(${AMBC_QEMU_VARIANTS} PROPERTIES COMPILE_OPTIONS
  "-O2;-ffp-contract=off;-fno-math-errno;-Wall;-Wextra;-Wdouble-promotion;-Werror")

add_test(NAME firmware_qemu
  COMMAND ${CMAKE_COMMAND} -DHOST=$<TARGET_FILE:ambc_qemu_host> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DQEMU=${AMBC_QEMU_ARM} -DGENERATOR=${CMAKE_GENERATOR} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/firmware_qemu
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)
set_tests_properties(firmware_qemu PROPERTIES LABELS "firmware;qemu" TIMEOUT 900)

# The comparison itself can fail: the host's own results pass, spoilt ones
# (a bit, an error past the bound, a missing entry) do not. No QEMU needed.
add_test(NAME firmware_compare_selftest COMMAND ambc_qemu_host selftest ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(firmware_compare_selftest PROPERTIES LABELS "firmware")
