"""The Python module against the CLI it wraps (issue 20): the same code, the same numbers.

Run by ctest (tests/CMakeLists.txt) with PYTHONPATH at the built module and AGGFIT_BINARY,
AGGFIT_SOURCE_DIR in the environment; standard library, NumPy and h5py only.
"""
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

import aggfit

SOURCE = pathlib.Path(os.environ["AGGFIT_SOURCE_DIR"])
BINARY = os.environ["AGGFIT_BINARY"]
MEASURED = sorted(str(f) for f in (SOURCE / "data/measured/synthetic-silica-300").glob("*.txt"))
SMALL = {
    "aggregate": {"structure": "fcc", "particle_count": 60},
    "indentation": {"speed": "0.5 m/s", "max_displacement": "20 nm"},
    "bond": {"strength_factor": 10},
}


def cli(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, check=False)


class ConfigTest(unittest.TestCase):
    def test_a_dict_overrides_and_units(self):
        c = aggfit.Config(SMALL, overrides=["bond.stiffness_factor=2"])
        self.assertEqual(c["aggregate.particle_count"], 60)
        self.assertEqual(c["aggregate.structure"], "fcc")
        self.assertEqual(c["indentation.max_displacement"], 20e-9)
        self.assertEqual(c["bond.stiffness_factor"], 2.0)
        c["indentation.speed"] = "25 cm/s"
        self.assertAlmostEqual(c["indentation.speed"], 0.25, places=15)
        c["bond.strength_factor"] = 50
        self.assertEqual(c["bond.strength_factor"], 50.0)
        self.assertIn("strength_factor: 50", c.to_yaml())

    def test_bad_keys_and_values_are_config_errors_naming_the_key(self):
        c = aggfit.Config(SMALL)
        with self.assertRaisesRegex(aggfit.ConfigError, "did you mean 'strength_factor'"):
            c["bond.strenght_factor"] = 3
        with self.assertRaisesRegex(aggfit.ConfigError, "indentation.speed"):
            c["indentation.speed"] = -1
        with self.assertRaisesRegex(aggfit.ConfigError, "nosuch"):
            aggfit.Config({"nosuch": {"key": 1}})
        with self.assertRaises(aggfit.ConfigError):
            aggfit.Config("/nonexistent.yaml")
        self.assertTrue(issubclass(aggfit.ConfigError, ValueError))


class IndentTest(unittest.TestCase):
    def test_the_python_indentation_is_the_cli_indentation(self):
        c = aggfit.Config(SMALL)
        a = aggfit.generate(c)
        self.assertEqual(len(a), 60)
        self.assertEqual(a.positions.shape, (60, 3))
        np.testing.assert_array_equal(a.radii, np.full(60, 200e-9))
        np.testing.assert_array_equal(aggfit.generate(c).positions, a.positions)  # seeded
        calls = []
        r = aggfit.indent(c, a, progress=lambda f, steps: calls.append((f, steps)))
        curve = r.curve
        self.assertEqual(curve["h"].shape, curve["force"].shape)
        self.assertGreater(len(curve["h"]), 50)
        self.assertTrue(curve["unloading"].any() and not curve["unloading"][0])
        self.assertEqual(r.features["F_max"], r.loading[1].max())
        self.assertLessEqual(r.features["F_max"], curve["force"].max())
        self.assertEqual(r.normalized_curve.shape, (402,))
        h, f = r.unloading
        self.assertEqual(h.shape, f.shape)
        # The CLI on the same config: bit for bit the same features.
        with tempfile.TemporaryDirectory() as d:
            cfg = pathlib.Path(d) / "small.yaml"
            cfg.write_text(json.dumps(SMALL))
            run = cli("indent", str(cfg), "-o", str(pathlib.Path(d) / "out"), "--no-progress")
            self.assertEqual(run.returncode, 0, run.stderr)
            summary = json.loads((pathlib.Path(d) / "out/summary.json").read_text())
            for key in ("F_max", "E_el", "E_pl", "steps", "bond_count_initial"):
                self.assertEqual(r.features[key], summary[key], key)
            with h5py.File(pathlib.Path(d) / "out/run.h5", "r") as run_h5:
                self.assertIn("aggregate", run_h5)

    def test_a_callback_that_raises_stops_the_run_with_its_exception(self):
        class Enough(Exception):
            pass

        def stop(f, steps):
            raise Enough()

        with self.assertRaises(Enough):
            aggfit.indent(aggfit.Config(SMALL, overrides=["indentation.speed=0.05"]),
                          progress=stop)


class StudiesTest(unittest.TestCase):
    def test_import_gives_the_cli_data_file(self):
        with tempfile.TemporaryDirectory() as d:
            s = aggfit.import_curves(MEASURED[:3], d + "/py")
            self.assertEqual(len(s["files"]), 3)
            run = cli("import", *MEASURED[:3], "-o", d + "/cli")
            self.assertEqual(run.returncode, 0, run.stderr)
            with h5py.File(d + "/py/data.h5", "r") as a, h5py.File(d + "/cli/data.h5", "r") as b:
                np.testing.assert_array_equal(a["mean/loading"][:], b["mean/loading"][:])
                np.testing.assert_array_equal(a["grid"][:], b["grid"][:])
            with self.assertRaisesRegex(aggfit.DataFormatError, "nonexistent.txt"):
                aggfit.import_curves(["/nonexistent.txt"], d + "/bad")
            pathlib.Path(d + "/a_file").write_text("")
            with self.assertRaises(aggfit.OutputError):
                aggfit.import_curves(MEASURED[:3], d + "/a_file")

    def test_a_sweep_reports_progress_and_returns_its_summary(self):
        c = aggfit.Config(SMALL)
        c.set("sweep.parameters=[{path: bond.strength_factor, values: '10, 100'}]")
        calls = []
        with tempfile.TemporaryDirectory() as d:
            s = aggfit.sweep(c, d, progress=lambda *a: calls.append(a))
            self.assertEqual(s["command"], "sweep")
            self.assertTrue(pathlib.Path(d, "sweep.h5").exists())
            with h5py.File(pathlib.Path(d, "sweep.h5"), "r") as f:
                self.assertGreater(len(f.keys()), 0)
        self.assertTrue(calls and calls[-1][0] == "sweep" and calls[-1][1] == calls[-1][2])

    def test_the_example_runs(self):
        with tempfile.TemporaryDirectory() as d:
            run = subprocess.run(
                [sys.executable, str(SOURCE / "examples/calibrate_three_files.py"), "--output", d,
                 "--no-plot", "--set", "aggregate.structure=fcc",
                 "--set", "aggregate.particle_count=60",
                 "--set", "indentation.max_displacement=30 nm",
                 "--set", "calibration.driver=nlopt:LN_SBPLX",
                 "--set", "calibration.max_evaluations=4", "--set", "calibration.profile_points=0",
                 "--set", "calibration.fresh_seeds=0", "--set", "calibration.aggregate_seeds=1"],
                capture_output=True, text=True, check=False)
            self.assertEqual(run.returncode, 0, run.stderr)
            self.assertIn("bond.strength_factor = ", run.stdout)
            self.assertIn("fitted F_max", run.stdout)
            summary = json.loads(pathlib.Path(d, "calibration/summary.json").read_text())
            self.assertEqual(summary["evaluations"], 4)


if __name__ == "__main__":
    unittest.main()
