"""quadtune export: every format parses back to the same 14 doubles, bit for bit, and bad input
is a usage error naming the option.

YAML and the Python constants are read by this interpreter (PyYAML reads YAML 1.1 as rosparam
does: a number without a '.' is an int, and with an exponent but no '.' a string), JSON by its
json module, and the C++ header is compiled into a program that prints each field in hex.
"""
import json
import math
import os
import struct
import subprocess
import tempfile
import unittest

import yaml

BINARY = os.environ["QUADTUNE_BINARY"]
CXX = os.environ["QUADTUNE_CXX"]
SOURCE_DIR = os.environ["QUADTUNE_SOURCE_DIR"]

NAMES = ["kp", "kd", "k1", "k2", "k3", "k4", "lambda1", "lambda2", "lambda3", "lambda4",
         "b1", "b2", "b3", "b4"]

# Values whose shortest forms need every rule of the literal: no '.', exponents of both signs,
# the smallest subnormal and normal numbers, the largest double, a signed zero, 17 digits.
AWKWARD = {
    "kp": "0.1", "kd": "0.3333333333333333", "k1": "5e-324", "k2": "1.7976931348623157e308",
    "k3": "123456789012345678", "k4": "-0", "lambda1": "2.2250738585072014e-308",
    "lambda2": "1e22", "lambda3": "9007199254740993", "lambda4": "100", "b1": "1e-300",
    "b2": "0.9", "b3": "3.141592653589793", "b4": "6.02214076e23",
}


def bits(value):
    return struct.pack("<d", value)


def run(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, check=False)


def compile_command(folder, name, source, standard="c++20"):
    program = os.path.join(folder, f"{name}.cc")
    with open(program, "w") as f:
        f.write(source)
    executable = os.path.join(folder, name)
    return [CXX, f"-std={standard}", "-Wall", "-Werror", "-I", SOURCE_DIR, "-I", folder, program,
            "-o", executable], executable


def compile_and_run(folder, name, source):
    """Builds `source` against the library's headers and an exported header in `folder`, runs
    it and returns the words it prints."""
    command, executable = compile_command(folder, name, source)
    subprocess.run(command, check=True)
    return subprocess.run([executable], capture_output=True, text=True, check=True).stdout.split()


class GainsFileExport(unittest.TestCase):
    """Exports of a gains file of the AWKWARD gains and the class's EXTRA_LINES, in a scratch
    folder of the test's own."""

    EXTRA_LINES = []

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)
        self.gains_file = os.path.join(self.dir.name, "gains.ini")
        with open(self.gains_file, "w") as f:
            f.writelines(f"{name} = {value}\n" for name, value in AWKWARD.items())
            f.writelines(self.EXTRA_LINES)

    def export(self, fmt, *extra):
        result = run("export", "--gains", self.gains_file, "--format", fmt, *extra)
        self.assertEqual(result.returncode, 0, result.stderr)
        return result.stdout

    def run_on_header(self, name, source, *export_options):
        """Exports the C++ header (with `export_options`), builds `source` after
        #include <cstdio> and the header, runs it and returns the words it prints."""
        self.export("cpp", *export_options, "--out", os.path.join(self.dir.name, "exported_gains.h"))
        return compile_and_run(self.dir.name, name,
                               '#include <cstdio>\n#include "exported_gains.h"\n' + source)


class ExportRoundTrip(GainsFileExport):
    def setUp(self):
        super().setUp()
        self.expected = {name: float(value) for name, value in AWKWARD.items()}

    def assert_same_bits(self, values):
        self.assertEqual(list(values), NAMES)  # All 14, in index order, nothing else.
        for name in NAMES:
            self.assertIsInstance(values[name], float, name)
            self.assertEqual(bits(values[name]), bits(self.expected[name]), name)

    def test_ros_yaml_is_one_node_with_the_14_gains(self):
        document = yaml.safe_load(self.export("ros-yaml"))
        self.assertEqual(list(document), ["smc_controller"])
        self.assert_same_bits(document["smc_controller"])
        named = yaml.safe_load(self.export("ros-yaml", "--name", "crazyflie_smc"))
        self.assertEqual(list(named), ["crazyflie_smc"])

    def test_python_constants(self):
        namespace = {}
        exec(compile(self.export("python"), "gains.py", "exec"), {}, namespace)
        self.assert_same_bits(namespace)

    def test_json(self):
        self.assert_same_bits(json.loads(self.export("json")))

    def test_cpp_header_compiles_to_the_same_bits(self):
        printed = self.run_on_header(
            "print_gains",
            "static_assert(kAwkward.kd > 0.0);  // A constant expression.\n"
            "int main() {\n"
            "  const quadtune::Gains& g = kAwkward;\n"
            '  std::printf("%a\\n%a\\n", g.kp, g.kd);\n'
            '  for (double v : g.k) std::printf("%a\\n", v);\n'
            '  for (double v : g.lambda) std::printf("%a\\n", v);\n'
            '  for (double v : g.b) std::printf("%a\\n", v);\n'
            "}\n", "--name", "kAwkward")
        self.assert_same_bits(dict(zip(NAMES, map(float.fromhex, printed))))

    def test_cpp_header_says_it_needs_cpp20(self):
        header = os.path.join(self.dir.name, "exported_gains.h")
        self.export("cpp", "--out", header)
        with open(header) as f:
            self.assertIn("C++20", f.read())
        command, _ = compile_command(self.dir.name, "cpp17", '#include "exported_gains.h"\n'
                                     "int main() {}\n", standard="c++17")
        result = subprocess.run(command, capture_output=True, text=True, check=False)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("this header needs C++20 (-std=c++20)", result.stderr)

    def test_ros_node_names_yaml_would_read_as_booleans_or_null_stay_names(self):
        for name in ["on", "no", "Yes", "y", "OFF", "null", "true"]:
            document = yaml.safe_load(self.export("ros-yaml", "--name", name))
            self.assertEqual(list(document), [name], name)
            self.assert_same_bits(document[name])

    def test_out_writes_the_same_text_as_stdout(self):
        path = os.path.join(self.dir.name, "gains.yaml")
        self.export("ros-yaml", "--out", path)
        with open(path) as f:
            self.assertEqual(f.read(), self.export("ros-yaml"))

    def test_public_sets_by_name(self):
        published = json.loads(run("export", "--format", "json").stdout)
        self.assertEqual(published["kp"], 40.0)
        self.assertEqual(published["b4"], 1.0)
        other = json.loads(run("export", "--gains", "public_95_6", "--format", "json").stdout)
        self.assertEqual(other["kp"], 95.0)
        self.assertTrue(math.isclose(other["b1"], 0.9))


class ExportOtherLaw(GainsFileExport):
    """A gains file of another law comes out with its law and its own gains, in every format."""

    EXTRA = {"alpha1": 0.25, "alpha2": 1.5, "alpha3": 1.5, "alpha4": 0.125,
             "beta1": 0.75, "beta2": 0.5, "beta3": 0.5, "beta4": 0.3333333333333333}
    EXTRA_LINES = ["controller = super-twisting\n",
                   *(f"{name} = {value!r}\n" for name, value in EXTRA.items())]

    def assert_law(self, values):
        self.assertEqual(list(values), ["controller", *NAMES, *self.EXTRA])
        self.assertEqual(values["controller"], "super-twisting")
        for name, value in self.EXTRA.items():
            self.assertEqual(bits(values[name]), bits(value), name)
        self.assertEqual(bits(values["kd"]), bits(float(AWKWARD["kd"])))

    def test_every_text_format_names_the_law(self):
        self.assert_law(yaml.safe_load(self.export("ros-yaml"))["smc_controller"])
        namespace = {}
        exec(compile(self.export("python"), "gains.py", "exec"), {}, namespace)
        self.assert_law(namespace)
        self.assert_law(json.loads(self.export("json")))

    def test_cpp_header_holds_the_law(self):
        printed = self.run_on_header(
            "print_law",
            "static_assert(kExportedGains.controller ==\n"
            "              quadtune::ControllerKind::kSuperTwisting);\n"
            "int main() {\n"
            '  for (int i = 0; i < 8; ++i) std::printf("%a\\n", kExportedGains.extra[i]);\n'
            "}\n")
        for (name, value), text in zip(self.EXTRA.items(), printed):
            self.assertEqual(bits(float.fromhex(text)), bits(value), name)


class ExportStructure(GainsFileExport):
    """A set with a controller structure of its own carries every field of ControllerStructure in
    every format, and reads back to the same values; the seed's structure adds nothing."""

    FIELDS = ["max_tilt_deg", "thrust_priority", "max_thrust_fraction", "horizontal_margin",
              "allocation", "yaw_margin", "yaw_margin_ramp_deg", "drag_feedforward_per_s",
              "measured_heading"]
    # The gains file's keys and what ControllerStructure holds for them (angles in degrees, as
    # the file has them).
    KEYS = {"tilt-limit": "40", "thrust-priority": "true", "thrust-budget": "0.875",
            "horizontal-margin": "0.125", "allocation": "desaturate", "yaw-margin": "0.15",
            "yaw-margin-ramp": "45", "drag-feedforward": "27.125", "heading": "measured"}
    EXPECTED = {"max_tilt_deg": 40.0, "thrust_priority": True, "max_thrust_fraction": 0.875,
                "horizontal_margin": 0.125, "allocation": "desaturate", "yaw_margin": 0.15,
                "yaw_margin_ramp_deg": 45.0, "drag_feedforward_per_s": 27.125,
                "measured_heading": True}

    EXTRA_LINES = [f"{key} = {value}\n" for key, value in KEYS.items()]

    def assert_structure(self, structure):
        self.assertEqual(list(structure), self.FIELDS)
        for name, value in self.EXPECTED.items():
            self.assertIs(type(structure[name]), type(value), name)
            if isinstance(value, float):
                self.assertEqual(bits(structure[name]), bits(value), name)
            else:
                self.assertEqual(structure[name], value, name)

    def assert_gains(self, values):
        for name in NAMES:
            self.assertEqual(bits(values[name]), bits(float(AWKWARD[name])), name)

    def test_every_text_format_reads_back_to_the_structure(self):
        node = yaml.safe_load(self.export("ros-yaml"))["smc_controller"]
        self.assertEqual(list(node), [*NAMES, "structure"])
        self.assert_gains(node)
        self.assert_structure(node["structure"])
        namespace = {}
        exec(compile(self.export("python"), "gains.py", "exec"), {}, namespace)
        self.assertEqual(list(namespace), [*NAMES, *self.FIELDS])
        self.assert_gains(namespace)
        self.assert_structure({name: namespace[name] for name in self.FIELDS})
        document = json.loads(self.export("json"))
        self.assertEqual(list(document), [*NAMES, "structure"])
        self.assert_gains(document)
        self.assert_structure(document["structure"])

    def test_cpp_header_holds_the_structure(self):
        printed = self.run_on_header(
            "print_structure",
            "static_assert(kExportedGains.structure.allocation ==\n"
            "              quadtune::AllocationMode::kDesaturate);\n"
            "int main() {\n"
            "  const quadtune::ControllerStructure& s = kExportedGains.structure;\n"
            '  std::printf("%a %d %a %a %d %a %a %a %a\\n", s.max_tilt_deg, s.thrust_priority,\n'
            "              s.max_thrust_fraction, s.yaw_margin, s.measured_heading, kExportedGains.kd,\n"
            "              s.horizontal_margin, s.yaw_margin_ramp_deg, s.drag_feedforward_per_s);\n"
            "}\n")
        e = self.EXPECTED
        self.assertEqual([printed[1], printed[4]], ["1", "1"])  # thrust_priority, measured_heading.
        for text, value in zip(printed[0:1] + printed[2:4] + printed[5:],
                               [e["max_tilt_deg"], e["max_thrust_fraction"], e["yaw_margin"],
                                float(AWKWARD["kd"]), e["horizontal_margin"],
                                e["yaw_margin_ramp_deg"], e["drag_feedforward_per_s"]]):
            self.assertEqual(bits(float.fromhex(text)), bits(value), text)

    def test_the_seed_structure_adds_nothing(self):
        seed = os.path.join(self.dir.name, "seed.ini")
        with open(seed, "w") as f:
            f.writelines(f"{name} = {value}\n" for name, value in AWKWARD.items())
        with open(self.gains_file, "w") as f:
            f.writelines(f"{name} = {value}\n" for name, value in AWKWARD.items())
            f.write("tilt-limit = 90\nallocation = clamp\n")  # The seed's values, written out.
        for fmt in ["ros-yaml", "python", "json", "cpp"]:
            # Past the first line, the comment that names the gains file.
            self.assertEqual(self.export(fmt).split("\n", 1)[1],
                             run("export", "--gains", seed, "--format", fmt).stdout.split("\n", 1)[1],
                             fmt)


class ExportErrors(unittest.TestCase):
    """Exit 2 and one line that names the option and what is allowed."""

    def expect_usage_error(self, args, *pieces):
        result = run("export", *args)
        self.assertEqual(result.returncode, 2, args)
        self.assertEqual(result.stdout, "")
        self.assertEqual(result.stderr.count("\n"), 1, result.stderr)
        self.assertTrue(result.stderr.startswith("quadtune export: error: "), result.stderr)
        for piece in pieces:
            self.assertIn(piece, result.stderr)

    def test_bad_input(self):
        with tempfile.TemporaryDirectory() as scratch:
            partial = os.path.join(scratch, "partial.ini")
            with open(partial, "w") as f:
                f.write("kp = 1\n")
            self.expect_usage_error([], "option 'format' is required", "ros-yaml|python|json|cpp")
            self.expect_usage_error(["--format", "xml"], "option 'format' = 'xml'",
                                    "'ros-yaml', 'python', 'json' or 'cpp'")
            self.expect_usage_error(["--format", "json", "--gains", "nope"],
                                    "option 'gains' = 'nope'", "public set (published,",
                                    "does not exist")
            self.expect_usage_error(["--format", "json", "--gains", partial],
                                    "option 'gains'", "lacks kd")
            self.expect_usage_error(["--format", "cpp", "--name", "1st"], "option 'name' = '1st'",
                                    "a letter, then letters, digits or '_'")
            self.expect_usage_error(["--format", "cpp", "--name", "int"],
                                    "option 'name' = 'int': a C++ keyword")
            self.expect_usage_error(["--format", "cpp", "--name", "and"],
                                    "option 'name' = 'and': a C++ keyword")
            self.expect_usage_error(["--format", "cpp", "--name", "std"], "option 'name' = 'std'",
                                    "a namespace the header uses")
            self.expect_usage_error(["--format", "cpp", "--name", "my__gains"],
                                    "reserved to the C++ implementation")
            self.expect_usage_error(["--format", "json", "--name", "x"],
                                    "option 'name' with --format json", "ros-yaml", "cpp")
            self.expect_usage_error(["--format", "json", "--out", scratch], "option 'out'",
                                    "is a folder", "a file name in a writable folder")
            self.expect_usage_error(["--format", "json", "--out", scratch + "/no/such/x.json"],
                                    "option 'out'", "a file name in a writable folder")
            self.expect_usage_error(["--format", "json", "--formt", "cpp"],
                                    "unknown option 'formt'", "did you mean 'format'")


if __name__ == "__main__":
    unittest.main()
