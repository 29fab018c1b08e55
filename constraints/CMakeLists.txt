# ccert::constraints — case-file loader, expression DSL, e-state schema, constraint
# library (prelude) and lowering to rows. Depends on ccert::model; yaml-cpp is private.
find_package(yaml-cpp REQUIRED)

file(GLOB constraints_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
ccert_add_library(constraints
  SOURCES ${constraints_sources}
  PUBLIC_DEPS ccert::model
  PRIVATE_DEPS yaml-cpp)
