find_package(benchmark REQUIRED)

# Derivation time against pole count, beside GiNaC's generic inverse of R.
add_executable(bench_derivation bench_derivation.cpp)
target_link_libraries(bench_derivation PRIVATE ambc_compiler benchmark::benchmark_main)

# The generated force() against an Eigen dynamic-size evaluation of the same model.
set(AMBC_BENCH_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(OUTPUT ${AMBC_BENCH_GENERATED}/radial8/radial8.hpp ${AMBC_BENCH_GENERATED}/radial8/radial8_bias.hpp
  COMMAND $<TARGET_FILE:ambc> compile ${PROJECT_SOURCE_DIR}/specs/radial8.yaml -o ${AMBC_BENCH_GENERATED} > /dev/null
  DEPENDS ambc ${PROJECT_SOURCE_DIR}/specs/radial8.yaml)
add_custom_target(bench_generated_headers DEPENDS ${AMBC_BENCH_GENERATED}/radial8/radial8.hpp
                                                  ${AMBC_BENCH_GENERATED}/radial8/radial8_bias.hpp)
add_executable(bench_force bench_force.cpp)
add_dependencies(bench_force bench_generated_headers)
target_include_directories(bench_force PRIVATE ${AMBC_BENCH_GENERATED})
target_link_libraries(bench_force PRIVATE ambc::runtime Eigen3::Eigen benchmark::benchmark_main)

# `ambc compile specs/radial8.yaml` end to end, beside spawning /bin/true.
add_executable(bench_compile bench_compile.cpp)
add_dependencies(bench_compile ambc)
target_compile_definitions(bench_compile PRIVATE AMBC_BINARY="$<TARGET_FILE:ambc>"
                                                 AMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_compile PRIVATE benchmark::benchmark_main)

# The emitted bias bank (eq 28) against a dynamic-size Eigen evaluation, and the emitted eq 69-73 solver.
add_executable(bench_bias bench_bias.cpp)
add_dependencies(bench_bias bench_generated_headers)
target_include_directories(bench_bias PRIVATE ${AMBC_BENCH_GENERATED})
target_link_libraries(bench_bias PRIVATE ambc::runtime Eigen3::Eigen benchmark::benchmark_main)

# currents_optimal() of the emitted power-optimal table, beside force() and
# online Newton, and the table build at 360 x 100.
add_custom_command(OUTPUT ${AMBC_BENCH_GENERATED}/radial8_power/radial8_power.hpp
                          ${AMBC_BENCH_GENERATED}/radial8_power/radial8_power_power_optimal.hpp
  COMMAND $<TARGET_FILE:ambc> compile ${PROJECT_SOURCE_DIR}/specs/radial8_power.yaml -o ${AMBC_BENCH_GENERATED} > /dev/null
  DEPENDS ambc ${PROJECT_SOURCE_DIR}/specs/radial8_power.yaml)
add_custom_target(bench_power_optimal_headers
  DEPENDS ${AMBC_BENCH_GENERATED}/radial8_power/radial8_power_power_optimal.hpp)
# bench_power_optimal_native: the same header and benchmarks built for this
# machine's instruction set, as a firmware build targets its processor: on
# x86-64 the baseline is SSE2 without FMA, two-operand instructions that need
# a copy or a load per product; read both builds' figures (each with its own
# ratios), never mix.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native AMBC_HAS_MARCH_NATIVE)
set(power_optimal_benches bench_power_optimal)
if(AMBC_HAS_MARCH_NATIVE)
  list(APPEND power_optimal_benches bench_power_optimal_native)
endif()
foreach(bench ${power_optimal_benches})
  add_executable(${bench} bench_power_optimal.cpp)
  add_dependencies(${bench} bench_power_optimal_headers)
  target_include_directories(${bench} PRIVATE ${AMBC_BENCH_GENERATED})
  target_compile_definitions(${bench} PRIVATE AMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${bench} PRIVATE ambc_compiler ambc::runtime benchmark::benchmark_main)
endforeach()
if(AMBC_HAS_MARCH_NATIVE)
  target_compile_options(bench_power_optimal_native PRIVATE -march=native)
endif()

# The load capacity's search against the one it replaced, SLSQP against Ipopt.
add_executable(bench_load_capacity bench_load_capacity.cpp legacy_load_capacity.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/ipopt_capacity.cpp)
target_link_libraries(bench_load_capacity PRIVATE ambc_compiler PkgConfig::IPOPT benchmark::benchmark_main)
target_compile_definitions(bench_load_capacity PRIVATE AMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The spec front end on N chained parameters: linear in N (it was quadratic).
add_executable(bench_spec_reader bench_spec_reader.cpp)
target_link_libraries(bench_spec_reader PRIVATE ambc_compiler benchmark::benchmark_main)

# The eq 72-73 Newton the compiler runs: the runtime's kernel against the Eigen iteration it replaced.
add_executable(bench_bias_newton bench_bias_newton.cpp)
target_link_libraries(bench_bias_newton PRIVATE ambc_compiler benchmark::benchmark_main)
target_compile_definitions(bench_bias_newton PRIVATE AMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The generated radial8 force() and its Jacobians against a hand-written
# evaluation and SymPy's generated code (bench/peers/), with counted flops.
add_executable(bench_codegen bench_codegen.cpp)
add_dependencies(bench_codegen bench_generated_headers)
target_include_directories(bench_codegen PRIVATE ${AMBC_BENCH_GENERATED} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_codegen PRIVATE ambc::runtime benchmark::benchmark_main)

# Firmware cost figures under QEMU (instructions per call, flash, stack, operations):
# writes bench/qemu_costs.md and .json from tests/qemu's variants (bench/qemu_costs.cmake).
if(TARGET ambc_qemu_host)
  add_custom_target(bench-qemu-costs
    COMMAND ${CMAKE_COMMAND} -DHOST=$<TARGET_FILE:ambc_qemu_host> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DQEMU=${AMBC_QEMU_ARM} -DGENERATOR=${CMAKE_GENERATOR} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/qemu_costs -DOUT_DIR=${CMAKE_CURRENT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/qemu_costs.cmake
    DEPENDS ambc_qemu_host
    COMMENT "Firmware cost table under QEMU -icount: bench/qemu_costs.md, bench/qemu_costs.json"
    USES_TERMINAL)
endif()
