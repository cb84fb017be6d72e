find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and paper-number tests: one binary, every tests/unit/*.cpp.
file(GLOB AMBC_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(ambc_unit_tests ${AMBC_UNIT_TEST_SOURCES})
target_link_libraries(ambc_unit_tests PRIVATE ambc_compiler GTest::gtest_main)
target_compile_definitions(ambc_unit_tests PRIVATE
  AMBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AMBC_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
gtest_discover_tests(ambc_unit_tests DISCOVERY_TIMEOUT 60)
