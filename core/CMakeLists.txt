add_library(quadtune_core
  atomic_file.cc
  controller_structure.cc
  controllers/controller_kind.cc
  file_checks.cc
  gains.cc
  mixer.cc
  nearest_name.cc
  text_fields.cc
  trajectory.cc
  trajectory_generators.cc
  trajectory_spec.cc
  vehicle.cc
  waypoint_text.cc
)
# Installed headers keep their folder: #include "core/gains.h" from include/quadtune.
target_include_directories(quadtune_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${QUADTUNE_INSTALL_INCLUDEDIR}>)
target_link_libraries(quadtune_core PUBLIC Eigen3::Eigen fmt::fmt
                                           $<BUILD_INTERFACE:quadtune_build_flags>)
# The headers use C++20 (std::span, designated initialisers).
target_compile_features(quadtune_core PUBLIC cxx_std_20)
# What the installed headers' types are made of, so what a user's code must compile with for its
# view of them to be the library's (an ABI, not a choice): Eigen's members without static
# alignment, as the library lays them out. The instruction level is not imposed (no type of the
# interface depends on it: sim/rollout.h), but the machine must run it, which
# cmake/quadtuneConfig.cmake.in checks. Nor are the floating-point flags that give the command's
# bits: a user's code links quadtune::deterministic for them.
target_compile_definitions(quadtune_core INTERFACE $<INSTALL_INTERFACE:EIGEN_DONT_VECTORIZE>)
add_library(quadtune_deterministic INTERFACE)
target_compile_options(quadtune_deterministic INTERFACE ${QUADTUNE_DETERMINISM_FLAGS})

# The revision the binary was built from, written at every build (cmake/write_build_info.cmake).
set(build_info_source ${PROJECT_BINARY_DIR}/revision/build_info.cc)
add_custom_target(quadtune_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${build_info_source}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/write_build_info.cmake
  BYPRODUCTS ${build_info_source}
  COMMENT "Stamping the git revision"
  VERBATIM)
add_library(quadtune_build_info STATIC ${build_info_source})
add_dependencies(quadtune_build_info quadtune_revision)
target_include_directories(quadtune_build_info PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                      $<INSTALL_INTERFACE:${QUADTUNE_INSTALL_INCLUDEDIR}>)
target_link_libraries(quadtune_build_info PRIVATE $<BUILD_INTERFACE:quadtune_build_flags>)
