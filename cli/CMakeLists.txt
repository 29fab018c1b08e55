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
# The man page and the bash completion from the command's own help, after each link (installed
# by cmake/ccert_install.cmake).
add_custom_command(TARGET ccert POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share
                   COMMAND $<TARGET_FILE:ccert> man > ${PROJECT_BINARY_DIR}/share/ccert.1
                   COMMAND $<TARGET_FILE:ccert> completion bash > ${PROJECT_BINARY_DIR}/share/ccert.bash
                   COMMENT "ccert man, ccert completion bash")
