# ccert::reports — JSON (canonical) and, rendered from it, Markdown, HTML, JUnit, CSV. Depends on
# ccert::analyzer; nlohmann-json stays private to this folder.
find_package(nlohmann_json REQUIRED)

file(GLOB reports_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
ccert_add_library(reports
  SOURCES ${reports_sources}
  PUBLIC_DEPS ccert::analyzer
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
