# The optimiser layer's tests (tuner/), one executable per unit.
quadtune_test(cmaes_test quadtune_tuner)
quadtune_test(nlopt_optimizer_test quadtune_tuner)
quadtune_test(lockstep_test quadtune_tuner)
quadtune_test(random_search_test quadtune_tuner)
quadtune_test(optbench_test quadtune_tuner)
