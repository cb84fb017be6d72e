# A controller build as a user writes it: the installed ambc package only.
cmake_minimum_required(VERSION 3.25)
project(ambc_package_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ambc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror -pedantic)
ambc_generate(TARGET consumer SPECS ${SPEC})
