# ccert::reachability — intervals and boxes, branch-and-bound, BMC / k-induction, samplers,
# LP emptiness, witness search. Depends on ccert::constraints; CGAL, NLopt and Ceres stay
# private to this folder (added here by the code that uses them).
file(GLOB reachability_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
# CGAL's exact LP (internal/exact_lp.cc, the only file that includes CGAL) with GMP; CGAL
# adds -frounding-math, which stays inside this library because the link is private.
find_package(CGAL REQUIRED)
ccert_add_library(reachability
  SOURCES ${reachability_sources}
  PUBLIC_DEPS ccert::constraints
  PRIVATE_DEPS CGAL::CGAL gmpxx gmp)
