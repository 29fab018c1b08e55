# ccert::controller — the reference online controller (DESIGN.md §4): QP solver, ASB1/ASB2,
# the online step and the simulator. May depend on ccert::constraints and ccert::model; its
# only third-party library is Eigen, the linear-algebra vocabulary of the public headers.
find_package(Eigen3 REQUIRED NO_MODULE)
file(GLOB controller_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
ccert_add_library(controller
  SOURCES ${controller_sources}
  PUBLIC_DEPS Eigen3::Eigen ccert::constraints ccert::model)
