# quadtune::session: a run's folder and what keeps it whole: the lock that keeps a second run
# out, the stop signal that ends a run between batches, checkpoints and resume, used by tune and
# pareto alike.
add_library(quadtune_session
  run_folder.cc
  run_lock.cc
  run_session.cc
  stop_signal.cc
)
target_link_libraries(quadtune_session PUBLIC quadtune_io quadtune_build_info)
