# ccert::analyzer — the analyses, verdicts, recommendations, and the `ccert` command line.

file(GLOB analyzer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
list(REMOVE_ITEM analyzer_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
find_package(Threads REQUIRED)
ccert_add_library(analyzer
  SOURCES ${analyzer_sources}
  PUBLIC_DEPS ccert::reachability
  PRIVATE_DEPS Threads::Threads)

# The `ccert` executable (analyzer/main.cc) is defined in the root CMakeLists.txt, after
# reports/, because it composes every library.
