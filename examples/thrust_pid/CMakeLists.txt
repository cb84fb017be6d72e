# Standalone build of the thrust PID example against a generated header:
#   cmake -S examples/thrust_pid -B build-example -DAMBC=/path/to/ambc -DAMBC_ROOT=/path/to/ambc/source
# (the main build also builds and runs it as the test example_thrust_pid).
cmake_minimum_required(VERSION 3.20)
project(thrust_pid CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(AMBC "ambc" CACHE FILEPATH "the ambc compiler")
set(AMBC_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "ambc source tree (specs/, runtime/include)")
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(OUTPUT ${GEN}/thrust/thrust_dynamics.hpp
  COMMAND ${AMBC} compile ${AMBC_ROOT}/specs/thrust.yaml -o ${GEN}
  DEPENDS ${AMBC_ROOT}/specs/thrust.yaml)
add_executable(thrust_pid thrust_pid.cpp ${GEN}/thrust/thrust_dynamics.hpp)
target_include_directories(thrust_pid PRIVATE ${GEN} ${AMBC_ROOT}/runtime/include)
target_link_libraries(thrust_pid PRIVATE Eigen3::Eigen)
