#!/usr/bin/env python3
"""How the estimates of N and Nsf miss their truths together, from a bench/coverage log
(docs/calibration.md, "Where the misses point"). Standard library only.

    bench/coverage ... > coverage.log
    python3 scripts/coverage_errors.py coverage.log

Per driver in the log: the correlation over the trials of the two estimates' log errors,
ln(estimate / truth), Pearson's and Spearman's; for each parameter the trials whose 95 %
interval misses the truth, with the median width of the intervals (decades) of the misses and
of the hits; and, for the misses of one parameter, in how many the other's error has the same
sign. A posterior whose correlation and widths are those of the estimates' scatter has
misses as wide as its hits and no sign pattern. Repeated trial lines (a log with the table
printed twice) count once.
"""
import math
import re
import statistics
import sys

from coverage_estimators import ranks  # the same tie-averaged ranks (scripts/)

TRIAL = re.compile(
    r"^\s+(\S+)\s+truth N ([\d.e+-]+) Nsf ([\d.e+-]+):\s+([\d.e+-]+) \[([\d.e+-]+), "
    r"([\d.e+-]+)\] \(lin\. \[[^]]*\]\)\s+([\d.e+-]+) \[([\d.e+-]+), ([\d.e+-]+)\]")


def main(path):
    drivers = {}
    seen = set()
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = TRIAL.search(line)
            if not m or line in seen:
                continue
            seen.add(line)
            g = m.groups()
            drivers.setdefault(g[0], []).append([float(v) for v in g[1:]])
    if not drivers:
        sys.exit(f"{path}: no trial lines (truth N ... Nsf ...: estimate [low, high] ...)")
    for driver, rows in drivers.items():
        if len(rows) < 3:
            print(f"{driver}: {len(rows)} trials, too few")
            continue
        # row: truth N, truth Nsf, N, N low, N high, Nsf, Nsf low, Nsf high
        errors = [[math.log(r[2] / r[0]), math.log(r[5] / r[1])] for r in rows]
        en, es = [e[0] for e in errors], [e[1] for e in errors]
        print(f"{driver}: {len(rows)} trials; log errors of N and Nsf correlate: Pearson "
              f"{statistics.correlation(en, es):.2f}, Spearman "
              f"{statistics.correlation(ranks(en), ranks(es)):.2f}")
        for k, label, other in ((0, "N", 1), (1, "Nsf", 0)):
            truth, low, high = (1, 6, 7) if k else (0, 3, 4)
            miss = [r[low] > r[truth] or r[high] < r[truth] for r in rows]
            width = [math.log10(r[high] / r[low]) for r in rows]
            misses = [w for w, m in zip(width, miss) if m]
            hits = [w for w, m in zip(width, miss) if not m]
            same = sum(1 for e, m in zip(errors, miss) if m and e[k] * e[other] > 0)
            text = (f"  {label}: {len(misses)} misses, median width {statistics.median(misses):.2f} "
                    f"decades against {statistics.median(hits):.2f} for the hits; the other "
                    f"parameter's error has the same sign in {same} of them"
                    if misses else f"  {label}: no misses")
            print(text)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: coverage_errors.py COVERAGE_LOG")
    main(sys.argv[1])
