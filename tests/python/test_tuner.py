"""quadtune.Tuner against tune: the search through the library finds the gains `quadtune tune`
writes and evaluates what tune's history records, bit for bit, on one thread or two; the observer
sees the progress and stops the search by returning False or raising, as Ctrl-C does; a second
run() from the observer raises RuntimeError, never a hang, while the rest of the package works
there."""
import csv
import os
import signal
import struct
import tempfile
import threading
import time
import unittest

import numpy as np

import quadtune

# The default tune's problem on two training scenarios of a 2 s flight (as test_problem's).
OPTIONS = dict(waypoints="0,0,0,0; 2,0,0.5,1", hold=0.5, scenarios=2, budget=360)


def bits(values):
    return [struct.pack("<d", float(v)) for v in np.ravel(values)]


class TunerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scratch = tempfile.TemporaryDirectory(prefix="quadtune-tuner-test-")
        folder = os.path.join(cls.scratch.name, "tune")
        quadtune.tune(out=folder, validation_plants=2, plot=False, **OPTIONS)
        cls.best = quadtune.read_gains(os.path.join(folder, "best_gains.ini"))
        with open(os.path.join(folder, "history.csv")) as f:
            rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
        names = quadtune.gain_names()
        cls.gains = np.array([[float(r["gain_" + n]) for n in names] for r in rows])
        cls.costs = np.array([float(r["cost"]) for r in rows])

    @classmethod
    def tearDownClass(cls):
        cls.scratch.cleanup()

    def test_finds_what_tune_finds_on_one_thread_or_two(self):
        for threads in (1, 2):
            tuner = quadtune.Tuner(threads=threads, **OPTIONS)
            self.assertEqual(tuner.threads, threads)
            result = tuner.run()
            self.assertFalse(result["stopped_early"])
            self.assertEqual(result["evaluations"], len(self.costs))
            self.assertEqual(bits(result["history"]["cost"]), bits(self.costs))
            self.assertEqual(bits(result["history"]["gains"]), bits(self.gains))
            names = quadtune.gain_names()
            self.assertEqual(bits([result["best_gains"][n] for n in names]),
                             bits([self.best[n] for n in names]))
            self.assertEqual(result["best_cost"], self.costs.min())
            terms = result["best_terms"]
            self.assertAlmostEqual(sum(terms.values()), result["best_cost"], delta=1e-12)
            self.assertIn("budget", result["search"])
        # A second run of the same Tuner flies the same search.
        self.assertEqual(bits(tuner.run()["history"]["cost"]), bits(self.costs))

    def test_the_observer_sees_the_progress_and_stops_the_search(self):
        tuner = quadtune.Tuner(**OPTIONS)
        seen = []

        def observer(evaluations, planned, best_cost):
            seen.append((evaluations, planned, best_cost))
            return len(seen) < 3

        result = tuner.run(observer)
        self.assertTrue(result["stopped_early"])
        self.assertEqual(len(seen), 3)
        self.assertEqual(seen[0][1], tuner.planned)
        self.assertEqual([s[0] for s in seen], sorted(s[0] for s in seen))
        self.assertLess(result["evaluations"], len(self.costs))
        # What it flew before the stop is the start of tune's history.
        n = result["evaluations"]
        self.assertEqual(bits(result["history"]["cost"]), bits(self.costs[:n]))
        self.assertEqual(seen[-1][2], self.costs[:seen[-1][0]].min())

    def test_an_exception_from_the_observer_stops_the_search_and_is_raised(self):
        tuner = quadtune.Tuner(**OPTIONS)

        def observer(evaluations, planned, best_cost):
            raise KeyError("enough")

        with self.assertRaises(KeyError):
            tuner.run(observer)
        self.assertEqual(len(tuner.run()["history"]["cost"]), len(self.costs))  # Free again.

    def test_ctrl_c_stops_the_search_between_batches_and_is_raised(self):
        tuner = quadtune.Tuner(**dict(OPTIONS, budget=400000))
        seen = []
        timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
        start = time.monotonic()
        timer.start()
        try:
            with self.assertRaises(KeyboardInterrupt):
                tuner.run(lambda evaluations, planned, best: seen.append(evaluations))
        finally:
            timer.cancel()
        self.assertLess(time.monotonic() - start, 30.0)
        self.assertLess(seen[-1], tuner.planned)

    def test_run_from_its_own_observer_raises_and_the_package_works_there(self):
        tuner = quadtune.Tuner(**OPTIONS)
        problem = quadtune.Problem(**OPTIONS)
        errors, flown = [], []

        def observer(evaluations, planned, best_cost):
            flown.append(quadtune.fly(waypoints=OPTIONS["waypoints"])["status"])
            flown.append(problem.evaluate(problem.start)[0])
            try:
                tuner.run()
            except RuntimeError as e:
                errors.append(str(e))
            return False

        tuner.run(observer)
        self.assertEqual(len(errors), 1)
        self.assertIn("already running on this Tuner", errors[0])
        self.assertEqual(flown[0], "ok")

    def test_options_that_keep_a_run_on_disk_are_refused(self):
        for bad_option, words in ((dict(out="x"), "option 'out' chooses how a tune runs"),
                                  (dict(plot=False), "option 'plot'"),
                                  (dict(budget="many"), "budget")):
            with self.assertRaises(ValueError) as caught:
                quadtune.Tuner(**dict(OPTIONS, **bad_option))
            self.assertIn(words, str(caught.exception))


if __name__ == "__main__":
    unittest.main()
