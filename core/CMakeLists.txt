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
target_link_libraries(quadtune_core PUBLIC Eigen3::Eigen fmt::fmt)
# Code built against the installed headers instantiates the simulator's templates itself: with the
# library's floating-point flags it computes the same bits, and Eigen's settings must match the
# library's for their types to agree (the build sets these for every target already).
target_compile_definitions(quadtune_core INTERFACE $<INSTALL_INTERFACE:EIGEN_DONT_VECTORIZE>)
target_compile_options(quadtune_core INTERFACE $<INSTALL_INTERFACE:${QUADTUNE_DETERMINISM_FLAGS}>)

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
target_include_directories(quadtune_build_info PUBLIC ${PROJECT_SOURCE_DIR})
