add_library(quadtune_core
  atomic_file.cc
  gains.cc
  mixer.cc
  trajectory.cc
  vehicle.cc
)
target_include_directories(quadtune_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadtune_core PUBLIC Eigen3::Eigen fmt::fmt)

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
