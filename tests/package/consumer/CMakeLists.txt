# A project outside ccert's tree that uses the installed package, as a user's would:
# find_package(ccert), link ccert::analyzer and ccert::reports, analyse a case.
cmake_minimum_required(VERSION 3.22)
project(ccert_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ccert 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE ccert::analyzer ccert::reports)
message(STATUS "ccert ${ccert_VERSION}, command ${ccert_EXECUTABLE}")
