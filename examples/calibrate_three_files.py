#!/usr/bin/env python3
"""Calibrate a DEM model on three measured indentations, then plot measured against fitted.

The place to start a study of your own from: replace the three files with your instrument
exports (Hysitron .txt/.hld, CSV with units) and the config with yours.

    PYTHONPATH=build/release/python python3 examples/calibrate_three_files.py \
        [--output out/example] [--set key=value ...] [--no-plot]

1. imports three curves of the shipped synthetic set (data/measured/synthetic-silica-300,
   made with N = 25, Nsf = 1) into OUTPUT/imported/data.h5;
2. calibrates the bond strength and stiffness proportionalities N and Nsf on them with
   configs/demo.yaml (OUTPUT/calibration: journal.h5, summary.json, report.html; running the
   script again resumes from the journal);
3. simulates the calibrated model (OUTPUT/calibration/calibrated.yaml) and plots its
   normalized curve over the measured mean and spread (OUTPUT/fit.png, with matplotlib).
"""
import argparse
import pathlib
import sys

import h5py
import numpy as np

import aggfit

REPO = pathlib.Path(__file__).resolve().parent.parent


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--output", default="out/example", help="output directory")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a config key (repeatable)")
    parser.add_argument("--no-plot", action="store_true", help="skip the matplotlib figure")
    args = parser.parse_args()
    out = pathlib.Path(args.output)

    # 1. Three measured curves, normalized and averaged as the calibration will see them.
    files = sorted(str(f) for f in (REPO / "data/measured/synthetic-silica-300").glob("*.txt"))[:3]
    config = aggfit.Config(str(REPO / "configs/demo.yaml"), overrides=args.set)
    imported = aggfit.import_curves(files, str(out / "imported"), config=config)
    print(f"imported {len(imported['files'])} curves: F_ref {imported['F_ref'] * 1e6:.3g} uN, "
          f"h_ref {imported['h_ref'] * 1e9:.3g} nm")

    # 2. The calibration, on the imported set.
    config["calibration.data"] = str((out / "imported" / "data.h5").resolve())

    def progress(what, done, total, extra):
        print(f"  {what}: {done:.0f}/{total:.0f} {extra}", file=sys.stderr)

    summary = aggfit.calibrate(config, str(out / "calibration"), progress=progress)
    for path, p in summary["parameters"].items():
        low, high = p["ci95"]
        print(f"{path} = {p['value']:.4g}, 95 % interval [{low:.4g}, {high:.4g}]")
    print(f"objective {summary['objective']:.4g} after {summary['evaluations']} evaluations")

    # 3. The calibrated model against the measured mean (both normalized as in data.h5).
    fitted = aggfit.indent(aggfit.Config(str(out / "calibration" / "calibrated.yaml")))
    h, f = fitted.loading
    with h5py.File(out / "imported" / "data.h5", "r") as data:
        grid = data["grid"][:]
        mean, sd = data["mean/loading"][:], data["mean/loading_sd"][:]
        h_ref, f_ref = data.attrs["h_ref"], data.attrs["F_ref"]
    print(f"fitted F_max {fitted.features['F_max'] * 1e6:.3g} uN against the measured mean's "
          f"{np.nanmax(mean) * f_ref * 1e6:.3g} uN")
    if args.no_plot:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.fill_between(grid, mean - sd, mean + sd, alpha=0.3, label="measured mean ± SD")
    ax.plot(grid, mean, label="measured mean (loading)")
    ax.plot(h / h_ref, f / f_ref, label="calibrated model")
    ax.set_xlabel(f"h / h_ref (h_ref = {h_ref * 1e9:.3g} nm)")
    ax.set_ylabel(f"F / F_ref (F_ref = {f_ref * 1e6:.3g} µN)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "fit.png", dpi=150)
    print(f"wrote {out / 'fit.png'}")


if __name__ == "__main__":
    main()
