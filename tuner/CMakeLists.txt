add_library(quadtune_tuner
  batch_flights.cc
  cmaes.cc
  cost.cc
  evaluator.cc
  flight_runner.cc
  lockstep.cc
  nlopt_optimizer.cc
  optbench.cc
  optimizer.cc
  optimizer_factory.cc
  polish.cc
  random_search.cc
  scenario_set.cc
  search_space.cc
  test_functions.cc
  tune.cc
)
# core/random.h (in cmaes.h and random_search.h) includes Boost.Random headers.
target_link_libraries(quadtune_tuner
  PUBLIC quadtune_core quadtune_sim Eigen3::Eigen fmt::fmt Boost::headers
  PRIVATE NLopt::nlopt Ceres::ceres OpenMP::OpenMP_CXX Threads::Threads
)

add_subdirectory(identify)
