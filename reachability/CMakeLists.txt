# ccert::reachability — intervals and boxes, branch-and-bound, BMC / k-induction, samplers,
# LP emptiness, witness search. Depends on ccert::constraints; CGAL, NLopt and Ceres stay
# private to this folder (added here by the code that uses them).
file(GLOB reachability_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
ccert_add_library(reachability
  SOURCES ${reachability_sources}
  PUBLIC_DEPS ccert::constraints)
