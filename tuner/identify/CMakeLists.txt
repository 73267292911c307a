# System identification of the rigid-body plant from a recorded flight (Ceres).
add_library(quadtune_identify
  flight_record.cc
  identification.cc
  marginal_information.cc
)
target_link_libraries(quadtune_identify
  PUBLIC quadtune_sim Eigen3::Eigen fmt::fmt
  PRIVATE Ceres::ceres
)
