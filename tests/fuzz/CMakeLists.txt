# libFuzzer targets (clang only): configure a separate build with
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCCERT_BUILD_FUZZERS=ON
# and run e.g. build-fuzz/tests/fuzz/expression_fuzzer -max_total_time=300 tests/fuzz/corpus
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CCERT_BUILD_FUZZERS needs clang (libFuzzer): set CMAKE_CXX_COMPILER=clang++")
endif()

# Coverage feedback from the code under test, with AddressSanitizer and UBSan.
target_compile_options(ccert_constraints PRIVATE -fsanitize=fuzzer-no-link,address,undefined)

add_executable(expression_fuzzer expression_fuzzer.cc)
target_link_libraries(expression_fuzzer PRIVATE ccert::constraints)
target_compile_options(expression_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(expression_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

# Case-file loader: seed with the bundled cases, e.g.
#   build-fuzz/tests/fuzz/case_file_fuzzer -dict=tests/fuzz/case_file.dict CORPUS cases
add_executable(case_file_fuzzer case_file_fuzzer.cc)
target_link_libraries(case_file_fuzzer PRIVATE ccert::constraints)
target_compile_definitions(case_file_fuzzer PRIVATE CCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(case_file_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(case_file_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
