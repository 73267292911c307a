"""The Python module against the quadtune binary: the same options give the same results, bit for
bit (simulate's JSON, its trace, sweep's table, tune's files), and the same errors, as ValueError
(usage) or RuntimeError (run time) with the CLI's message."""
import json
import os
import signal
import struct
import subprocess
import tempfile
import time
import unittest

import numpy as np

import quadtune

BINARY = os.environ["QUADTUNE_BINARY"]

# A 2 s flight keeps every test fast.
SHORT = {"waypoints": "0,0,0,0; 2,0,0.5,1", "hold": 0.5}
SHORT_CLI = ["--waypoints", SHORT["waypoints"], "--hold", "0.5"]
# A tune on one training plant with two held-out ones: a fraction of a second.
SHORT_TUNE = dict(SHORT, scenarios=1, validation_plants=2)


def cli(*args, check=True):
    result = subprocess.run([BINARY, *args], capture_output=True, text=True, check=False)
    if check and result.returncode != 0:
        raise AssertionError(f"quadtune {' '.join(args)}: exit {result.returncode}\n"
                             f"{result.stderr}")
    return result


def bits(value):
    return struct.pack("<d", value) if isinstance(value, float) else value


def same_bits(a, b):
    """Equal dicts whose floats have the same bits (so 0.0 and -0.0 differ, and NaN equals NaN)."""
    return a.keys() == b.keys() and all(bits(a[k]) == bits(b[k]) for k in a)


class Scratch(unittest.TestCase):
    def setUp(self):
        scratch = tempfile.TemporaryDirectory(prefix="quadtune-module-test-")
        self.addCleanup(scratch.cleanup)
        self.dir = scratch.name

    def path(self, name):
        return os.path.join(self.dir, name)

    def write(self, name, text):
        with open(self.path(name), "w") as f:
            f.write(text)
        return self.path(name)


class Simulate(Scratch):
    def assert_same_as_cli(self, cli_args, **options):
        expected = json.loads(cli("simulate", *cli_args, "--json").stdout)
        got = quadtune.simulate(**options)
        self.assertTrue(same_bits(got, expected), f"{got}\n!=\n{expected}")
        return got

    def test_defaults(self):
        result = self.assert_same_as_cli([])
        self.assertEqual(result["status"], "ok")
        self.assertEqual(result["plant"], "crazys")
        self.assertEqual(result["gains_source"], "published")

    def test_options_with_underscores_numbers_and_seeds(self):
        self.assert_same_as_cli(
            ["--plant", "design", "--kd", "5", "--noise-position", "0.001", "--seed", "7",
             "--mass-scale", "1.1"] + SHORT_CLI,
            plant="design", kd=5, noise_position=1e-3, seed=7, mass_scale=1.1, **SHORT)

    def test_a_float_passes_in_its_shortest_round_trip_form(self):
        kd = 1.0 / 3.0
        self.assert_same_as_cli(["--kd", repr(kd)] + SHORT_CLI, kd=kd, **SHORT)

    def test_a_failed_flight(self):
        result = self.assert_same_as_cli(["--plant", "design"], plant="design")
        self.assertEqual(result["status"], "diverged")
        self.assertGreater(result["failure_time_s"], 0.0)

    def test_config_file_and_gains_file(self):
        config = self.write("flight.ini", "plant = design\nkd = 4\nhold = 0.5\n"
                            "waypoints = 0,0,0,0; 2,0,0.5,1\n")
        gains = self.path("gains.ini")
        quadtune.write_gains(gains, dict(quadtune.gain_sets()["public_90_10"]))
        # The config file's plant holds: plant= is only passed when given.
        result = self.assert_same_as_cli(["--config", config, "--gains", gains],
                                         config=config, gains=gains)
        self.assertEqual(result["plant"], "design")

    def test_gains_as_a_dict(self):
        tuned = dict(quadtune.gain_sets()["published"], kd=5.0)
        result = self.assert_same_as_cli(["--plant", "design", "--kd", "5"] + SHORT_CLI,
                                         plant="design", gains=tuned, **SHORT)
        self.assertEqual(result["gains_source"], "published + options")

    def test_trace_as_arrays_equals_the_cli_trace(self):
        cli_trace = self.path("cli_trace.csv")
        cli("simulate", "--seed", "3", "--noise-rate", "0.01", "--trace", cli_trace, *SHORT_CLI)
        # Python's float() reads each number of the CLI's file, correctly rounded.
        with open(cli_trace) as f:
            lines = [line.strip().split(",") for line in f if not line.startswith("#")]
        header = lines[0]
        table = {name: np.array([float(row[c]) for row in lines[1:]])
                 for c, name in enumerate(header)}
        kept = self.path("module_trace.csv")
        result = quadtune.simulate(seed=3, noise_rate=0.01, trace=kept, **SHORT)
        trace = result.pop("trace")
        self.assertEqual(list(trace), header)
        for name in header:
            column = trace[name]
            self.assertEqual(column.dtype, np.float64)
            self.assertEqual(column.ndim, 1)
            self.assertTrue(np.array_equal(column.view(np.uint64), table[name].view(np.uint64)),
                            name)
        self.assertEqual(len(trace["time_s"]), 2500)  # A row per control step of 2.5 s at 1 kHz.
        # The kept file is the CLI's trace but for the command in its first line.
        with open(kept) as a, open(cli_trace) as b:
            self.assertEqual(a.read().splitlines()[1:], b.read().splitlines()[1:])
        self.assertNotIn("trace", quadtune.simulate(seed=3, noise_rate=0.01, **SHORT))


class Fly(Scratch):
    """fly() flies through the library, not the command line: the same dict as simulate, the same
    trace columns, bit for bit."""

    def test_the_same_object_as_simulate(self):
        for options in ({}, dict(plant="design"), dict(seed=3, noise_rate=0.01, kd=5, **SHORT),
                        dict(trajectory="circle:segment=1.5", hold=0.5, mass_scale=1.1)):
            expected = quadtune.simulate(**options)
            got = quadtune.fly(**options)
            self.assertTrue(same_bits(got, expected), f"{options}: {got}\n!=\n{expected}")

    def test_the_same_trace_as_simulate(self):
        expected = quadtune.simulate(seed=3, noise_rate=0.01, trace=True, **SHORT)["trace"]
        got = quadtune.fly(seed=3, noise_rate=0.01, trace=True, **SHORT)["trace"]
        self.assertEqual(list(got), list(expected))
        for name in expected:
            self.assertTrue(np.array_equal(got[name].view(np.uint64),
                                           expected[name].view(np.uint64)), name)

    def test_bad_options_are_value_errors(self):
        with self.assertRaises(ValueError) as caught:
            quadtune.fly(hold=-1)
        self.assertIn("option 'hold' = '-1'", str(caught.exception))
        with self.assertRaises(ValueError):
            quadtune.fly(trace_file="x")


class Errors(Scratch):
    def assert_cli_message(self, exception, cli_args):
        result = cli(*cli_args, check=False)
        self.assertIn(result.returncode, (1, 2))
        command = cli_args[0]
        kind = "error" if result.returncode == 2 else "failed"
        # The last line is the error; a line before it may say what was attempted.
        self.assertEqual(result.stderr.splitlines()[-1], f"quadtune {command}: {kind}: {exception}")
        return result.returncode

    def test_usage_errors_are_value_errors_with_the_cli_message(self):
        for options, cli_args in [
            ({"hold": -1}, ["simulate", "--hold", "-1"]),
            ({"kdd": 5}, ["simulate", "--kdd", "5"]),
            ({"plant": "moon"}, ["simulate", "--plant", "moon"]),
            ({"gains": "no-such-file.ini"}, ["simulate", "--gains", "no-such-file.ini"]),
            ({"max_tilt": 100}, ["simulate", "--max-tilt", "100"]),
        ]:
            with self.assertRaises(ValueError) as raised:
                quadtune.simulate(**options)
            self.assertEqual(self.assert_cli_message(raised.exception, cli_args), 2)
        with self.assertRaises(ValueError) as raised:
            quadtune.sweep(vary=["kdd=1:2:3"])
        self.assertIn("kdd", str(raised.exception))
        with self.assertRaises(ValueError):
            quadtune.tune(budget=0)

    def test_run_time_failures_are_runtime_errors_with_the_cli_message(self):
        out = self.path("run")
        quadtune.tune(budget=20, out=out, threads=1, **SHORT_TUNE)
        # A history that is not the one its config.ini describes cannot be resumed.
        with open(os.path.join(out, "history.csv")) as f:
            lines = f.read().splitlines()
        row = lines[-1].split(",")
        row[1] = "12345"
        with open(os.path.join(out, "history.csv"), "w") as f:
            f.write("\n".join(lines[:-1] + [",".join(row)]) + "\n")
        with open(os.path.join(out, "summary.json")) as f:
            summary = f.read()
        with open(os.path.join(out, "summary.json"), "w") as f:
            f.write(summary.replace('"status": "complete"', '"status": "interrupted"'))
        with self.assertRaises(RuntimeError) as raised:
            quadtune.tune(resume=out)
        self.assertEqual(self.assert_cli_message(raised.exception, ["tune", "--resume", out]), 1)


class Sweep(Scratch):
    def test_rows_and_table_equal_the_cli(self):
        args = ["--vary", "kd=0.5:4:3", "--vary", "plant=design,crazys", "--seed", "2"]
        cli_csv = self.path("cli.csv")
        cli("sweep", *args, *SHORT_CLI, "--out", cli_csv)
        module_csv = self.path("module.csv")
        rows = quadtune.sweep(vary=["kd=0.5:4:3", "plant=design,crazys"], seed=2, out=module_csv,
                              **SHORT)
        self.assertEqual(len(rows), 6)
        self.assertEqual(rows, quadtune.read_sweep(cli_csv))
        self.assertEqual(rows[0]["kd"], 0.5)
        self.assertEqual(rows[0]["plant"], "design")
        self.assertIsInstance(rows[0]["cost"], float)

        def data(path):  # Below the comment lines, which name the command as given.
            with open(path) as f:
                return [line for line in f if not line.startswith("#")]
        self.assertEqual(data(module_csv), data(cli_csv))

    def test_progress_and_an_exception_that_abandons_it(self):
        seen = []
        quadtune.sweep(vary=["kd=1:2:3"], progress=lambda *p: seen.append(p), **SHORT)
        self.assertEqual(seen[-1][:2], (3, 3))

        def stop(done, total, best):
            raise ZeroDivisionError("stop here")
        out = self.path("abandoned.csv")
        with self.assertRaises(ZeroDivisionError):
            quadtune.sweep(vary=["kd=1:2:3"], progress=stop, out=out, **SHORT)
        self.assertFalse(os.path.exists(out))


TUNE = dict(budget=60, seed=5, threads=2, **SHORT_TUNE)
TUNE_CLI = (["--budget", "60", "--seed", "5", "--threads", "2", "--scenarios", "1",
             "--validation-plants", "2"] + SHORT_CLI)
COMPLETE_FILES = ["history.csv", "best_gains.ini", "config.ini", "scenario.ini"]


def read(path):
    with open(path) as f:
        return f.read()


def summary_without_timing(folder):
    summary = json.loads(read(os.path.join(folder, "summary.json")))
    summary.pop("wall_time_s")
    summary.pop("threads")
    return summary


class Tune(Scratch):
    def assert_same_run(self, a, b):
        for name in COMPLETE_FILES:
            self.assertEqual(read(os.path.join(a, name)), read(os.path.join(b, name)), name)
        self.assertEqual(summary_without_timing(a), summary_without_timing(b))

    def test_files_and_summary_equal_the_cli(self):
        cli_out = self.path("cli")
        cli("tune", *TUNE_CLI, "--out", cli_out)
        progress = []
        summary = quadtune.tune(out=self.path("module"), progress=lambda *p: progress.append(p),
                                **TUNE)
        self.assert_same_run(self.path("module"), cli_out)
        self.assertEqual(summary["status"], "complete")
        self.assertEqual(summary["best_gains"], quadtune.read_gains(
            os.path.join(cli_out, "best_gains.ini")))
        done = [p[0] for p in progress]
        self.assertEqual(done, sorted(done))
        self.assertEqual(progress[-1][0], summary["evaluations"])
        self.assertEqual(progress[-1][1], 60)
        self.assertEqual(progress[-1][2], summary["best_cost"])

    def interrupted_then_resumed(self, stop):
        out = self.path("interrupted")
        with self.assertRaises(KeyboardInterrupt) as raised:
            quadtune.tune(out=out, progress=stop, **TUNE)
        summary = json.loads(read(os.path.join(out, "summary.json")))
        self.assertEqual(summary["status"], "interrupted")
        self.assertLess(summary["evaluations"], 60)
        for name in COMPLETE_FILES:  # Every file complete.
            self.assertTrue(os.path.exists(os.path.join(out, name)), name)
        resumed = quadtune.tune(resume=out)
        self.assertEqual(resumed["status"], "complete")
        quadtune.tune(out=self.path("whole"), **TUNE)
        self.assert_same_run(out, self.path("whole"))
        return raised.exception

    def test_keyboard_interrupt_from_the_callback_stops_and_resume_completes(self):
        def stop(done, total, best):
            if done >= 20:
                raise KeyboardInterrupt
        self.interrupted_then_resumed(stop)

    def test_sigint_stops_as_in_the_cli_and_python_gets_its_handler_back(self):
        def interrupt(done, total, best):
            if done >= 20:
                os.kill(os.getpid(), signal.SIGINT)
        exception = self.interrupted_then_resumed(interrupt)
        self.assertIn("stopped by SIGINT", str(exception))
        self.assertIn("every file complete", str(exception))
        # Python's own handler is back: a SIGINT now is a KeyboardInterrupt here.
        self.assertIs(signal.getsignal(signal.SIGINT), signal.default_int_handler)
        with self.assertRaises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1)  # Cut short by the handler's exception.


class Gains(Scratch):
    def test_named_sets(self):
        sets = quadtune.gain_sets()
        self.assertEqual(list(sets), ["published", "public_95_6", "public_100_5", "public_90_10"])
        for name, gains in sets.items():
            exported = json.loads(cli("export", "--gains", name, "--format", "json").stdout)
            self.assertTrue(same_bits(gains, exported), name)
        self.assertEqual(list(sets["published"]), quadtune.gain_names())

    def test_write_then_read_round_trips_bit_for_bit(self):
        awkward = dict(zip(quadtune.gain_names(),
                           [0.1, 1 / 3, 5e-324, 1.7976931348623157e308, 1e22, -0.0, 2.5e-308,
                            123456789.123456789, 7.0, 5.0, 1e-300, 0.9, np.pi, 6.02214076e23]))
        path = self.path("awkward.ini")
        quadtune.write_gains(path, awkward, comments=["written by the test"])
        self.assertTrue(same_bits(quadtune.read_gains(path), awkward))
        self.assertTrue(read(path).startswith("# written by the test\n"))
        # The CLI reads what the module wrote.
        exported = json.loads(cli("export", "--gains", path, "--format", "json").stdout)
        self.assertTrue(same_bits(exported, awkward))

    def test_bad_gains_are_value_errors(self):
        published = quadtune.gain_sets()["published"]
        for gains, piece in [
            ({k: v for k, v in published.items() if k != "kd"}, "lack kd"),
            (dict(published, kdd=1.0), "unknown gain 'kdd'"),
            (dict(published, b1=0.0), "b1"),
            (dict(published, kp=float("nan")), "kp"),
            (dict(published, kp="fast"), "gain kp = 'fast': must be a number"),
        ]:
            with self.assertRaises(ValueError) as raised:
                quadtune.write_gains(self.path("bad.ini"), gains)
            self.assertIn(piece, str(raised.exception))
        self.assertFalse(os.path.exists(self.path("bad.ini")))
        with self.assertRaises(ValueError) as raised:
            quadtune.read_gains(self.write("partial.ini", "kp = 1\n"))
        self.assertIn("lacks kd", str(raised.exception))


class AnyCommand(Scratch):
    def test_true_on_an_option_that_takes_a_value_is_an_error(self):
        # --out alone would take the next option for its value: a file named '--gains=...'.
        os.chdir(self.dir)
        self.addCleanup(os.chdir, os.path.dirname(os.path.abspath(__file__)))
        for options in [dict(out=True, gains="published"), dict(gains="published", out=True)]:
            with self.assertRaises(ValueError) as raised:
                quadtune.run("export", format="json", **options)
            self.assertIn("option 'out' needs a value", str(raised.exception))
        self.assertEqual(os.listdir(self.dir), [])

    def test_a_ctrl_c_after_identify_finished_keeps_its_result(self):
        trace, plant = self.path("flight.csv"), self.path("fitted.ini")
        cli("simulate", *SHORT_CLI, "--mass-scale", "1.05", "--trace", trace)

        # A timer 0.1 ms long, set again by its handler until the plant file is written; then the
        # handler raises KeyboardInterrupt, as Python's for a Ctrl-C in the fit's last moments
        # (after its last progress call: Python runs handlers only there and after the call).
        def handler(signum, frame):
            if not os.path.exists(plant):
                signal.setitimer(signal.ITIMER_REAL, 1e-4)
                return
            raise KeyboardInterrupt
        previous = signal.signal(signal.SIGALRM, handler)
        signal.siginterrupt(signal.SIGALRM, False)  # The command's system calls go on.
        self.addCleanup(signal.signal, signal.SIGALRM, previous)
        self.addCleanup(signal.setitimer, signal.ITIMER_REAL, 0)
        signal.setitimer(signal.ITIMER_REAL, 1e-4)
        with self.assertRaises(KeyboardInterrupt) as raised:
            quadtune.run("identify", trace=trace, fit="mass", stride=189, out=plant)
        self.assertIn("interrupted after it had finished", str(raised.exception))
        self.assertIn("\nmass ", raised.exception.output)  # The fit, kept.
        self.assertIn("plant file: " + plant, raised.exception.output)
        self.assertTrue(os.path.exists(plant))

    def test_run_returns_the_cli_stdout(self):
        self.assertEqual(quadtune.run("export", format="ros-yaml", gains="public_90_10"),
                         cli("export", "--format", "ros-yaml", "--gains", "public_90_10").stdout)
        with self.assertRaises(ValueError) as raised:
            quadtune.run("fly")
        self.assertIn("unknown command 'fly'", str(raised.exception))


class Arguments(unittest.TestCase):
    def test_words(self):
        self.assertEqual(
            quadtune.arguments(noise_position=0.1, polish=True, no_ties=False, vary=["a", "b"],
                               seed=3, gains=None),
            ["--noise-position=0.1", "--polish", "--no-ties=false", "--vary=a", "--vary=b",
             "--seed=3"])


if __name__ == "__main__":
    unittest.main()
