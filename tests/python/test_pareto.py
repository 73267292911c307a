"""quadtune.Pareto against pareto: the search through the library evaluates what `quadtune pareto`
writes to all.csv and keeps the front it writes to front.csv, with the hypervolume history of its
summary.json, bit for bit, on one thread or two, for NSGA-II and for MOEA/D; the observer sees
each generation and stops the search by returning False or raising, as Ctrl-C does; a second run()
while one runs raises RuntimeError, never a hang; a bad option raises ValueError with the CLI's
message."""
import csv
import json
import os
import signal
import struct
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np

import quadtune

BINARY = os.environ["QUADTUNE_BINARY"]

# Two training plants of the design plant on a 2 s flight; 8 individuals for 20 evaluations of
# 160 rollouts (the initial population and 9 generations).
COMMON = dict(plant="design", waypoints="0,0,0,0; 2,0,0.5,1", hold=0.5, scenarios=2,
              population=8, budget=160, validation_plants=0)
RUNS = {"nsga2": dict(COMMON, algo="nsga2"),  # The four default objectives, a batch a generation.
        "moead": dict(COMMON, algo="moead", objectives="tracking,chattering", seed=3),
        # Five objectives: no hypervolume by generation.
        "nspso": dict(COMMON, algo="nspso",
                      objectives="tracking,heading,chattering,saturation,worst-tracking"),
        "weighted-cmaes": dict(COMMON, algo="weighted-cmaes", objectives="tracking,saturation")}


def bits(values):
    return [struct.pack("<d", float(v)) for v in np.ravel(values)]


def pareto_binary(options, out=None):
    words = [BINARY, "pareto"] + quadtune.arguments(**options)
    if out is not None:
        words += [f"--out={out}", "--plot=false"]
    return subprocess.run(words, capture_output=True, text=True)


def read_table(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


class ParetoTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scratch = tempfile.TemporaryDirectory(prefix="quadtune-pareto-test-")
        cls.files = {}
        for name, options in RUNS.items():
            folder = os.path.join(cls.scratch.name, name)
            done = pareto_binary(options, folder)
            assert done.returncode == 0, done.stderr
            with open(os.path.join(folder, "summary.json")) as f:
                summary = json.load(f)
            cls.files[name] = dict(front=read_table(os.path.join(folder, "front.csv")),
                                   all=read_table(os.path.join(folder, "all.csv")),
                                   summary=summary)

    @classmethod
    def tearDownClass(cls):
        cls.scratch.cleanup()

    def assertRowsAre(self, table, rows, pareto):
        """`table` (a result's "front" or "all") holds the CSV's rows, bit for bit."""
        self.assertEqual(len(table["index"]), len(rows))
        self.assertEqual(list(table["index"]), [int(r["index"]) for r in rows])
        self.assertEqual(list(table["generation"]), [int(r["generation"]) for r in rows])
        self.assertEqual(table["feasibility"], [r["feasibility"] for r in rows])
        self.assertEqual(list(table["feasible"]), [r["feasibility"] == "feasible" for r in rows])
        for key in ("failed_flights", "violating_flights"):
            self.assertEqual(list(table[key]), [int(r[key]) for r in rows])
        fitness = [[float(r["fitness_" + o]) for o in pareto.objectives] for r in rows]
        values = [[float(r[c]) for c in pareto.objective_columns] for r in rows]
        gains = [[float(r["gain_" + n]) for n in pareto.names] for r in rows]
        self.assertEqual(bits(table["fitness"]), bits(fitness))
        self.assertEqual(bits(table["objectives"]), bits(values))
        self.assertEqual(bits(table["gains"]), bits(gains))
        self.assertEqual(table["gains"].shape, (len(rows), len(pareto.names)))

    def test_finds_what_pareto_writes_on_one_thread_or_two(self):
        for name, options in RUNS.items():
            files = self.files[name]
            summary = files["summary"]
            for threads in (1, 2):
                with self.subTest(algo=name, threads=threads):
                    pareto = quadtune.Pareto(threads=threads, **options)
                    self.assertEqual(pareto.threads, threads)
                    result = pareto.run()
                    self.assertFalse(result["stopped_early"])
                    self.assertEqual(result["gain_names"], pareto.names)
                    self.assertEqual(result["objective_names"], pareto.objectives)
                    self.assertEqual(result["evaluations"], summary["evaluations"])
                    self.assertEqual(result["evaluations"], pareto.planned)
                    self.assertEqual(pareto.generations, summary["generations_planned"])
                    self.assertEqual(result["rollouts"], summary["rollouts"])
                    self.assertEqual(result["generations"], summary["generations"])
                    self.assertRowsAre(result["front"], files["front"], pareto)
                    self.assertRowsAre(result["all"], files["all"], pareto)
                    self.assertEqual(result["hypervolume"], summary["hypervolume"]["value"])
                    history = result["history"]
                    self.assertEqual(list(history["generation"]),
                                     list(range(result["generations"] + 1)))
                    if len(pareto.objectives) <= 4:
                        self.assertEqual([[r, h] for r, h in zip(history["rollouts"],
                                                                 history["hypervolume"])],
                                         summary["hypervolume"]["by_generation"])
                    else:
                        self.assertNotIn("by_generation", summary["hypervolume"])
                        self.assertTrue(np.isnan(history["hypervolume"]).all())
                    self.assertEqual(history["front_size"][-1], len(files["front"]))

    def test_an_observer_that_stops_after_the_first_generation_stops_it_there(self):
        options = RUNS["nsga2"]
        pareto = quadtune.Pareto(**options)
        seen = []

        def observer(generations, evaluations, hypervolume, front_size):
            seen.append((generations, evaluations, hypervolume, front_size))
            return generations < 1

        result = pareto.run(observer)
        self.assertTrue(result["stopped_early"])
        self.assertEqual(result["generations"], 1)
        population = options["population"]
        self.assertEqual(result["evaluations"], 2 * population)
        self.assertEqual([s[:2] for s in seen], [(0, population), (1, 2 * population)])
        by_generation = self.files["nsga2"]["summary"]["hypervolume"]["by_generation"]
        self.assertEqual([s[2] for s in seen], [h for _, h in by_generation[:2]])
        self.assertEqual([s[3] for s in seen], list(result["history"]["front_size"]))
        # What it flew before the stop is the start of pareto's all.csv.
        self.assertRowsAre(result["all"], self.files["nsga2"]["all"][:2 * population], pareto)
        # None and True go on: the whole run.
        self.assertFalse(pareto.run(lambda *progress: None)["stopped_early"])
        self.assertFalse(pareto.run(lambda *progress: True)["stopped_early"])

    def test_an_exception_from_the_observer_stops_the_search_and_is_raised(self):
        pareto = quadtune.Pareto(**RUNS["moead"])
        seen = []

        def observer(*progress):
            seen.append(progress)
            raise KeyError("enough")

        with self.assertRaises(KeyError):
            pareto.run(observer)
        self.assertEqual(len(seen), 1)  # Raised after the initial population; no generation ran.
        self.assertEqual(pareto.run()["evaluations"], pareto.planned)  # Free again.

    def test_ctrl_c_stops_the_search_between_generations_and_is_raised(self):
        pareto = quadtune.Pareto(**dict(RUNS["nsga2"], budget=400000))
        seen = []
        timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
        start = time.monotonic()
        timer.start()
        try:
            with self.assertRaises(KeyboardInterrupt):
                pareto.run(lambda generations, *rest: seen.append(generations))
        finally:
            timer.cancel()
        self.assertLess(time.monotonic() - start, 30.0)
        self.assertLess(seen[-1], pareto.generations)

    def test_run_while_it_runs_raises_from_its_observer_or_another_thread(self):
        pareto = quadtune.Pareto(**RUNS["nsga2"])
        errors = []

        def observer(*progress):
            try:
                pareto.run()
            except RuntimeError as e:
                errors.append(str(e))
            return False

        pareto.run(observer)
        self.assertEqual(len(errors), 1)
        self.assertIn("already running on this Pareto", errors[0])

        started, proceed = threading.Event(), threading.Event()

        def waiting(*progress):
            started.set()
            proceed.wait(30.0)
            return False

        runner = threading.Thread(target=pareto.run, args=(waiting,))
        runner.start()
        try:
            self.assertTrue(started.wait(30.0))
            with self.assertRaisesRegex(RuntimeError, "already running on this Pareto"):
                pareto.run()
        finally:
            proceed.set()
            runner.join(30.0)
        self.assertFalse(runner.is_alive())

    def test_a_bad_option_raises_value_error_with_the_clis_message(self):
        for option, value, words in (("population", 6, "option 'population' = 6: must be a "
                                      "multiple of 4"),
                                     ("objectives", "tracking,banana", "option 'objectives'"),
                                     ("hv_reference", "1,2,3", "option 'hv-reference'"),
                                     ("budget", 8, "option 'budget' = 8"),
                                     ("frobnicate", 1, "'frobnicate'")):
            with self.subTest(option=option):
                options = dict(RUNS["nsga2"], **{option: value})
                with self.assertRaises(ValueError) as caught:
                    quadtune.Pareto(**options)
                message = str(caught.exception)
                self.assertIn(words, message)
                cli = pareto_binary(options)
                self.assertEqual(cli.returncode, 2)
                self.assertIn(message, cli.stderr)

    def test_options_that_keep_a_run_on_disk_or_mark_sets_are_refused(self):
        for option, value in (("out", "x"), ("resume", "x"), ("plot", False),
                              ("mark", "public_95_6")):
            with self.subTest(option=option):
                with self.assertRaises(ValueError) as caught:
                    quadtune.Pareto(**dict(RUNS["nsga2"], **{option: value}))
                self.assertIn(f"option '{option}'", str(caught.exception))
                self.assertIn("a Pareto takes", str(caught.exception))


if __name__ == "__main__":
    unittest.main()
