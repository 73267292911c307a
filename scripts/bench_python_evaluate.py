#!/usr/bin/env python3
"""Times quadtune.Problem.evaluate on one batch, for `quadtune bench` (apps/quadtune/bench_python.h).

usage: /usr/bin/python3 bench_python_evaluate.py MODULE_DIR CANDIDATES REPETITIONS THREADS

Imports the package quadtune from MODULE_DIR, builds Problem(scenarios=8, threads=THREADS) (the
default tune's problem on eight training scenarios), and evaluates CANDIDATES rows (row i: the
start gains times 1 + 0.01 i) REPETITIONS times. Each call is timed twice: from Python, and
inside it the time tune's Evaluator took (Problem.last_evaluator_seconds), so that the ratio of
the two is the binding's overhead on that very call, whatever else the machine does meanwhile.
Prints the median call (ms), the median Evaluator time (ms), the median ratio and the batch's
cost sum (so the caller can check it flew what its own Evaluator flies). Exit status 3 when the
package cannot be imported (its one line says why).
"""
import statistics
import sys
import time

if len(sys.argv) != 5 or sys.argv[1] in ("-h", "--help"):
    print(__doc__)
    sys.exit(0 if len(sys.argv) == 2 else 2)
module_dir, candidates, repetitions, threads = sys.argv[1], *map(int, sys.argv[2:])
sys.path.insert(0, module_dir)
try:
    import numpy as np
    import quadtune
except ImportError as e:
    print(f"{e.name} cannot be imported from {module_dir}")
    sys.exit(3)

problem = quadtune.Problem(scenarios=8, threads=threads)
rows = np.array([[g * (1.0 + 0.01 * i) for g in problem.start] for i in range(candidates)])
costs = problem.evaluate(rows)  # Once untimed: the first call warms the caches.
calls, inner = [], []
for _ in range(repetitions):
    start = time.perf_counter()
    problem.evaluate(rows)
    calls.append(time.perf_counter() - start)
    inner.append(problem.last_evaluator_seconds)
ratios = [c / i for c, i in zip(calls, inner)]
total = 0.0
for cost in costs:  # In order, as the caller adds them.
    total += float(cost)
print(f"{1000 * statistics.median(calls)!r} {1000 * statistics.median(inner)!r} "
      f"{statistics.median(ratios)!r} {total!r}")
