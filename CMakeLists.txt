cmake_minimum_required(VERSION 3.25)
project(ambc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(AMBC_BUILD_TESTS "Build the test suite" ON)
option(AMBC_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(AMBC_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The golden files are checked byte for byte against a fresh compile by the
# golden_files test, so a build that runs that test elsewhere (the sanitizer
# pass of scripts/test.sh) may build the round-trip tests from them directly.
option(AMBC_ROUNDTRIP_FROM_GOLDEN "Build the round-trip tests from generated/ instead of running ambc" OFF)

if(AMBC_SANITIZE)
  set(AMBC_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${AMBC_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
  add_library(ambc_sanitizer_defaults OBJECT cmake/sanitizer_defaults.cpp)
  link_libraries(ambc_sanitizer_defaults)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# CVODE integrates the power-optimal continuation (solve/power_optimal/continuation.cpp).
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense)
# SLSQP maximises the load capacity of the bias linearization (solve/bias/capacity_optimiser.cpp).
find_package(NLopt 2.7 REQUIRED)
# LAPACK's balanced eigensolver (dgebal, dgeev) gives the poles of the dynamic
# models (solve/dynamics/eigenvalues.cpp): Eigen's EigenSolver does not balance.
find_package(LAPACK REQUIRED)
# Ipopt is the tests' and benchmark's second, independent optimiser for it.
if(AMBC_BUILD_TESTS OR AMBC_BUILD_BENCHMARKS)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
endif()

# The runtime: what generated headers include. Header-only on purpose, so a
# controller build needs nothing but a C++17 compiler and this include path.
add_library(ambc_runtime INTERFACE)
add_library(ambc::runtime ALIAS ambc_runtime)
target_include_directories(ambc_runtime INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/runtime/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(ambc_runtime INTERFACE cxx_std_17)

# Templates of the emitted text are compiled into the binary, so an installed
# ambc never looks for files next to itself.
file(GLOB AMBC_TEMPLATES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/templates/*.mustache)
set(AMBC_TEMPLATE_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/embedded_templates.cpp)
# A ';' would split the custom command's argument, so the list travels joined by '|'.
string(REPLACE ";" "|" AMBC_TEMPLATE_LIST "${AMBC_TEMPLATES}")
add_custom_command(
  OUTPUT ${AMBC_TEMPLATE_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DOUT=${AMBC_TEMPLATE_SOURCE} -DTEMPLATES=${AMBC_TEMPLATE_LIST}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_templates.cmake
  DEPENDS ${AMBC_TEMPLATES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_templates.cmake
  COMMENT "Embedding emitter templates"
  VERBATIM)

configure_file(compiler/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated_include/ambc_version.hpp @ONLY)

# The names the runtime declares in namespace ambc, which no spec may take as
# its name: found by the compiler in the runtime headers at build time, so
# that the list cannot drift from them (cmake/runtime_names.cmake).
file(GLOB AMBC_RUNTIME_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/include/ambc/*.hpp)
set(AMBC_RUNTIME_NAMES ${CMAKE_CURRENT_BINARY_DIR}/generated_include/runtime_names.inc)
add_custom_command(
  OUTPUT ${AMBC_RUNTIME_NAMES}
  COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DCXX_ID=${CMAKE_CXX_COMPILER_ID}
          -DINCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/runtime/include -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/runtime_names
          -DOUT=${AMBC_RUNTIME_NAMES} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/runtime_names.cmake
  DEPENDS ${AMBC_RUNTIME_HEADERS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/runtime_names.cmake
  COMMENT "Listing the names the runtime declares (spec names it refuses)"
  VERBATIM)

file(GLOB_RECURSE AMBC_COMPILER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/compiler/*.cpp)
list(FILTER AMBC_COMPILER_SOURCES EXCLUDE REGEX "/compiler/driver/")
add_library(ambc_compiler STATIC ${AMBC_COMPILER_SOURCES} ${AMBC_TEMPLATE_SOURCE} ${AMBC_RUNTIME_NAMES})
target_include_directories(ambc_compiler PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/compiler
  ${CMAKE_CURRENT_BINARY_DIR}/generated_include)
# The compiler's solvers call the runtime's kernels (the eq 72-73 Newton,
# interpolation): one copy of each algorithm, the one firmware runs.
target_link_libraries(ambc_compiler PUBLIC ambc_runtime PkgConfig::GINAC Eigen3::Eigen fmt::fmt yaml-cpp
  nlohmann_json::nlohmann_json SUNDIALS::cvode SUNDIALS::nvecserial NLopt::nlopt LAPACK::LAPACK)
# Eigen, GiNaC and the other headers cost about 4 s of parsing per source file
# at -O3, most of a clean build: parse them once per target instead.
set(AMBC_PRECOMPILED_HEADERS <Eigen/Dense> <ginac/ginac.h> <fmt/format.h> <yaml-cpp/yaml.h> <nlohmann/json.hpp>)
target_precompile_headers(ambc_compiler PRIVATE ${AMBC_PRECOMPILED_HEADERS})
# Identical output on every machine: no fused multiply-add contraction.
target_compile_options(ambc_compiler PUBLIC -Wall -Wextra -ffp-contract=off)
# GCC 12 reports -Wrestrict on ordinary `"literal" + std::string` (GCC bug 105329)
# and, at -O3, -Wstringop-overflow or -Warray-bounds on the same inlined
# char_traits::copy with a size no string can have: eight false warnings in
# every clean build. Real out-of-bounds access is the sanitizer pass's job, and
# those two stay on (PRIVATE) where tests compile the generated headers.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(ambc_compiler PUBLIC -Wno-restrict PRIVATE -Wno-stringop-overflow -Wno-array-bounds)
endif()

# libFuzzer's coverage feedback (fuzz/) needs only the code it fuzzes, the spec
# front end; instrumenting the solvers too would slow the sanitizer pass for nothing.
if(AMBC_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(AMBC_SPEC_SOURCES ${AMBC_COMPILER_SOURCES})
  list(FILTER AMBC_SPEC_SOURCES INCLUDE REGEX "/compiler/frontend/")
  # (and a precompiled header built without that instrumentation would not match them)
  set_source_files_properties(${AMBC_SPEC_SOURCES} PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link
    SKIP_PRECOMPILE_HEADERS ON)
endif()

add_executable(ambc compiler/driver/main.cpp)
target_link_libraries(ambc PRIVATE ambc_compiler CLI11::CLI11)

# cmake --install: the compiler, the runtime headers and a CMake package, so a
# controller build can find_package(ambc) and call ambc_generate().
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(ambc_runtime PROPERTIES EXPORT_NAME runtime)
install(TARGETS ambc ambc_runtime EXPORT ambcTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY runtime/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(AMBC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ambc)
install(EXPORT ambcTargets NAMESPACE ambc:: DESTINATION ${AMBC_CMAKE_DIR})
configure_package_config_file(cmake/ambcConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/ambcConfig.cmake
  INSTALL_DESTINATION ${AMBC_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ambcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ambcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ambcConfigVersion.cmake
  cmake/ambcGenerate.cmake DESTINATION ${AMBC_CMAKE_DIR})

if(AMBC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AMBC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(AMBC_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_subdirectory(fuzz)
endif()
