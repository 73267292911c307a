add_library(quadtune_sim
  disturbances.cc
  plant_params.cc
  rollout.cc
  trace.cc
  trace_csv.cc
)
target_link_libraries(quadtune_sim PUBLIC quadtune_core Boost::headers)
