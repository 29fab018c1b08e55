# ccert::analyzer — the analyses, verdicts, recommendations, and the `ccert` command line.
# CLI11 is used in main.cc only (it costs ~7 s per including file).
find_package(CLI11 REQUIRED)

file(GLOB analyzer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
list(REMOVE_ITEM analyzer_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
ccert_add_library(analyzer
  SOURCES ${analyzer_sources}
  PUBLIC_DEPS ccert::constraints)

if(NOT TARGET ccert_analyzer OR NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
  return()
endif()
add_executable(ccert main.cc)
target_link_libraries(ccert PRIVATE ccert::analyzer CLI11::CLI11)
set_target_properties(ccert PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
