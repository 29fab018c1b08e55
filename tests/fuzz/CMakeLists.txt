# libFuzzer targets (clang only), one per input format a user hands to ccert. Every ccert
# library is compiled with -fsanitize=fuzzer-no-link and ASan + UBSan when
# CCERT_BUILD_FUZZERS is on (cmake/ccert_options.cmake); the fuzzers link libFuzzer's main.
# Configure and run (README.md, "Fuzzing"; .ci/run runs each briefly via scripts/fuzz.sh):
#   cmake -S . -B build-asan -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCCERT_BUILD_FUZZERS=ON
#   scripts/fuzz.sh build-asan 1000000
# Each fuzzer's seeds are tests/fuzz/corpus/<name>/ (valid inputs and reproducers of past
# crashes); ctest replays them once (label `fuzz`).
function(ccert_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_definitions(${name} PRIVATE CCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  # Replays the seeds (each file once, no mutation): a reproducer that crashes again fails.
  add_test(NAME fuzz.${name} COMMAND ${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz)
endfunction()

ccert_add_fuzzer(expression_fuzzer ccert::constraints)
ccert_add_fuzzer(case_file_fuzzer ccert::constraints)
ccert_add_fuzzer(urdf_fuzzer ccert::model)
ccert_add_fuzzer(certificate_fuzzer ccert::analyzer)
