# `cmake --install`: the `ccert` command, the libraries with their public headers (not
# internal/) and a CMake package (find_package(ccert) with ccert:: targets), the bundled cases,
# the report schema; and `cpack -G DEB`, a Debian package whose dependencies dpkg-shlibdeps
# derives from the binary. Tested by tests/package/ (scripts/package-test.sh).
include(CMakePackageConfigHelpers)

set(ccert_exported_folders model constraints reachability controller analyzer reports)
foreach(folder ${ccert_exported_folders})
  install(TARGETS ccert_${folder} EXPORT ccertTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ccert/${folder} COMPONENT development
          FILES_MATCHING PATTERN "*.h" PATTERN "internal" EXCLUDE)
endforeach()
install(TARGETS ccert RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
# The man page and the bash completion (generated after each link of ccert, cli/CMakeLists.txt).
install(FILES ${PROJECT_BINARY_DIR}/share/ccert.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1
        COMPONENT runtime)
install(FILES ${PROJECT_BINARY_DIR}/share/ccert.bash
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME ccert
        COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ccert/cases
        COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/reports/report.schema.json ${PROJECT_SOURCE_DIR}/reports/README.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/ccert/reports COMPONENT runtime)

set(ccert_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/ccert)
install(EXPORT ccertTargets NAMESPACE ccert:: FILE ccertTargets.cmake
        DESTINATION ${ccert_cmake_dir} COMPONENT development)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ccertConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/ccertConfig.cmake
                              INSTALL_DESTINATION ${ccert_cmake_dir}
                              PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ccertConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ccertConfig.cmake ${PROJECT_BINARY_DIR}/ccertConfigVersion.cmake
        DESTINATION ${ccert_cmake_dir} COMPONENT development)

set(CPACK_PACKAGE_NAME ccert)
set(CPACK_PACKAGE_VENDOR "ccert developers")
set(CPACK_PACKAGE_CONTACT "ccert developers <ccert@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "certifies that a reactive robot controller's constraint set is safe by construction")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The Depends line from the shared libraries the binary links (libfcl, liburdfdom, …).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# One package with everything (command, cases, headers, static libraries, CMake package).
set(CPACK_DEB_COMPONENT_INSTALL OFF)
include(CPack)
