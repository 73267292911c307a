"""The laws of --controller from Python: controller= and each law's own gains as options, gains
dicts and files that name their law, and the same flights, tables, tunes and errors as the
binary's, bit for bit."""
import json
import os
import unittest

import quadtune
from test_module import SHORT, SHORT_CLI, Scratch, cli, same_bits

LAWS = ["seed", "sigmoid", "super-twisting", "smooth"]


class Simulate(Scratch):
    def test_every_law_with_a_gain_of_its_own_equals_the_cli(self):
        for law, gain in [("seed", None), ("sigmoid", "pf2"), ("super-twisting", "beta3"),
                          ("smooth", "eps1")]:
            own = {} if gain is None else {gain: 0.25}
            words = [] if gain is None else [f"--{gain}", "0.25"]
            expected = json.loads(
                cli("simulate", "--controller", law, *words, *SHORT_CLI, "--json").stdout)
            got = quadtune.simulate(controller=law, **own, **SHORT)
            self.assertTrue(same_bits(got, expected), law)
            self.assertEqual(got["gains"], dict(quadtune.default_gains(law), **own))
            self.assertEqual(got["gains"].get("controller", "seed"), law)
            self.assertEqual(got["status"], "ok", law)

    def test_a_gains_dict_or_file_of_a_law_flies_that_law(self):
        gains = dict(quadtune.default_gains("super-twisting"), alpha2=6.0, kd=1.5)
        path = self.path("st.ini")
        quadtune.write_gains(path, gains)
        expected = json.loads(cli("simulate", "--controller", "super-twisting", "--gains", path,
                                  *SHORT_CLI, "--json").stdout)
        from_dict = quadtune.simulate(gains=gains, **SHORT)
        from_file = quadtune.simulate(gains=path, controller="super-twisting", **SHORT)
        self.assertEqual(from_dict["gains"], expected["gains"])
        self.assertEqual(from_dict["rms_position_error_m"], expected["rms_position_error_m"])
        self.assertTrue(same_bits(from_file, expected))
        # The law's own gain reaches the flight.
        default = quadtune.simulate(controller="super-twisting", **SHORT)
        self.assertNotEqual(from_dict["chattering"], default["chattering"])
        # The same controller= beside the dict is no conflict.
        again = quadtune.simulate(gains=gains, controller="super-twisting", **SHORT)
        self.assertEqual(again["rms_position_error_m"], from_dict["rms_position_error_m"])


class Gains(Scratch):
    def test_laws_and_their_gains(self):
        laws = quadtune.controllers()
        self.assertEqual(list(laws), LAWS)
        self.assertEqual(laws["seed"], {})
        self.assertEqual(list(laws["super-twisting"]),
                         ["alpha1", "alpha2", "alpha3", "alpha4", "beta1", "beta2", "beta3",
                          "beta4"])
        self.assertEqual(len(laws["sigmoid"]), 18)
        for law, own in laws.items():
            self.assertEqual(quadtune.gain_names(law), quadtune.gain_names() + list(own))
            defaults = quadtune.default_gains(law)
            for name, spec in own.items():
                self.assertEqual(defaults[name], spec["default"], name)
                self.assertLessEqual(spec["lower"], spec["upper"], name)
                self.assertIn(spec["law"], (1, 2, 3, 4), name)
                if spec["log_scaled"]:
                    self.assertGreater(spec["lower"], 0.0, name)
        self.assertTrue(laws["smooth"]["eps1"]["log_scaled"])
        self.assertFalse(laws["sigmoid"]["pl1"]["log_scaled"])  # An offset.

    def test_write_then_read_round_trips_every_law_bit_for_bit(self):
        for law in LAWS:
            gains = quadtune.default_gains(law)
            for i, name in enumerate(quadtune.gain_names(law)[quadtune.gain_names().__len__():]):
                gains[name] = (i + 1) / 3.0 * (-1.0 if name.startswith("p") else 1.0)
            path = self.path(f"{law}.ini")
            quadtune.write_gains(path, gains, comments=[f"a {law} set"])
            back = quadtune.read_gains(path)
            self.assertTrue(same_bits(back, gains), law)
            self.assertEqual(back.get("controller", "seed"), law)
            with open(path) as f:
                text = f.read()
            self.assertEqual("controller = " in text, law != "seed", law)
            # The binary flies what the module wrote, with its law, and refuses it for another.
            other = "smooth" if law != "smooth" else "seed"
            refused = cli("simulate", "--gains", path, "--controller", other, check=False)
            self.assertEqual(refused.returncode, 2, law)
            self.assertIn(f"is for the {law} controller", refused.stderr)

    def test_bad_gains_are_value_errors_naming_the_laws(self):
        smooth = quadtune.default_gains("smooth")
        for gains, piece in [
            ({k: v for k, v in smooth.items() if k != "eps4"},
             "the gains lack eps4: give all 18 of the smooth controller"),
            (dict(quadtune.default_gains(), alpha1=1.0),
             "alpha1 is a gain of the super-twisting controller, not of the seed controller; "
             "the seed controller has no gains beyond the 14"),
            (dict(smooth, tl1=0.1),
             "tl1 is a gain of the sigmoid controller, not of the smooth controller; the smooth "
             "controller's own gains are eps1, eps2, eps3, eps4"),
            (dict(smooth, controller="pid"), "controller 'pid' is not one of seed, sigmoid, "
                                             "super-twisting, smooth"),
            (dict(smooth, eps2=-1.0), "gain eps2 = -1 of the smooth controller"),
            (dict(smooth, epsilon=1.0), "unknown gain 'epsilon'"),
        ]:
            with self.assertRaises(ValueError) as raised:
                quadtune.write_gains(self.path("bad.ini"), gains)
            self.assertIn(piece, str(raised.exception))
        self.assertFalse(os.path.exists(self.path("bad.ini")))

    def test_flight_errors_name_both_laws(self):
        with self.assertRaises(ValueError) as raised:
            quadtune.simulate(gains=quadtune.default_gains("sigmoid"), controller="smooth")
        self.assertIn("the gains are for the sigmoid controller, not for the smooth controller",
                      str(raised.exception))
        with self.assertRaises(ValueError) as raised:
            quadtune.simulate(gains={k: v for k, v in quadtune.default_gains("sigmoid").items()
                                     if k != "tf3"})
        self.assertIn("lack tf3", str(raised.exception))
        # An option of another law: the CLI's message.
        with self.assertRaises(ValueError) as raised:
            quadtune.simulate(controller="seed", alpha1=1.0)
        result = cli("simulate", "--controller", "seed", "--alpha1", "1", check=False)
        self.assertEqual(result.returncode, 2)
        self.assertEqual(result.stderr.splitlines()[-1],
                         f"quadtune simulate: error: {raised.exception}")
        self.assertIn("alpha1 is a gain of the super-twisting controller", str(raised.exception))


class SweepAndTune(Scratch):
    def test_a_sweep_over_a_laws_own_gain_equals_the_cli(self):
        cli_csv = self.path("cli.csv")
        cli("sweep", "--controller", "smooth", "--vary", "eps2+eps3=0.05,1", *SHORT_CLI,
            "--out", cli_csv)
        rows = quadtune.sweep(controller="smooth", vary=["eps2+eps3=0.05,1"], **SHORT)
        self.assertEqual(rows, quadtune.read_sweep(cli_csv))
        self.assertEqual([row["eps2+eps3"] for row in rows], [0.05, 1.0])
        self.assertEqual([row["gain_eps3"] for row in rows], [0.05, 1.0])
        self.assertEqual([row["gain_eps1"] for row in rows], [0.3, 0.3])
        with self.assertRaises(ValueError) as raised:
            quadtune.sweep(vary=["eps1=0.1"], **SHORT)
        self.assertIn("eps1 is a gain of the smooth controller, not of the seed controller",
                      str(raised.exception))

    def test_a_tune_of_a_law_returns_and_writes_its_gains(self):
        out = self.path("tune")
        summary = quadtune.tune(controller="super-twisting", budget=24, seed=2, threads=1,
                                scenarios=1, validation_plants=1, out=out, **SHORT)
        best = summary["best_gains"]
        self.assertEqual(best["controller"], "super-twisting")
        # The law's gains, then the structure the default preset tuned it with.
        names = ["controller"] + quadtune.gain_names("super-twisting")
        self.assertEqual(list(best)[:len(names)], names)
        self.assertEqual(best["allocation"], "desaturate")
        self.assertIs(best["thrust-priority"], True)
        self.assertTrue(same_bits(quadtune.read_gains(os.path.join(out, "best_gains.ini")), best))
        # The tuned set flies again from its dict as from its file.
        flown = quadtune.simulate(gains=best, **SHORT)
        again = json.loads(cli("simulate", "--controller", "super-twisting", "--gains",
                               os.path.join(out, "best_gains.ini"), *SHORT_CLI, "--json").stdout)
        self.assertEqual(flown["rms_position_error_m"], again["rms_position_error_m"])


if __name__ == "__main__":
    unittest.main()
