# Google Benchmark programs: bench/<name>_benchmark.cc, linked against every ccert library.
# Run them from a Release or RelWithDebInfo build and quote medians
# (--benchmark_repetitions=10 --benchmark_report_aggregates_only=true).
find_package(benchmark REQUIRED)

set(ccert_libraries "")
foreach(folder model constraints reachability analyzer reports controller)
  if(TARGET ccert_${folder})
    list(APPEND ccert_libraries ccert::${folder})
  endif()
endforeach()

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(source ${bench_sources})
  get_filename_component(stem ${source} NAME_WE)
  add_executable(${stem} ${source})
  if(stem STREQUAL "qp_solver_benchmark")
    # The QP solve alone needs the controller only; CGAL times the exact solve beside it.
    find_package(CGAL REQUIRED)
    target_link_libraries(${stem} PRIVATE ccert::controller CGAL::CGAL gmpxx gmp
                          benchmark::benchmark)
  else()
    target_link_libraries(${stem} PRIVATE ${ccert_libraries} benchmark::benchmark)
  endif()
  target_compile_definitions(${stem} PRIVATE CCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
