# quadtune::sweep: grids of flights (plants, gains, trajectories, disturbances) flown in
# parallel into one table, and a tune's held-out validation, which is such a sweep.
add_library(quadtune_sweep
  sweep_grid.cc
  sweep_table.cc
  tune_validation.cc
)
target_link_libraries(quadtune_sweep PUBLIC quadtune_io OpenMP::OpenMP_CXX)
