"""The Python module against the CLI it wraps (issue 20): the same code, the same numbers.

Run by ctest (tests/CMakeLists.txt) with PYTHONPATH at the built module and AGGFIT_BINARY,
AGGFIT_SOURCE_DIR in the environment; standard library, NumPy and h5py only.
"""
import csv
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


def text(value):
    """An attribute aggfit wrote as a string (fixed-length UTF-8: h5py gives bytes)."""
    return value.decode() if isinstance(value, bytes) else value


def assert_units_everywhere(test, path):
    """Every numeric dataset of `path` has a `unit` attribute, every numeric attribute `a` a
    string attribute `a_unit` beside it, and the file records its version and config hash
    (docs/file-formats.md, "Units and provenance")."""
    missing = []

    def numeric_attributes(name, obj):
        for key, value in obj.attrs.items():
            if key.endswith("_unit") or isinstance(value, (str, bytes)):
                continue
            if f"{key}_unit" not in obj.attrs:
                missing.append(f"{name or '/'}@{key}")

    def visit(name, obj):
        numeric_attributes(name, obj)
        if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "fiu" and "unit" not in obj.attrs:
            missing.append(name)

    with h5py.File(path, "r") as f:
        numeric_attributes("", f)
        f.visititems(visit)
        test.assertIn("aggfit_version", f.attrs)
        test.assertRegex(text(f.attrs["config_hash"]), "^[0-9a-f]{16}$")
    test.assertEqual(missing, [], f"{path}: no unit")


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
        with self.assertRaisesRegex(aggfit.ConfigError, "^aggfit.Config: indentation.speed"):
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
                self.assertEqual(text(run_h5.attrs["config_hash"]), summary["config_hash"])
            assert_units_everywhere(self, pathlib.Path(d) / "out/run.h5")
            self.assertEqual(cli("generate", str(cfg), "-o", d + "/gen").returncode, 0)
            assert_units_everywhere(self, pathlib.Path(d) / "gen/aggregate.h5")
            self.read_the_xdmf_with_meshio(pathlib.Path(d) / "out", len(a))

    def read_the_xdmf_with_meshio(self, out, particles):
        """meshio's time-series reader on the three XDMF files, where meshio is installed
        (python3-meshio); a snapshot written again as VTU, as a researcher would."""
        try:
            import meshio
        except ImportError:
            print("meshio not installed: the XDMF files are checked by indent_cli_test only")
            return
        expected = {"run.xdmf": "vertex", "run-bonds.xdmf": "line", "run-walls.xdmf": "quad"}
        for name, cell_type in expected.items():
            with meshio.xdmf.TimeSeriesReader(str(out / name)) as reader:
                points, cells = reader.read_points_cells()
                self.assertGreaterEqual(reader.num_steps, 2, name)  # snapshots of SMALL
                self.assertEqual(cells[0].type, cell_type, name)
                steps = [reader.read_data(k) for k in range(reader.num_steps)]
            if name == "run.xdmf":
                self.assertEqual(points.shape, (particles, 3))
                self.assertEqual(cells[0].data.shape, (particles, 1))
                t, point_data, _ = steps[-1]
                self.assertEqual(point_data["stress"].shape, (particles, 9))
                self.assertFalse(np.array_equal(point_data["position"], points), "they moved")
                mesh = meshio.Mesh(point_data["position"], cells, point_data=point_data)
                mesh.write(str(out / "end.vtu"))
                self.assertEqual(len(meshio.read(str(out / "end.vtu")).points), particles)
            if name == "run-walls.xdmf":
                self.assertEqual(points.shape, (8, 3))
                self.assertEqual(points[:4, 2].tolist(), [0.0] * 4, "the substrate at z = 0")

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
            assert_units_everywhere(self, d + "/cli/data.h5")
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
                self.assertEqual(text(f["x"].attrs["unit"]), "1")
                self.assertEqual(text(f["outputs"].attrs["unit"]).split(", ")[:3], ["N", "J", "J"])
            for name in ("sweep.h5", "journal.h5"):
                assert_units_everywhere(self, pathlib.Path(d, name))
            table = pathlib.Path(d, "table.csv").read_text().splitlines()
            self.assertTrue(table[0].startswith("# aggfit "), table[0])
            self.assertTrue(table[1].startswith("bond.strength_factor [1],F_max [N],E_el [J],"),
                            table[1])
            report = pathlib.Path(d, "report.html").read_text()
            self.assertIn("<h2>Table 2 layout</h2>", report)
            self.assertIn("<th>n/n<sub>0</sub></th>", report)
            self.assertNotIn("<pre>", report)
            if "<svg" in report:  # gnuplot installed: axes with units
                self.assertIn("F_max [N]", report)
            if "breakage_force against" in report:  # neither run breaks: said, not plotted at 0
                self.assertIn("no breakage in any run", report)
            # aggfit report on the sweep's directory rebuilds the same report from its files.
            pathlib.Path(d, "report.html").unlink()
            rebuilt = cli("report", d)
            self.assertEqual(rebuilt.returncode, 0, rebuilt.stderr)
            self.assertEqual(pathlib.Path(d, "report.html").read_text(), report)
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
            for name in ("journal.h5", "target.h5"):
                assert_units_everywhere(self, pathlib.Path(d, "calibration", name))
            # fit.csv: the measured mean of target.h5 and the best fit, with units, by column.
            lines = pathlib.Path(d, "calibration/fit.csv").read_text().splitlines()
            rows = list(csv.DictReader(lines[1:]))
            fit = {key: np.array([float(r[key]) for r in rows]) for key in rows[0]}
            header = pathlib.Path(d, "calibration/fit.csv").read_text().splitlines()[1]
            self.assertTrue(header.startswith("h [h / h_ref],h [m],measured_loading [F / F_ref],"),
                            header)
            with h5py.File(pathlib.Path(d, "calibration/target.h5"), "r") as t:
                np.testing.assert_array_equal(fit["h [h / h_ref]"], t["grid"][:])
                np.testing.assert_array_equal(fit["measured_loading [F / F_ref]"],
                                              t["mean/loading"][:])
                self.assertEqual(text(t["mean/loading"].attrs["unit"]), "F / F_ref")
            self.assertTrue(np.isfinite(fit["fitted_unloading [F / F_ref]"]).all())


if __name__ == "__main__":
    unittest.main()
