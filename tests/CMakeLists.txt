# Tests mirror the folders: every tests/<folder>/*_test.cc is one GoogleTest binary linked
# against ccert::<folder> (and the extra libraries named below), registered with ctest as
# <folder>.<file>. Tests find bundled files through CCERT_SOURCE_DIR.
find_package(GTest CONFIG REQUIRED)

function(ccert_add_folder_tests folder)
  if(NOT TARGET ccert_${folder})
    return()
  endif()
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  foreach(source ${test_sources})
    get_filename_component(stem ${source} NAME_WE)
    set(target ${folder}_${stem})
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE ccert::${folder} ${ARGN} GTest::gtest_main
                          GTest::gmock)
    target_compile_definitions(${target} PRIVATE CCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               CCERT_BINARY_DIR="${PROJECT_BINARY_DIR}")
    add_test(NAME ${folder}.${stem} COMMAND ${target})
  endforeach()
endfunction()

ccert_add_folder_tests(model fcl)  # geometry_test cross-checks closed forms against FCL
find_package(yaml-cpp REQUIRED)
ccert_add_folder_tests(constraints yaml-cpp)  # case_file_test checks the normalised YAML text
# Interval tests check against exact rationals (GMP); scalar tests evaluate with ceres::Jet.
find_package(Ceres REQUIRED)
ccert_add_folder_tests(reachability gmpxx gmp Ceres::ceres fcl)  # fcl: CCD cross-check of obstacle_validity_test
# The QP solver is cross-checked against CGAL's exact QP solver (one test file includes CGAL).
find_package(CGAL REQUIRED)
ccert_add_folder_tests(controller CGAL::CGAL gmpxx gmp)
ccert_add_folder_tests(analyzer)
# The random-problem oracle (issue 15): 160 problems on two threads, ~80 s on two idle cores;
# the sanitizer pass leaves it out.
set_tests_properties(analyzer.joint_oracle_test PROPERTIES LABELS slow PROCESSORS 2)
find_package(nlohmann_json REQUIRED)
ccert_add_folder_tests(reports nlohmann_json::nlohmann_json)  # the test parses report.json
ccert_add_folder_tests(cli)

# Golden reports: one ctest per bundled case, so that ctest -j runs them side by side. They
# run the `ccert` binary and are labelled `golden` (the sanitizer pass of .ci/run leaves them
# out: they run the same analyses as the Release pass at a third of the speed).
add_executable(reports_golden_cases reports/golden_cases.cc)
target_link_libraries(reports_golden_cases PRIVATE ccert::reports nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(reports_golden_cases PRIVATE CCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           CCERT_BINARY_DIR="${PROJECT_BINARY_DIR}")
file(GLOB golden_cases CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cases/*.yaml)
foreach(case_file ${golden_cases})
  get_filename_component(stem ${case_file} NAME_WE)
  add_test(NAME reports.golden.${stem} COMMAND reports_golden_cases
           --gtest_filter=Cases/GoldenReport.MatchesTheCheckedInReport/${stem})
  set_tests_properties(reports.golden.${stem} PROPERTIES LABELS golden)
endforeach()

add_dependencies(reports_golden_cases ccert)

# Include-layering lint: the map of allowed dependencies of DESIGN.md §5.
add_executable(layering_test layering_test.cc)
target_link_libraries(layering_test PRIVATE ccert::options GTest::gtest_main)
target_compile_definitions(layering_test PRIVATE CCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME layering COMMAND layering_test)

# The installed package (issue 16): cmake --install into a temporary prefix, then a consumer
# project outside the tree builds with find_package(ccert) and certifies a bundled case.
# The Debian package is tested by .ci/run (it installs into the system).
add_test(NAME package.install_and_consume
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/package-test.sh ${PROJECT_BINARY_DIR} --install)
set_tests_properties(package.install_and_consume PROPERTIES LABELS package)

if(CCERT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# The lint, usage and init tests run the built `ccert` binary.
foreach(target cli_lint_test cli_usage_test cli_init_test)
  if(TARGET ${target} AND TARGET ccert)
    add_dependencies(${target} ccert)
  endif()
endforeach()
