# ccert::analyzer — the analyses behind one seam (analysis.h, the list in analyses.cc),
# verdict combination, recommendations, certificates.

file(GLOB analyzer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
find_package(Threads REQUIRED)
ccert_add_library(analyzer
  SOURCES ${analyzer_sources}
  PUBLIC_DEPS ccert::reachability ccert::controller
  PRIVATE_DEPS Threads::Threads)
# The version every report names (analyzer/check.h CcertVersion).
target_compile_definitions(ccert_analyzer PRIVATE CCERT_VERSION="${PROJECT_VERSION}")
