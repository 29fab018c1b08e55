# ccert::model — robot (URDF via urdfdom, or inline chain), kinematics (Eigen),
# geometry and distances (FCL; meshes via assimp). Bottom of the dependency order.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)

file(GLOB model_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cc)
ccert_add_library(model
  SOURCES ${model_sources}
  # Eigen is the linear-algebra vocabulary of every public header (poses, Jacobians):
  # the one third-party library allowed there.
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS urdfdom::urdfdom_model fcl assimp::assimp PkgConfig::TINYXML)
