find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and paper-number tests: one binary, every tests/unit/*.cpp.
file(GLOB AMBC_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(ambc_unit_tests ${AMBC_UNIT_TEST_SOURCES})
target_link_libraries(ambc_unit_tests PRIVATE ambc_compiler GTest::gtest_main)
target_precompile_headers(ambc_unit_tests PRIVATE ${AMBC_PRECOMPILED_HEADERS} <gtest/gtest.h>)
# GNU Octave solves the closed-loop tests' own loops (test_closed_loop.cpp).
find_program(AMBC_OCTAVE NAMES octave-cli octave)
target_compile_definitions(ambc_unit_tests PRIVATE
  AMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AMBC_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  AMBC_OCTAVE="${AMBC_OCTAVE}")
gtest_discover_tests(ambc_unit_tests DISCOVERY_TIMEOUT 60)

# The specs are specs/*.yaml: a spec added there is compiled, golden-checked
# and round-tripped with no list to edit. What each writes is its golden
# directory, generated/<spec>/: ambc cannot run here, before it is built, and
# the golden_files test holds that directory equal to `ambc outputs` and to a
# fresh compile. A new spec has none until update-golden writes it (the
# golden_files test says so); the glob then configures again by itself.
file(GLOB AMBC_SPEC_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/specs/*.yaml)
file(GLOB AMBC_GOLDEN_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*/*)
set(AMBC_SPECS "")
set(AMBC_BIAS_SPECS "")
foreach(spec_file ${AMBC_SPEC_FILES})
  get_filename_component(spec ${spec_file} NAME_WE)
  list(APPEND AMBC_SPECS ${spec})
  if(EXISTS ${PROJECT_SOURCE_DIR}/generated/${spec}/${spec}_bias.hpp)
    list(APPEND AMBC_BIAS_SPECS ${spec})
  endif()
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/generated/${spec}/${spec}.hpp)
    message(WARNING "specs/${spec}.yaml has no golden files: cmake --build <build> --target update-golden")
  endif()
endforeach()

# Golden files: a fresh `ambc compile` of every spec, run as its own process
# (twice, so run-to-run nondeterminism shows), must equal generated/ byte for
# byte. `cmake --build build --target update-golden` rewrites generated/.
add_test(NAME golden_files
  COMMAND ${CMAKE_COMMAND} -DAMBC=$<TARGET_FILE:ambc> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/golden_check "-DSPECS=${AMBC_SPECS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_check.cmake)
set(AMBC_SPEC_PATHS "")
foreach(spec ${AMBC_SPECS})
  list(APPEND AMBC_SPEC_PATHS ${PROJECT_SOURCE_DIR}/specs/${spec}.yaml)
endforeach()
add_custom_target(update-golden
  COMMAND $<TARGET_FILE:ambc> compile ${AMBC_SPEC_PATHS} -o ${PROJECT_SOURCE_DIR}/generated
  DEPENDS ambc
  COMMENT "Rewriting the golden files in generated/")

# The command line as a user meets it: exit codes, messages, no partial output.
# Under the sanitizers the command line is exercised on the 6-pole, whose
# solve takes a quarter of the 8-pole's there (2.5 s against 10 s per compile).
set(AMBC_CLI_SPEC "")
if(AMBC_SANITIZE)
  set(AMBC_CLI_SPEC -DSPEC=asymmetric6 -DPOLES=6 -DCOILS=6 -DCURRENTS=5)
endif()
add_test(NAME cli_behaviour
  COMMAND ${CMAKE_COMMAND} -DAMBC=$<TARGET_FILE:ambc> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli_check ${AMBC_CLI_SPEC}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_check.cmake)

# Round trip: compile every spec at build time, build the headers into a test,
# and check them against the compiler's own model and against the physics.
set(AMBC_ROUNDTRIP_DIR ${CMAKE_CURRENT_BINARY_DIR}/roundtrip)
set(AMBC_ROUNDTRIP_HEADERS "")
# The round-trip tests include every spec's headers through these two, so that
# they, too, name no spec (tests/roundtrip/generated_apis.hpp, bias_apis.hpp).
set(spec_includes "")
set(spec_apis "")
set(bias_includes "")
set(bias_apis "")
foreach(spec ${AMBC_SPECS})
  string(APPEND spec_includes "#include \"${spec}/${spec}.hpp\"\n")
  string(APPEND spec_apis " X(${spec})")
endforeach()
foreach(spec ${AMBC_BIAS_SPECS})
  string(APPEND bias_includes "#include \"${spec}/${spec}_bias.hpp\"\n")
  string(APPEND bias_apis " X(${spec})")
endforeach()
file(CONFIGURE OUTPUT ${AMBC_ROUNDTRIP_DIR}/all_specs.hpp CONTENT
"// Written by tests/CMakeLists.txt: the header of every spec in specs/.\n#pragma once\n\n${spec_includes}
#define AMBC_FOR_EACH_SPEC(X)${spec_apis}\n")
file(CONFIGURE OUTPUT ${AMBC_ROUNDTRIP_DIR}/all_bias_specs.hpp CONTENT
"// Written by tests/CMakeLists.txt: the bias bank of every spec in specs/ that has one.\n#pragma once\n\n${bias_includes}
#define AMBC_FOR_EACH_BIAS_SPEC(X)${bias_apis}\n")
foreach(spec ${AMBC_SPECS})
  set(header ${AMBC_ROUNDTRIP_DIR}/${spec}/${spec}.hpp)
  # The other files the spec writes (bias bank, power-optimal table, dynamics), as its golden directory has them.
  set(extra_outputs "")
  file(GLOB golden RELATIVE ${PROJECT_SOURCE_DIR}/generated/${spec} ${PROJECT_SOURCE_DIR}/generated/${spec}/*)
  foreach(file ${golden})
    if(NOT file STREQUAL "${spec}.hpp")
      list(APPEND extra_outputs ${AMBC_ROUNDTRIP_DIR}/${spec}/${file})
    endif()
  endforeach()
  if(AMBC_ROUNDTRIP_FROM_GOLDEN)
    # Every file ambc writes for the spec, copied from generated/.
    list(TRANSFORM golden PREPEND ${PROJECT_SOURCE_DIR}/generated/${spec}/)
    add_custom_command(OUTPUT ${header} ${extra_outputs}
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/generated/${spec} ${AMBC_ROUNDTRIP_DIR}/${spec}
      DEPENDS ${golden}
      COMMENT "generated/${spec} (golden files, round trip)")
  else()
    add_custom_command(OUTPUT ${header} ${extra_outputs}
      COMMAND $<TARGET_FILE:ambc> compile ${PROJECT_SOURCE_DIR}/specs/${spec}.yaml -o ${AMBC_ROUNDTRIP_DIR} > /dev/null
      DEPENDS ambc ${PROJECT_SOURCE_DIR}/specs/${spec}.yaml
      COMMENT "ambc compile specs/${spec}.yaml (round trip)")
  endif()
  list(APPEND AMBC_ROUNDTRIP_HEADERS ${header} ${extra_outputs})
endforeach()
# A test spec with a singular inductance matrix and an amplifier (not from a paper).
set(header ${AMBC_ROUNDTRIP_DIR}/quad4_amplifier/quad4_amplifier_dynamics.hpp)
add_custom_command(OUTPUT ${header}
  COMMAND $<TARGET_FILE:ambc> compile ${CMAKE_CURRENT_SOURCE_DIR}/dynamics/quad4_amplifier.yaml -o ${AMBC_ROUNDTRIP_DIR} > /dev/null
  DEPENDS ambc ${CMAKE_CURRENT_SOURCE_DIR}/dynamics/quad4_amplifier.yaml
  COMMENT "ambc compile tests/dynamics/quad4_amplifier.yaml (round trip)")
list(APPEND AMBC_ROUNDTRIP_HEADERS ${header})
# A bias bank of more than ten coils for the firmware test (case_index by binary search).
set(header ${AMBC_ROUNDTRIP_DIR}/ring12_fault/ring12_fault_bias.hpp)
add_custom_command(OUTPUT ${header} ${AMBC_ROUNDTRIP_DIR}/ring12_fault/ring12_fault.hpp
  COMMAND $<TARGET_FILE:ambc> compile ${CMAKE_CURRENT_SOURCE_DIR}/firmware/ring12_fault.yaml -o ${AMBC_ROUNDTRIP_DIR} > /dev/null
  DEPENDS ambc ${CMAKE_CURRENT_SOURCE_DIR}/firmware/ring12_fault.yaml
  COMMENT "ambc compile tests/firmware/ring12_fault.yaml (firmware test)")
list(APPEND AMBC_ROUNDTRIP_HEADERS ${header})
add_custom_target(roundtrip_headers DEPENDS ${AMBC_ROUNDTRIP_HEADERS})

# What a controller build demands of a generated header.
set(AMBC_GENERATED_CODE_FLAGS -Wall -Wextra -Werror -pedantic -Wshadow -Wconversion -Wdouble-promotion -Wfloat-equal)

add_executable(ambc_roundtrip_tests roundtrip/roundtrip_test.cpp roundtrip/float_variant.cpp roundtrip/dynamics_roundtrip.cpp
  roundtrip/dynamics_float.cpp roundtrip/power_optimal_roundtrip.cpp)
add_dependencies(ambc_roundtrip_tests roundtrip_headers)
target_include_directories(ambc_roundtrip_tests PRIVATE ${AMBC_ROUNDTRIP_DIR})
target_link_libraries(ambc_roundtrip_tests PRIVATE ambc_compiler ambc::runtime GTest::gtest_main)
# GNU Octave runs the emitted <name>_dynamics.m files (OctaveFunction test, about 1 s).
target_compile_definitions(ambc_roundtrip_tests PRIVATE AMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AMBC_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  AMBC_ROUNDTRIP_DIR="${AMBC_ROUNDTRIP_DIR}" AMBC_OCTAVE="${AMBC_OCTAVE}")
set_source_files_properties(roundtrip/float_variant.cpp roundtrip/dynamics_float.cpp roundtrip/power_optimal_roundtrip.cpp
  PROPERTIES COMPILE_OPTIONS "${AMBC_GENERATED_CODE_FLAGS}")
gtest_discover_tests(ambc_roundtrip_tests DISCOVERY_TIMEOUT 60)

# The installed CMake package, used by a standalone project (find_package + ambc_generate).
add_test(NAME installed_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/package_check.cmake)

# The HTML design report in headless Chromium: every figure must render, no
# two curves coincide in one style, one unit per axis (tests/html_check.cmake).
add_test(NAME html_report
  COMMAND ${CMAKE_COMMAND} -DAMBC=$<TARGET_FILE:ambc> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/html_check "-DSPECS=radial8;radial8_power;thrust;threedof;horseshoe1dof"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/html_check.cmake)

# examples/thrust_pid: a standalone program on the generated thrust dynamics
# header (closed loop of the dynamics paper §II-A), built with the controller
# flags and run as a test.
add_executable(thrust_pid_example ${PROJECT_SOURCE_DIR}/examples/thrust_pid/thrust_pid.cpp)
add_dependencies(thrust_pid_example roundtrip_headers)
target_include_directories(thrust_pid_example PRIVATE ${AMBC_ROUNDTRIP_DIR})
target_link_libraries(thrust_pid_example PRIVATE ambc::runtime Eigen3::Eigen)
target_compile_options(thrust_pid_example PRIVATE ${AMBC_GENERATED_CODE_FLAGS})
add_test(NAME example_thrust_pid COMMAND thrust_pid_example)
add_executable(ambc_bias_roundtrip_tests roundtrip/bias_roundtrip_test.cpp roundtrip/bias_float_variant.cpp)
set_source_files_properties(roundtrip/bias_float_variant.cpp PROPERTIES COMPILE_OPTIONS "${AMBC_GENERATED_CODE_FLAGS}")
add_dependencies(ambc_bias_roundtrip_tests roundtrip_headers)
target_include_directories(ambc_bias_roundtrip_tests PRIVATE ${AMBC_ROUNDTRIP_DIR})
target_link_libraries(ambc_bias_roundtrip_tests PRIVATE ambc_compiler ambc::runtime GTest::gtest_main)
target_compile_definitions(ambc_bias_roundtrip_tests PRIVATE AMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(ambc_bias_roundtrip_tests DISCOVERY_TIMEOUT 60)

# The load capacity against a second, independent optimiser (Ipopt, from
# random starts) and the pole-flux bound. It repeats no code the sanitizers
# would see differently, so scripts/test.sh runs it in the first pass only.
add_executable(capacity_crosscheck crosscheck/test_capacity_crosscheck.cpp support/ipopt_capacity.cpp)
target_link_libraries(capacity_crosscheck PRIVATE ambc_compiler PkgConfig::IPOPT GTest::gtest_main)
target_compile_definitions(capacity_crosscheck PRIVATE AMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(capacity_crosscheck DISCOVERY_TIMEOUT 60)

# Firmware calls with NaN, +-inf, huge values and bad fault masks, built as
# GNU C++17 after <cerrno>/<cstdio>/<cmath> (whose macros once broke headers);
# under the sanitizers, UBSan aborts on any undefined behaviour.
add_executable(ambc_firmware_tests firmware/firmware_hostile_test.cpp)
add_dependencies(ambc_firmware_tests roundtrip_headers)
set_target_properties(ambc_firmware_tests PROPERTIES CXX_STANDARD 17 CXX_EXTENSIONS ON)
target_include_directories(ambc_firmware_tests PRIVATE ${AMBC_ROUNDTRIP_DIR})
target_link_libraries(ambc_firmware_tests PRIVATE ambc::runtime GTest::gtest_main)
target_compile_options(ambc_firmware_tests PRIVATE ${AMBC_GENERATED_CODE_FLAGS})
gtest_discover_tests(ambc_firmware_tests DISCOVERY_TIMEOUT 60)

# The look-ups' cell split on a target that rounds in one instruction (x86-64
# with SSE4.1 stands in for it) against the SSE2 baseline's, bit for bit.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-msse4.1 AMBC_HAS_SSE41_FLAG)
if(AMBC_HAS_SSE41_FLAG AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|i.86")
  add_executable(ambc_rounding_path_tests firmware/rounding_path_test.cpp)
  target_link_libraries(ambc_rounding_path_tests PRIVATE ambc::runtime GTest::gtest_main)
  target_compile_options(ambc_rounding_path_tests PRIVATE -msse4.1 ${AMBC_GENERATED_CODE_FLAGS})
  gtest_discover_tests(ambc_rounding_path_tests DISCOVERY_TIMEOUT 60)
endif()

# Firmware carries the tables it calls: one look-up, one table in the object.
add_library(one_table_footprint OBJECT firmware/one_table_footprint.cpp)
add_dependencies(one_table_footprint roundtrip_headers)
target_include_directories(one_table_footprint PRIVATE ${AMBC_ROUNDTRIP_DIR})
target_link_libraries(one_table_footprint PRIVATE ambc::runtime)
target_compile_options(one_table_footprint PRIVATE ${AMBC_GENERATED_CODE_FLAGS})
add_test(NAME table_footprint
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECT=$<TARGET_OBJECTS:one_table_footprint>"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/footprint_check.cmake)

# The command line given hostile input: files that are not files, exit codes,
# no output from a refused spec, and every standard-library macro of the
# build's compiler refused as a name (scripts/standard-macros.sh).
add_test(NAME hostile_cli
  COMMAND ${CMAKE_COMMAND} -DAMBC=$<TARGET_FILE:ambc> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DCXX=${CMAKE_CXX_COMPILER} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/hostile_check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/hostile_check.cmake)

# Hostile spec file names and titles (issue 24): a name with a SystemCall, a
# C++ namespace or an Octave system() on lines of its own, and titles a
# comment cannot carry, through the C++ compiler (-Werror, -trigraphs),
# Octave, gmsh and GetDP (one `ambc fem` run): nothing runs, nothing changes
# meaning. About 5 s of CPU, most of it the fem run.
add_test(NAME hostile_file_names
  COMMAND ${CMAKE_COMMAND} -DAMBC=$<TARGET_FILE:ambc> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DCXX=${CMAKE_CXX_COMPILER} "-DOCTAVE=${AMBC_OCTAVE}" -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/hostile_names
          -P ${CMAKE_CURRENT_SOURCE_DIR}/hostile_names_check.cmake)

# Issue 24: no user file lost, nothing left behind, bounded work.
# compile and report --html remove and replace only what ambc wrote; SIGINT
# while writing leaves no staging folder (tests/output_safety_check.cmake).
add_test(NAME output_safety
  COMMAND ${CMAKE_COMMAND} -DAMBC=$<TARGET_FILE:ambc> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/output_safety_check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/output_safety_check.cmake)
# ambc fem's options, output folder, geometry bounds, and gmsh runs that fail,
# hang or are interrupted, with a fake gmsh (tests/fem_cli_check.cmake).
add_test(NAME fem_cli
  COMMAND ${CMAKE_COMMAND} -DAMBC=$<TARGET_FILE:ambc> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fem_cli_check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/fem_cli_check.cmake)
# Every runtime name refused as a spec's name, every other name from the
# runtime headers compiled into headers that build (tests/runtime_names_check.cmake).
add_test(NAME runtime_names
  COMMAND ${CMAKE_COMMAND} -DAMBC=$<TARGET_FILE:ambc> -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCXX=${CMAKE_CXX_COMPILER}
          -DNAMES=${AMBC_RUNTIME_NAMES} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/runtime_names_check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/runtime_names_check.cmake)
# Headers built as C++14 stop at an #error naming C++17 (tests/cxx14_check.cmake).
add_test(NAME cxx14_refused
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCXX=${CMAKE_CXX_COMPILER}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cxx14_check -P ${CMAKE_CURRENT_SOURCE_DIR}/cxx14_check.cmake)
# A power-optimal table that reaches B_sat warns at compile, and the text
# report has a power-optimal section (tests/power_warning_check.cmake).
add_test(NAME power_optimal_warning
  COMMAND ${CMAKE_COMMAND} -DAMBC=$<TARGET_FILE:ambc> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/power_warning_check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/power_warning_check.cmake)

# Cortex-M4F/M7/M3 under QEMU (registered only where the cross toolchain and QEMU are).
add_subdirectory(qemu)
