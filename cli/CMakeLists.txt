# ccert::cli and the `ccert` executable: one file per subcommand, the only folder that wires
# analyzer/ and reports/ together. CLI11 only in main.cc (~7 s per including file).
find_package(CLI11 REQUIRED)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
ccert_add_library(cli
  SOURCES ${cli_sources}
  PUBLIC_DEPS ccert::reports ccert::analyzer ccert::controller)

add_executable(ccert main.cc)
target_link_libraries(ccert PRIVATE ccert::cli CLI11::CLI11)
set_target_properties(ccert PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
