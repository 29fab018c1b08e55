# ccert::reachability — intervals and boxes, branch-and-bound, BMC / k-induction, samplers,
# LP emptiness, witness search. Depends on ccert::constraints; CGAL, NLopt and Ceres stay
# private to this folder (added here by the code that uses them).
file(GLOB reachability_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
# CGAL's exact LP: internal/exact_lp.cc is the only file that includes CGAL. It is compiled
# on its own (an object library) so that the -frounding-math CGAL adds to what links it stays
# on that file and off the interval and branch-and-bound code of the rest of the folder.
list(FILTER reachability_sources EXCLUDE REGEX "/internal/exact_lp\\.cc$")
find_package(CGAL REQUIRED)
add_library(ccert_reachability_exact_lp OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/internal/exact_lp.cc)
target_link_libraries(ccert_reachability_exact_lp PRIVATE ccert::options ccert::constraints
                      CGAL::CGAL gmpxx gmp)
# NLopt (the coupled margin search, coupled_optimise.cc): Debian ships two configs named
# NLoptConfig.cmake (nlopt and nlopt_cxx); either provides the C API used here.
find_package(NLopt CONFIG REQUIRED)
if(TARGET NLopt::nlopt_cxx)
  set(ccert_nlopt NLopt::nlopt_cxx)
else()
  set(ccert_nlopt NLopt::nlopt)
endif()
set(ccert_nlopt ${ccert_nlopt} PARENT_SCOPE)  # for the installed package's config
# The exact LP's objects go into the library itself (not a link dependency, so that the
# installed package has no target of its own for them); CGAL is header-only here and needs
# GMP and MPFR at link time.
ccert_add_library(reachability
  SOURCES ${reachability_sources} $<TARGET_OBJECTS:ccert_reachability_exact_lp>
  PUBLIC_DEPS ccert::constraints
  PRIVATE_DEPS gmpxx gmp mpfr ${ccert_nlopt})
