#!/usr/bin/env python3
"""Table 2 of a strength sweep, and issue 17's shape checks, as Markdown (docs/table2.md).

    python3 scripts/table2_shape.py out/table2 [--reference 1] [--paper-scale S]
    python3 scripts/table2_shape.py DIR DIR [DIR ...] [--reference 1] [--paper-scale S]
    python3 scripts/table2_shape.py --realizations CSV [DIR ...] [--reference 1] [--paper-scale S]

Reads DIR/summary.json of `aggfit sweep configs/table2-sweep.yaml -o DIR` (standard library
only). Prints one row per strength N with the absolute features and MODEL.md §6a's checks of
the run, then the shape checks: the threshold N* (the weakest N from which on every stronger row
has n/n0 >= 0.95 and E_pl, E_el within 10 % of the strongest row), the log-log slope of the
breakage force against N below N*, the monotonicity and rise of Ep/Eel, n/n0 one decade below
N*, and the kinetic energy of every row. With --paper-scale S, a side-by-side table first:
aggfit's row at N against the paper's row at N / S (MODEL.md §14, decision 11: the scale of N
is not the paper's), both normalized to their reference rows.

With several sweep directories (one per aggregate realization, e.g. `sweep.first_seed` 1, 2
and 3), the population (MODEL.md §12a) instead: at the strengths every realization ran, the
breakage force over each realization's own reference F_max and its mean over the realizations
that broke, the median of Ep/Eel (it spans decades), the mean and SD of n/n0, and the shape
checks read on those: the log-log slope of the mean breakage force, the monotonicity of the
median Ep/Eel and of the mean n/n0. --realizations CSV adds realizations whose directories
are gone, one set of rows per seed (data/table2/realizations.csv: seed, N, F_max and F_b in
uN, Ep/Eel, n/n0, KE/W max), to those of the directories.
"""
import csv
import json
import math
import sys

PATH = "bond.strength_factor"


# MODEL.md §14: the paper's Table 2, normalized to N = 1: N -> (Ep/Ep,max, Eel/Eel,max,
# Ep/Eel, Fb/Fmax or None for no breakage, n/n0).
PAPER = {
    1: (1, 1, 0.81, None, 0.97),
    0.5: (0.94, 1.01, 0.75, None, 0.97),
    0.1: (0.93, 1.01, 0.74, None, 0.97),
    0.05: (0.92, 1.01, 0.74, None, 0.97),
    0.01: (0.93, 1.01, 0.75, None, 0.97),
    0.005: (1.04, 0.91, 0.92, 0.79, 0.97),
    0.003: (1.15, 0.72, 1.29, 0.44, 0.96),
    0.002: (1.31, 0.41, 2.58, 0.21, 0.93),
    0.001: (1.06, 0.07, 11.76, 0.11, 0.84),
    0.0005: (0.57, 0.01, 39.79, 0.08, 0.76),
    0.0001: (0.13, 0.001, 117.93, 0.05, 0.53),
}


def side_by_side(rows, ns, reference, scale):
    """aggfit's rows against the paper's at N / scale, each normalized to its reference."""
    ref = rows[reference]
    print(f"| aggfit N | paper N | Ep/Ep,ref | paper | Eel/Eel,ref | paper | Ep/Eel | paper | "
          f"Fb/Fmax,ref | paper | n/n0 | paper |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n in ns:
        r = rows[n]
        pn = n / scale
        p = next((v for k, v in PAPER.items() if math.isclose(k, pn, rel_tol=1e-6)), None)
        fb = r["breakage_force"]
        ours_fb = fmt(fb / ref["F_max"]) if not math.isnan(fb) else "no breakage"
        paper_fb = "—" if p is None else ("no breakage" if p[3] is None else fmt(p[3]))
        cell = (lambda i: "—" if p is None else fmt(p[i]))
        print(f"| {fmt(n)} | {fmt(pn)} | {fmt(r['E_pl'] / ref['E_pl'])} | {cell(0)} | "
              f"{fmt(r['E_el'] / ref['E_el'])} | {cell(1)} | {fmt(r['Ep_over_Eel'])} | {cell(2)} | "
              f"{ours_fb} | {paper_fb} | {fmt(r['intact_bond_fraction'])} | {cell(4)} |")
    print()


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    if isinstance(v, float) and math.isinf(v):
        return "inf"
    return f"{v:.{digits}g}"


def slope(points):
    """Least-squares slope of log10 y on log10 x."""
    xs = [math.log10(x) for x, _ in points]
    ys = [math.log10(y) for _, y in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


def read_rows(directory):
    with open(directory + "/summary.json") as f:
        summary = json.load(f)
    rows = {}
    for run in summary["results"]:
        if run["status"] != "ok":
            print(f"{directory}: N = {run['parameters'][PATH]}: {run['status']}", file=sys.stderr)
            continue
        rows[run["parameters"][PATH]] = {
            k: (float("nan") if v is None else v) for k, v in run["outputs"].items()
        }
    return rows


def read_realizations(path):
    """Rows per seed from a CSV (comment lines start with #), as read_rows gives them."""
    sets = {}
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    for k, rec in enumerate(csv.DictReader(lines), 2):
        try:
            fb = rec["F_b_uN"].strip()
            sets.setdefault(rec["seed"], {})[float(rec["N"])] = {
                "F_max": float(rec["F_max_uN"]) * 1e-6,
                "breakage_force": float(fb) * 1e-6 if fb else float("nan"),
                "Ep_over_Eel": float(rec["Ep_over_Eel"]),
                "intact_bond_fraction": float(rec["n_over_n0"]),
                "kinetic_to_work_max": float(rec["KE_over_W_max"]),
            }
        except (KeyError, TypeError, ValueError) as e:
            sys.exit(f"{path}: data row {k}: {e}")
    return [(f"{path} (seed {seed})", rows) for seed, rows in sets.items()]


def median(values):
    v = sorted(values)
    return v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])


def population(named_sets, reference, scale):
    """Table 2 over realizations: (name, rows) per aggregate."""
    directories = [d for d, _ in named_sets]
    sets = [rows for _, rows in named_sets]
    for d, rows in zip(directories, sets):
        if reference not in rows:
            sys.exit(f"{d}: no row at the reference N = {fmt(reference)}")
    ns = sorted(set.intersection(*(set(r) for r in sets)), reverse=True)
    k = len(sets)
    print(f"Over {k} realizations ({', '.join(directories)}), at the {len(ns)} strengths all "
          "of them ran:\n")
    print("| N | paper N | F_b / F_max,ref (each) | mean | paper | Ep/Eel (each) | median | paper "
          "| n/n0 mean ± SD | paper |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    table = []
    for n in ns:
        fb = [r[n]["breakage_force"] / r[reference]["F_max"] for r in sets]
        broke = [v for v in fb if not math.isnan(v) and v > 0]
        ep = [r[n]["Ep_over_Eel"] for r in sets]
        nn = [r[n]["intact_bond_fraction"] for r in sets]
        mean_nn = sum(nn) / k
        sd_nn = math.sqrt(sum((v - mean_nn) ** 2 for v in nn) / (k - 1))
        mean_fb = sum(broke) / len(broke) if len(broke) == k else float("nan")
        table.append((n, mean_fb, median(ep), mean_nn))
        pn = n / scale
        p = next((v for key, v in PAPER.items() if math.isclose(key, pn, rel_tol=1e-6)), None)
        paper = (lambda i: "—" if p is None or p[i] is None else fmt(p[i]))
        each_fb = ", ".join("none" if math.isnan(v) else fmt(v) for v in fb)
        print(f"| {fmt(n)} | {fmt(pn) if p else '—'} | {each_fb} | "
              f"{fmt(mean_fb) if len(broke) == k else ('—' if not broke else 'not all broke')} | "
              f"{paper(3)} | {', '.join(fmt(v) for v in ep)} | {fmt(median(ep))} | {paper(2)} | "
              f"{fmt(mean_nn)} ± {fmt(sd_nn, 2)} | {paper(4)} |")
    print("\nShape checks on the population (issue 17):\n")
    breaking = [(n, fb) for n, fb, _, _ in table if not math.isnan(fb)]
    if len(breaking) >= 2:
        mono = all(b[1] <= a[1] for a, b in zip(breaking, breaking[1:]))
        print(f"- mean F_b / F_max,ref over the rows where every realization broke: "
              f"{'monotonic' if mono else 'not monotonic'} in N, log-log slope "
              f"{fmt(slope(breaking))} over "
              f"{fmt(math.log10(breaking[0][0] / breaking[-1][0]), 2)} decades (N = "
              f"{fmt(breaking[0][0])} to {fmt(breaking[-1][0])}; the issue asks 0.7-1.3)")
    else:
        print("- mean F_b: fewer than two rows where every realization broke")
    ep = [m for _, _, m, _ in table]
    rising = all(b >= a for a, b in zip(ep, ep[1:]))
    print(f"- median Ep/Eel: {'rises monotonically' if rising else 'not monotonic'} as N falls, "
          f"from {fmt(ep[0])} to {fmt(ep[-1])} ({fmt(math.log10(max(ep) / min(ep)), 2)} decades; "
          "the issue asks >= 1.5 and below 1e3)")
    nn = [m for _, _, _, m in table]
    falling = all(b <= a + 1e-12 for a, b in zip(nn, nn[1:]))
    print(f"- mean n/n0: {'falls monotonically' if falling else 'not monotonic'} as N falls, "
          f"from {fmt(nn[0])} to {fmt(nn[-1])}")
    ke = max(r[n].get("kinetic_to_work_max", float("nan")) for r in sets for n in r)
    print(f"- kinetic energy over the punch work outside holds: largest {fmt(ke)} over every run "
          "(the issue asks <= 0.01)")


def main(argv):
    options = ("--reference", "--paper-scale", "--realizations")
    directories = [a for i, a in enumerate(argv[1:], 1)
                   if not a.startswith("--") and argv[i - 1] not in options]
    named = [(d, read_rows(d)) for d in directories]
    if "--realizations" in argv:
        named = read_realizations(argv[argv.index("--realizations") + 1]) + named
    if not named:
        sys.exit("usage: table2_shape.py SWEEP_DIR [SWEEP_DIR ...] [--realizations CSV] "
                 "[--reference N] [--paper-scale S]")
    reference = float(argv[argv.index("--reference") + 1]) if "--reference" in argv else 1.0
    scale = float(argv[argv.index("--paper-scale") + 1]) if "--paper-scale" in argv else 1.0
    if len(named) > 1:
        population(named, reference, scale)
        return
    rows = named[0][1]
    ns = sorted(rows, reverse=True)  # strongest first
    ref = rows[reference]
    if "--paper-scale" in argv:
        side_by_side(rows, ns, reference, scale)

    print("| N | F_max (µN) | E_el (J) | E_pl (J) | Ep/Eel | F_b (µN) | F_b / F_max(N = "
          f"{fmt(reference)}) | n/n0 | KE/W max | unrelaxed holds | drift / D |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for n in ns:
        r = rows[n]
        fb = r["breakage_force"]
        broke = not math.isnan(fb)
        print(f"| {fmt(n)} | {fmt(r['F_max'] * 1e6)} | {fmt(r['E_el'])} | {fmt(r['E_pl'])} | "
              f"{fmt(r['Ep_over_Eel'])} | {fmt(fb * 1e6) if broke else 'no breakage'} | "
              f"{fmt(fb / ref['F_max']) if broke else '—'} | {fmt(r['intact_bond_fraction'])} | "
              f"{fmt(r.get('kinetic_to_work_max'))} | {fmt(r.get('unrelaxed_holds'), 2)} | "
              f"{fmt(r.get('drift_over_diameter_max'), 2)} |")

    print("\nShape checks (issue 17):\n")
    strongest = rows[ns[0]]

    def intact(n):
        r = rows[n]
        return (r["intact_bond_fraction"] >= 0.95
                and abs(r["E_pl"] / strongest["E_pl"] - 1) <= 0.1
                and abs(r["E_el"] / strongest["E_el"] - 1) <= 0.1)

    n_star = None
    for n in ns:
        if not intact(n):
            break
        n_star = n
    if n_star is None:
        print("- N*: none (even the strongest row is not intact)")
        below = ns
    else:
        print(f"- N* = {fmt(n_star)}: every row from it up has n/n0 >= 0.95 and E_pl, E_el "
              "within 10 % of the strongest row")
        below = [n for n in ns if n < n_star]

    breaking = [(n, rows[n]["breakage_force"]) for n in below
                if not math.isnan(rows[n]["breakage_force"]) and rows[n]["breakage_force"] > 0]
    if len(breaking) >= 2:
        mono = all(b[1] <= a[1] for a, b in zip(breaking, breaking[1:]))
        first_decades = [p for p in breaking if p[0] >= breaking[0][0] / 10 ** 1.5]
        print(f"- F_b below N*: {len(breaking)} breaking rows, "
              f"{'monotonic' if mono else 'not monotonic'} in N; log-log slope "
              f"{fmt(slope(breaking))} over all of them "
              f"({fmt(math.log10(breaking[0][0] / breaking[-1][0]), 2)} decades), "
              f"{fmt(slope(first_decades)) if len(first_decades) >= 2 else '—'} over the first "
              "1.5 decades (Rumpf: 1; the issue asks 0.7-1.3)")
        # The longest run of rows, from the top, over which F_b falls monotonically.
        k = 1
        while k < len(breaking) and breaking[k][1] <= breaking[k - 1][1]:
            k += 1
        run = breaking[:k]
        if len(run) >= 2:
            print(f"  monotonic from N = {fmt(run[0][0])} to {fmt(run[-1][0])} "
                  f"({fmt(math.log10(run[0][0] / run[-1][0]), 2)} decades), slope "
                  f"{fmt(slope(run))}")
        # Row to row: where the slope changes, the breakage changes regime (at the peak or early).
        steps = ", ".join(f"{fmt(a[0])}-{fmt(b[0])}: {fmt(slope([a, b]))}"
                          for a, b in zip(breaking, breaking[1:]))
        print(f"  row to row: {steps}")
    else:
        print("- F_b below N*: fewer than two breaking rows")

    ep = [(n, rows[n]["Ep_over_Eel"]) for n in ns]
    finite = [v for _, v in ep if math.isfinite(v) and v > 0]
    rising = all(b[1] >= a[1] for a, b in zip(ep, ep[1:]))
    print(f"- Ep/Eel: {'rises monotonically' if rising else 'not monotonic'} as N falls, "
          f"from {fmt(ep[0][1])} to {fmt(ep[-1][1])}, largest {fmt(max(finite))} "
          f"({fmt(math.log10(max(finite) / min(finite)), 2)} decades between smallest and "
          "largest; the issue asks >= 1.5 and below 1e3)")
    nn = [(n, rows[n]["intact_bond_fraction"]) for n in ns]
    falling = all(b[1] <= a[1] + 1e-12 for a, b in zip(nn, nn[1:]))
    line = f"- n/n0: {'falls monotonically' if falling else 'not monotonic'} as N falls"
    if n_star is not None:
        decade = [n for n in ns if n <= n_star / 10]
        if decade:
            line += (f"; {fmt(rows[decade[0]]['intact_bond_fraction'])} at N = "
                     f"{fmt(decade[0])}, the first row a decade or more below N* (the issue "
                     "asks >= 0.3)")
    print(line)
    ke = [rows[n].get("kinetic_to_work_max", float("nan")) for n in ns]
    held = [rows[n].get("unrelaxed_holds", float("nan")) for n in ns]
    print(f"- Kinetic energy over the punch work outside holds: largest {fmt(max(ke))} over all "
          f"rows (the issue asks <= 0.01 in every row); unrelaxed holds: {fmt(sum(held), 2)}")


if __name__ == "__main__":
    main(sys.argv)
