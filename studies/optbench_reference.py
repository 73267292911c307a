#!/usr/bin/env python3
"""Evaluations-to-target of an independent CMA-ES on quadtune optbench's problems.

The reference is CyberAgent's `cmaes` library (Debian's python3-cmaes, installed by
scripts/setup.sh), run in optbench's setup (tuner/optbench.h): the box [-5, 5]^n, a start
uniform in [-4, 4]^n, sigma0 = 2, target 1e-10, a budget of 10^4 n evaluations, and IPOP restarts
(population doubled, mean uniform in the box) whenever the library's own termination test ends a
run. A run's figure is the 1-based index of its first evaluation at or below the target; the
median ranks failures above every success, as optbench's does. Only the setup is shared with
quadtune: the seeds, and so the starts, are the library's and numpy's own.

usage: /usr/bin/python3 studies/optbench_reference.py FUNCTION [--dim 10] [--seeds 11]
"""
import argparse
import json
import math

import numpy as np
from cmaes import CMA


def make_function(name, n):
    weights = 1e6 ** (np.arange(n) / (n - 1)) if n > 1 else np.ones(1)
    functions = {
        "sphere": lambda x: float(np.sum(x * x)),
        "ellipsoid": lambda x: float(np.sum(weights * x * x)),
        "rosenbrock": lambda x: float(np.sum(100 * (x[1:] - x[:-1] ** 2) ** 2 + (1 - x[:-1]) ** 2)),
        "rastrigin": lambda x: float(10 * n + np.sum(x * x - 10 * np.cos(2 * np.pi * x))),
    }
    return functions[name]


def evaluations_to_target(f, n, seed, target, budget):
    """The 1-based index of the first evaluation with f <= target, or None within the budget."""
    rng = np.random.default_rng(seed)
    bounds = np.array([[-5.0, 5.0]] * n)
    mean = rng.uniform(-4.0, 4.0, n)
    population = 4 + int(3 * math.log(n))
    evaluations = 0
    while evaluations < budget:
        es = CMA(mean=mean, sigma=2.0, bounds=bounds, population_size=population,
                 seed=int(rng.integers(1 << 31)))
        while not es.should_stop():
            told = []
            for _ in range(es.population_size):
                x = es.ask()
                value = f(x)
                evaluations += 1
                if value <= target:
                    return evaluations
                if evaluations >= budget:
                    return None
                told.append((x, value))
            es.tell(told)
        population *= 2
        mean = rng.uniform(-5.0, 5.0, n)
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("function", choices=["sphere", "ellipsoid", "rosenbrock", "rastrigin"])
    parser.add_argument("--dim", type=int, default=10)
    parser.add_argument("--seeds", type=int, default=11)
    parser.add_argument("--target", type=float, default=1e-10)
    args = parser.parse_args()
    budget = 10000 * args.dim
    f = make_function(args.function, args.dim)
    runs = [evaluations_to_target(f, args.dim, seed, args.target, budget)
            for seed in range(args.seeds)]
    successes = sorted(r for r in runs if r is not None)
    ranked = successes + [math.inf] * (len(runs) - len(successes))
    middle = ranked[len(ranked) // 2] if len(ranked) % 2 else \
        0.5 * (ranked[len(ranked) // 2 - 1] + ranked[len(ranked) // 2])
    print(json.dumps({
        "function": args.function, "dimension": args.dim, "seeds": args.seeds, "budget": budget,
        "median_evaluations": middle if math.isfinite(middle) else None,
        "min_evaluations": successes[0] if successes else None,
        "max_evaluations": successes[-1] if successes else None,
        "success_rate": len(successes) / len(runs), "runs": runs}))


if __name__ == "__main__":
    main()
