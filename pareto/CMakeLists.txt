# Trade-off fronts on pagmo2: its multi-objective algorithms over our rollouts, its non-dominated
# sorting and hypervolume. A library of its own (quadtune::pareto), so that only what uses fronts
# links pagmo2.
add_library(quadtune_pareto
  front.cc
  gain_front.cc
  gain_objectives.cc
  gain_search.cc
  moo_search.cc
)
target_link_libraries(quadtune_pareto PUBLIC quadtune_tuner Pagmo::pagmo)
