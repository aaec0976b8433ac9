#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The tables of issue 16's analysis, from a robustness bench's results.json.

    experiments/robustness-analysis.py OUT/results.json [--new geodesic-robust,geodesic-private]

Per attack family of the goal table (the levels as the bench ran them),
per method and operating point: the mean BER over every level and trial,
its 95 % upper bound (one-sided, Student t over the per-trial family means)
and the number of trials; then, per family, the new methods against the
best existing one, paired over (mesh, trial): the mean difference and its
95 % interval; for a run with error correction, whether decoded_ok holds in
every reading whose raw BER is at most 0.05; and every embedding's
distortion (MRMS, Hausdorff distance, MSDM2). Prints markdown on stdout. Reads only results.json; a
partial run is analysed as far as it goes (the counts say so).
"""
import argparse
import json
import math
import sys
from collections import defaultdict

# name, goal, predicate on (attack, level)
FAMILIES = [
    ("noise, smoothing, quantization", 0.02,
     lambda a, l: a in ("noise", "gnoise", "smooth", "quantize")),
    ("QEM, Lindstrom-Turk, clustering, subdivision", 0.02,
     lambda a, l: a in ("simplify", "simplify-lt", "cluster", "subdivide")),
    ("isotropic remeshing x1, x2", 0.05, lambda a, l: a == "remesh"),
    ("cropping 10 %", 0.02, lambda a, l: a == "crop" and l == "10"),
    ("cropping 30 %", 0.10, lambda a, l: a == "crop" and l == "30"),
    ("cropping 50 %", 0.20, lambda a, l: a == "crop" and l == "50"),
    ("chains", 0.05, lambda a, l: a == "chain"),
]

# The error-correction check: decoded_ok wherever the raw BER is at most this.
ECC_BER = 0.05

# One-sided 95 % Student t quantiles by degrees of freedom (1..30), then
# the normal's.
T95 = [6.314, 2.920, 2.353, 2.132, 2.015, 1.943, 1.895, 1.860, 1.833, 1.812,
       1.796, 1.782, 1.771, 1.761, 1.753, 1.746, 1.740, 1.734, 1.729, 1.725,
       1.721, 1.717, 1.714, 1.711, 1.708, 1.706, 1.703, 1.701, 1.699, 1.697]


T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
        2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
        2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def t95(df):
    return T95[df - 1] if 1 <= df <= len(T95) else 1.645


def t975(df):
    return T975[df - 1] if 1 <= df <= len(T975) else 1.960


def mean(v):
    return sum(v) / len(v) if v else float("nan")


def upper95(v):
    """One-sided 95 % upper bound of the mean of v (t interval)."""
    n = len(v)
    if n < 2:
        return float("nan")
    m = mean(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
    return m + t95(n - 1) * sd / math.sqrt(n)


def interval95(v):
    """Two-sided 95 % interval of the mean of v (t interval)."""
    n = len(v)
    if n < 2:
        return (float("nan"), float("nan"))
    m = mean(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
    h = t975(n - 1) * sd / math.sqrt(n)
    return (m - h, m + h)


def fmt(x, d=3):
    return "-" if x != x else f"{x:.{d}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results")
    ap.add_argument("--new", default="geodesic-robust,geodesic-private",
                    help="the new methods (labels), comma-separated")
    o = ap.parse_args()
    r = json.load(open(o.results))
    new = o.new.split(",")
    cells = [c for c in r["cells"] if "error" not in c]
    errors = [c for c in r["cells"] if "error" in c]
    # per (method, point, family): {(mesh, trial): [ber of each level]}
    fam = defaultdict(lambda: defaultdict(list))
    methods, points = [], []
    for c in r["cells"]:  # the configuration's order, failed cells too
        if c["method"] not in methods:
            methods.append(c["method"])
        if c["operating_point"] not in points:
            points.append(c["operating_point"])
    for c in cells:
        m, p = c["method"], c["operating_point"]
        for a in c["attacks"]:
            if "ber" not in a:
                continue
            for name, _, pred in FAMILIES:
                if pred(a["attack"], a["level"]):
                    fam[(m, p, name)][(c["mesh"], c["trial"])].append(a["ber"])
    # A trial's family value: the mean over the family's levels. A level
    # without a BER (the attack failed on that copy) is left out.
    def trial_values(m, p, name):
        return {k: mean(v) for k, v in fam[(m, p, name)].items()}

    out = []
    out.append(f"# Analysis of {r['config']}\n")
    total = r.get("cells_in_config", len(r["cells"]))
    out.append(f"{len(r['cells'])} of {total} cells"
               f"{' (partial run)' if r.get('partial') else ''}; {len(errors)} failed.\n")
    for p in points:
        out.append(f"\n## Operating point: {p}\n")
        out.append("Mean BER per family (95 % upper bound; trials = mesh x trial pairs).\n")
        out.append("| family | goal | " + " | ".join(methods) + " |")
        out.append("|---|---|" + "---|" * len(methods))
        overall = defaultdict(list)
        for name, goal, _ in FAMILIES:
            row = [name, f"{goal:.2f}"]
            for m in methods:
                v = list(trial_values(m, p, name).values())
                overall[m].append(mean(v) if v else float("nan"))
                mark = " ✓" if v and upper95(v) <= goal else ""
                row.append(f"{fmt(mean(v))} ({fmt(upper95(v))}, n={len(v)}){mark}")
            out.append("| " + " | ".join(row) + " |")
        out.append("| mean over the families | | " + " | ".join(
            fmt(mean([x for x in overall[m] if x == x])) for m in methods) + " |")
        # A cell that failed (the method could not embed: too few bins on a
        # mesh, say) has no BER: counted here, left out of the means.
        out.append("| failed cells (no BER) | | " + " | ".join(
            str(sum(1 for c in errors if c["method"] == m and c["operating_point"] == p))
            for m in methods) + " |")
        out.append("\n✓: the 95 % upper bound of the mean is at or under the goal.\n")
        # Per mesh: the mean over the families (each family's mean over the
        # mesh's trials), to see where a method fails.
        meshes = []
        for c in r["cells"]:
            if c["mesh"] not in meshes:
                meshes.append(c["mesh"])
        out.append("\nMean over the families, per mesh:\n")
        out.append("| mesh | " + " | ".join(methods) + " |")
        out.append("|---|" + "---|" * len(methods))
        for mesh in meshes:
            row = [mesh]
            for m in methods:
                fm = []
                for name, _, _ in FAMILIES:
                    v = [x for k, x in trial_values(m, p, name).items() if k[0] == mesh]
                    if v:
                        fm.append(mean(v))
                row.append(fmt(mean(fm)) if fm else "-")
            out.append("| " + " | ".join(row) + " |")
        # Paired: each new method against the best existing one per family.
        old = [m for m in methods if m not in new]
        for nm in [m for m in new if m in methods]:
            out.append(f"\n### {nm} against the best existing method, paired over (mesh, trial)\n")
            out.append("Best existing: the lowest mean BER of the family among the old methods; "
                       "both means over the pairs only.\n")
            out.append("| family | best existing | its mean | "
                       f"{nm} | difference (95 % interval) | pairs |")
            out.append("|---|---|---|---|---|---|")
            for name, goal, _ in FAMILIES:
                best, bestv = None, float("inf")
                for m in old:
                    v = list(trial_values(m, p, name).values())
                    if v and mean(v) < bestv:
                        best, bestv = m, mean(v)
                if best is None:
                    continue
                a, b = trial_values(nm, p, name), trial_values(best, p, name)
                keys = sorted(set(a) & set(b))
                d = [a[k] - b[k] for k in keys]
                lo, hi = interval95(d)
                out.append(f"| {name} | {best} | {fmt(mean([b[k] for k in keys]))} | "
                           f"{fmt(mean([a[k] for k in keys]))} | "
                           f"{fmt(mean(d))} ({fmt(lo)}, {fmt(hi)}) | {len(keys)} |")
    # Error correction (a run with "ecc": rows carry decoded_ok): the
    # issue's check, decoded_ok in every reading whose raw BER is at most
    # 0.05, per method and operating point; and how often the payload came
    # back at all.
    ecc_rows = defaultdict(list)  # (method, point): [(ber, decoded_ok, id, attack, level)]
    for c in cells:
        for a in c["attacks"]:
            if "ber" in a and "decoded_ok" in a:
                ecc_rows[(c["method"], c["operating_point"])].append(
                    (a["ber"], bool(a["decoded_ok"]), c["id"], a["attack"], a["level"]))
    if ecc_rows:
        out.append(f"\n## Error correction: decoded_ok where the raw BER is at most {ECC_BER}\n")
        out.append("| method | operating point | readings | raw BER <= "
                   f"{ECC_BER} | decoded_ok among them | not decoded (must be 0) | "
                   "decoded_ok, all readings |")
        out.append("|---|---|---|---|---|---|---|")
        misses = []
        for m in methods:
            for p in points:
                rows = ecc_rows.get((m, p))
                if not rows:
                    continue
                low = [x for x in rows if x[0] <= ECC_BER]
                bad = [x for x in low if not x[1]]
                misses += [(m, p) + x for x in bad]
                out.append(f"| {m} | {p} | {len(rows)} | {len(low)} | "
                           f"{sum(1 for x in low if x[1])} | {len(bad)} | "
                           f"{sum(1 for x in rows if x[1])} |")
        if misses:
            out.append("\nReadings at a raw BER within the bound that did not decode:\n")
            for m, p, ber, _, cid, att, lvl in misses[:50]:
                out.append(f"- {cid}: {att}{':' + lvl if lvl else ''}, raw BER {fmt(ber)}")
            if len(misses) > 50:
                out.append(f"- ... and {len(misses) - 50} more")
    # Imperceptibility: every embedding's distortion, over the cells with a
    # BER (a failed cell has no copy), mean / maximum per method and point.
    metrics = [("mrms_percent", "MRMS %", 4), ("hausdorff_percent", "Hausdorff %", 3),
               ("msdm2", "MSDM2", 3)]
    out.append("\n## Imperceptibility\n")
    out.append("Over the cells with a BER, mean / maximum (MRMS and Hausdorff distance in % "
               "of the bounding-box diagonal).\n")
    out.append("| method | point | cells | " + " | ".join(h for _, h, _ in metrics) + " |")
    out.append("|---|---|---|" + "---|" * len(metrics))
    for m in methods:
        for p in points:
            sel = [c for c in cells if c["method"] == m and c["operating_point"] == p]
            if not sel:
                continue
            row = [m, p, str(len(sel))]
            for key, _, d in metrics:
                v = [c[key] for c in sel if key in c]
                row.append(f"{fmt(mean(v), d)} / {fmt(max(v), d)}" if v else "-")
            out.append("| " + " | ".join(row) + " |")
    out.append("\nThe cell of largest MSDM2 of each method:\n")
    out.append("| method | cell | MRMS % | Hausdorff % | MSDM2 |")
    out.append("|---|---|---|---|---|")
    for m in methods:
        top = max((c for c in cells if c["method"] == m and "msdm2" in c),
                  key=lambda c: c["msdm2"], default=None)
        if top is not None:
            out.append(f"| {m} | {top['id']} | "
                       f"{fmt(top.get('mrms_percent', float('nan')), 4)} | "
                       f"{fmt(top.get('hausdorff_percent', float('nan')))} | "
                       f"{fmt(top['msdm2'])} |")
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
