#!/usr/bin/env python3
"""Compare residual-correlation estimators on a bench/coverage log (docs/calibration.md, "Is
the posterior calibrated?"). Standard library only.

    bench/coverage ... > coverage.log
    python3 scripts/coverage_estimators.py coverage.log

Each trial line of the log gives the truth's posterior quantile q per parameter, the factor
the intervals were widened by for correlated residuals, three lag-1 estimates of that
correlation (about the branch mean, about zero, on ranks) and the residual counts. For each
estimator the script rescales the trial's z = Phi^-1(q) by the ratio of the widening the log
used to the one the estimator gives (a Gaussian approximation: the posterior's centre stays,
its width scales), then prints the coverage |z| < 1.96, the SD of z (1 when honest), its
robust SD (median |z| / 0.6745) and the Spearman correlation of |z| with the widening. It also
correlates the log's |z| with the fresh-seed widening and
splits the trials at the median of the log's own widening and prints each half's SD of z.
"""
import re
import statistics
import sys
from statistics import NormalDist

TRIAL = re.compile(
    r"q ([\d.]+) ([\d.]+)\s+widened ([\d.]+)x fresh, ([\d.]+)x correlation\s+"
    r"lag1 centered ([-\d.]+) zero-mean ([-\d.]+) ranks ([-\d.]+) \(curve (\d+) of (\d+)\)")
SAMPLES = 2000  # the posterior's thinned samples the quantiles come from


def widening(rho, curve, total):
    """Calibration's factor: the curve's points count as n (1 - rho) / (1 + rho)."""
    rho = min(max(rho, 0.0), 0.98)
    share = (curve * (1 - rho) / (1 + rho) + (total - curve)) / total
    return (1 / share) ** 0.5


def ranks(values):
    """Ranks from 0, ties sharing their mean rank (many trials have no fresh-seed widening)."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    r = [0.0] * len(values)
    start = 0
    while start < len(order):
        end = start
        while end + 1 < len(order) and values[order[end + 1]] == values[order[start]]:
            end += 1
        for position in range(start, end + 1):
            r[order[position]] = (start + end) / 2
        start = end + 1
    return r


def spearman(a, b):
    return statistics.correlation(ranks(a), ranks(b))


def main(path):
    trials = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = TRIAL.search(line)
            if m:
                trials.append([float(g) for g in m.groups()])
    if len(trials) < 3:
        sys.exit(f"{path}: fewer than three trial lines with q and lag1 columns")
    lo, hi = 1 / (SAMPLES + 1), SAMPLES / (SAMPLES + 1)
    z = [[NormalDist().inv_cdf(min(max(t[k], lo), hi)) for k in (0, 1)] for t in trials]
    used = [t[3] for t in trials]
    print(f"{len(trials)} trials")
    for name, col in (("about the mean", 4), ("about zero", 5), ("ranks", 6)):
        w = [widening(t[col], t[7], t[8]) for t in trials]
        out = []
        for k, label in ((0, "N"), (1, "Nsf")):
            zk = [zi[k] * u / wi for zi, u, wi in zip(z, used, w)]
            covered = sum(abs(v) < 1.959964 for v in zk)
            out.append(
                f"{label} {covered}/{len(zk)}, z SD {statistics.stdev(zk):.2f} "
                f"(robust {statistics.median(abs(v) for v in zk) / 0.6744898:.2f}), "
                f"Spearman |z|-widening {spearman([abs(v) for v in zk], w):.2f}")
        print(f"{name:15s} widening median {statistics.median(w):.2f}: " + "; ".join(out))
    fresh = [t[2] for t in trials]
    print("Spearman |z|-fresh-seed widening: " + ", ".join(
        f"{label} {spearman([abs(zi[k]) for zi in z], fresh):.2f}"
        for k, label in ((0, "N"), (1, "Nsf"))))
    cut = statistics.median(used)
    for label, keep in (("lower", lambda u: u < cut), ("upper", lambda u: u >= cut)):
        half = [zi for zi, u in zip(z, used) if keep(u)]
        print(f"{label} half of the log's widening (median {cut:.2f}): {len(half)} trials, "
              f"z SD N {statistics.stdev(v[0] for v in half):.2f}, "
              f"Nsf {statistics.stdev(v[1] for v in half):.2f}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: coverage_estimators.py COVERAGE_LOG")
    main(sys.argv[1])
