# libFuzzer on the spec front end (clang, with AMBC_SANITIZE=ON). scripts/fuzz.sh
# runs it for a bounded time from the seed corpus of specs/ and tests/bad/.
add_executable(spec_fuzzer spec_fuzzer.cpp)
target_link_libraries(spec_fuzzer PRIVATE ambc_compiler)
target_link_options(spec_fuzzer PRIVATE -fsanitize=fuzzer)
