# Warnings and sanitizers through one interface target that every ccert target links.
add_library(ccert_options INTERFACE)
add_library(ccert::options ALIAS ccert_options)
target_compile_options(ccert_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
                       -Woverloaded-virtual -Wnull-dereference)
if(CCERT_WERROR)
  target_compile_options(ccert_options INTERFACE -Werror)
endif()
# The fuzzers always run under ASan + UBSan: CCERT_BUILD_FUZZERS implies CCERT_SANITIZE.
if(CCERT_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CCERT_BUILD_FUZZERS needs clang (libFuzzer): set CMAKE_CXX_COMPILER=clang++")
endif()
if(CCERT_SANITIZE OR CCERT_BUILD_FUZZERS)
  target_compile_options(ccert_options INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(ccert_options INTERFACE -fsanitize=address,undefined)
endif()

# ccert_add_library(NAME folder SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# Builds ccert_<folder> with alias ccert::<folder>.
function(ccert_add_library folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_SOURCES)
    return()  # a folder without sources yet has no library
  endif()
  add_library(ccert_${folder} ${ARG_SOURCES})
  add_library(ccert::${folder} ALIAS ccert_${folder})
  # Every include starts at the repository root (#include "model/robot_model.h"); installed,
  # at include/ccert. The warnings and sanitizer flags reach ccert's own targets only.
  target_include_directories(ccert_${folder} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ccert>)
  target_link_libraries(ccert_${folder} PUBLIC $<BUILD_INTERFACE:ccert_options> ${ARG_PUBLIC_DEPS}
                        PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(ccert_${folder} PROPERTIES EXPORT_NAME ${folder})
  # Coverage feedback for the fuzzers from every library they reach; the tests and the
  # `ccert` binary link the same instrumented libraries (ASan's runtime provides the hooks).
  if(CCERT_BUILD_FUZZERS)
    target_compile_options(ccert_${folder} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()
