"""examples/tune_and_compare.py runs with a tiny budget: it exits 0, writes a PNG and a comparison
whose flights are the module's own flights of the published and the tuned set on the tune's
scenario."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import quadtune

EXAMPLE = os.path.join(os.environ["QUADTUNE_SOURCE_DIR"], "examples", "tune_and_compare.py")


class Example(unittest.TestCase):
    def test_tunes_plots_and_compares(self):
        with tempfile.TemporaryDirectory(prefix="quadtune-example-") as out:
            result = subprocess.run(
                [sys.executable, EXAMPLE, "--budget", "40", "--threads", "2", "--out", out],
                capture_output=True, text=True, check=False)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertIn("best cost", result.stdout)
            # The tune's costs are over its training plants, the table the nominal plant's.
            self.assertIn("on the 12 training plant(s)", result.stdout)
            self.assertIn("the nominal plant (scenario.ini):", result.stdout)
            self.assertIn("rms_position_error_m", result.stdout)
            with open(os.path.join(out, "tracking.png"), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            with open(os.path.join(out, "comparison.json")) as f:
                flights = json.load(f)
            scenario = os.path.join(out, "scenario.ini")
            self.assertEqual(flights["published"],
                             quadtune.simulate(config=scenario, gains="published"))
            best = quadtune.read_gains(os.path.join(out, "best_gains.ini"))
            self.assertEqual(flights["tuned"], quadtune.simulate(config=scenario, gains=best))


if __name__ == "__main__":
    unittest.main()
