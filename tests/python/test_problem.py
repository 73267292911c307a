"""quadtune.Problem against tune: the rows tune's history records cost what it records, bit for
bit, on one thread or two; bad input is a ValueError naming it; a second thread's call while one
runs is a RuntimeError, never a hang, as is a command called from a command's progress callable
(where Problem.evaluate works); and Debian's python3-cmaes drives the simulator through
Problem.evaluate to gains that fly better than the start."""
import csv
import os
import struct
import tempfile
import threading
import time
import unittest

import numpy as np

import quadtune

# The default tune's problem on two training scenarios of a 2 s flight: a tune of a few hundred
# evaluations takes seconds.
OPTIONS = dict(waypoints="0,0,0,0; 2,0,0.5,1", hold=0.5, scenarios=2)


def bits(values):
    return [struct.pack("<d", float(v)) for v in values]


def history_rows(path):
    """The rows of a tune's history.csv, by column."""
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def history(path):
    """The gains (file order) and cost of each evaluation in a tune's history.csv."""
    rows = history_rows(path)
    names = quadtune.gain_names()
    return (np.array([[float(r["gain_" + n]) for n in names] for r in rows]),
            np.array([float(r["cost"]) for r in rows]))


class ProblemTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scratch = tempfile.TemporaryDirectory(prefix="quadtune-problem-test-")
        cls.folder = os.path.join(cls.scratch.name, "tune")
        quadtune.tune(out=cls.folder, budget=360, validation_plants=2, plot=False, **OPTIONS)
        cls.gains, cls.costs = history(os.path.join(cls.folder, "history.csv"))

    @classmethod
    def tearDownClass(cls):
        cls.scratch.cleanup()

    def test_rows_cost_what_the_tunes_history_records_on_one_thread_or_two(self):
        self.assertGreater(len(self.costs), 20)
        for threads in (1, 2):
            problem = quadtune.Problem(threads=threads, **OPTIONS)
            self.assertEqual(problem.threads, threads)
            self.assertEqual(bits(problem.evaluate(self.gains)), bits(self.costs))
        # Row by row, in another order: the same costs (common random numbers).
        order = np.arange(len(self.costs))[::-1]
        again = np.concatenate([problem.evaluate(self.gains[i]) for i in order[:5]])
        self.assertEqual(bits(again), bits(self.costs[order[:5]]))

    def test_details_hold_the_cost_its_terms_and_the_metrics(self):
        problem = quadtune.Problem(**OPTIONS)
        details = problem.evaluate(self.gains[:3], details=True)
        self.assertEqual(bits(details["cost"]), bits(self.costs[:3]))
        terms = sum(details[k] for k in ("cost_tracking", "cost_heading", "cost_saturation",
                                         "cost_chattering", "cost_constraint", "cost_failure",
                                         "cost_nominal_saturation_excess"))
        np.testing.assert_allclose(terms, details["cost"], rtol=1e-12)
        # One schema: every column of the details is history.csv's column of that name, bit for
        # bit, and none of history's evaluation columns is missing.
        rows = history_rows(os.path.join(self.folder, "history.csv"))[:3]
        evaluation_columns = [c for c in rows[0] if c != "index" and not c.startswith("gain_")]
        self.assertEqual(sorted(details), sorted(evaluation_columns))
        for column in details:
            self.assertEqual(bits(details[column]), bits([r[column] for r in rows]), column)
        self.assertTrue(np.all(details["rms_position_error_m"] > 0))
        self.assertEqual(problem.names, quadtune.gain_names())
        self.assertEqual(problem.scenarios, 2)
        self.assertEqual(len(problem.tracking_scales), 2)
        self.assertTrue(all(lo < s < hi for lo, s, hi in
                            zip(problem.lower, problem.start, problem.upper)))
        self.assertEqual(problem.evaluations, 3)
        # The Evaluator's own time of that call: some of the call's, never more.
        start = time.perf_counter()
        problem.evaluate(self.gains[:3])
        call = time.perf_counter() - start
        self.assertTrue(0.0 < problem.last_evaluator_seconds <= call)

    def test_bad_input_is_a_value_error_naming_it(self):
        problem = quadtune.Problem(**OPTIONS)
        for x, words in ((np.ones((2, 13)), "must be n x 14"), (np.ones(3), "(3)"),
                         (np.ones((1, 2, 14)), "n x 14")):
            with self.assertRaises(ValueError) as caught:
                problem.evaluate(x)
            self.assertIn(words, str(caught.exception))
        bad = np.array([problem.start, problem.start])
        bad[1, quadtune.gain_names().index("b2")] = -1.0
        with self.assertRaises(ValueError) as caught:
            problem.evaluate(bad)
        self.assertIn("row 1", str(caught.exception))
        bad[1, 0] = np.nan
        with self.assertRaises(ValueError):
            problem.evaluate(bad)
        for bad_option, words in ((dict(out="x"), "option 'out' chooses how a tune runs"),
                                  (dict(resume="x"), "option 'resume'"),
                                  (dict(budget="many"), "budget"), (dict(scenarios=0), "scenarios")):
            with self.assertRaises(ValueError) as caught:
                quadtune.Problem(**dict(OPTIONS, **bad_option))
            self.assertIn(words, str(caught.exception))

    def test_a_second_threads_call_raises_while_one_runs(self):
        problem = quadtune.Problem(**OPTIONS)
        rows = np.repeat(np.array([problem.start]), 400, axis=0)
        errors, started, done = [], threading.Event(), threading.Event()

        def long_call():
            started.set()
            while True:  # Until it holds the Problem itself, the main thread's calls may.
                try:
                    problem.evaluate(rows)
                    break
                except RuntimeError:
                    continue
            done.set()

        worker = threading.Thread(target=long_call)
        worker.start()
        started.wait()
        # Until the worker holds the Problem (its call takes about a second), these calls pass.
        while not done.is_set():
            try:
                problem.evaluate(rows[:1])
            except RuntimeError as e:
                errors.append(str(e))
                break
        worker.join()
        self.assertTrue(errors, "the second call never met the first one running")
        self.assertIn("already running on this Problem", errors[0])
        # The Problem is free again.
        self.assertEqual(len(problem.evaluate(rows[:2])), 2)

    def test_a_command_from_a_progress_callable_raises_and_evaluate_works_there(self):
        problem = quadtune.Problem(**OPTIONS)
        costs = []

        def progress(done, total, best):
            costs.append(problem.evaluate(problem.start)[0])
            quadtune.simulate(waypoints=OPTIONS["waypoints"])

        with self.assertRaises(RuntimeError) as caught:
            quadtune.tune(out=os.path.join(self.scratch.name, "nested"), budget=40, plot=False,
                          progress=progress, **OPTIONS)
        self.assertIn("called from inside a running command's progress callable",
                      str(caught.exception))
        self.assertEqual(len(costs), 1)
        quadtune.simulate(waypoints=OPTIONS["waypoints"])  # Nothing is left held.

    def test_cmaes_from_python_tunes_through_evaluate(self):
        # CyberAgent's cmaes (Debian's python3-cmaes) in tune's search space: the log of each
        # gain, within tune's bounds, from the start. It is not tune's CMA-ES (tuner/cmaes.h,
        # its own sampling stream and restarts), so the two do not share bits; what they share is
        # the objective, bit for bit, and so the optimum they look for.
        import cmaes

        problem = quadtune.Problem(**OPTIONS)
        lower, upper = np.log(problem.lower), np.log(problem.upper)
        start = np.log(problem.start)
        optimizer = cmaes.CMA(mean=start, sigma=0.3, bounds=np.stack([lower, upper], axis=1),
                              seed=1, population_size=12)
        best = (problem.evaluate(np.exp(start))[0], problem.start)
        start_cost = best[0]
        for _ in range(15):
            xs = np.array([optimizer.ask() for _ in range(optimizer.population_size)])
            costs = problem.evaluate(np.exp(xs))
            optimizer.tell(list(zip(xs, costs)))
            i = int(np.argmin(costs))
            if costs[i] < best[0]:
                best = (costs[i], np.exp(xs[i]))
        self.assertLess(best[0], 0.8 * start_cost)
        # Its best, flown again, costs what it cost.
        self.assertEqual(bits(problem.evaluate(best[1])), bits([best[0]]))
        # tune's own CMA-ES on the same budget (180 evaluations) lands in the same region.
        tuned = self.costs.min()
        self.assertLess(best[0], 3 * tuned)
        self.assertLess(tuned, 3 * best[0])


if __name__ == "__main__":
    unittest.main()
