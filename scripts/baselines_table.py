#!/usr/bin/env python3
"""The tables of docs/baselines.md and docs/safety.md from a `conav sweep` folder of variants
(docs/baselines.yaml, docs/robustness.yaml, docs/movers.yaml).

Reads DIR/sweep.csv and each cell's trials.csv; writes one Markdown row per cell: the variant axes, outcome
counts with Wilson 95 % intervals, the closest approach, the trials' largest force (mean and peak of trials.csv's
max_force, in command units), the share of steps whose command was replaced (supervised_steps / steps) and,
where the trials.csv holds them (the per-trial metrics), RMS force (N), conflict fraction, override fraction and
the mean intent latency (s, over the trials that have one), then the cell's wall time (s).

Usage: baselines_table.py DIR > table.md
"""
import csv
import math
import os
import sys


def wilson(k, n, z=1.959963984540054):
    """Wilson score 95 % interval of k successes in n trials, as (low, high)."""
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def rate(k, n):
    lo, hi = wilson(k, n)
    digits = 1 if hi < 0.1 else 0  # 0 of 1000 is [0–0.4 %], not [0–0 %]
    return f"{k} [{100 * lo:.{digits}f}–{100 * hi:.{digits}f} %]"


def mean(xs):
    xs = [x for x in xs if not math.isnan(x)]
    return sum(xs) / len(xs) if xs else float("nan")


METRICS = ("force_rms_n", "conflict_fraction", "override_fraction", "intent_latency_s")


def cell_figures(path):
    rows = list(csv.DictReader(open(path)))
    f = lambda r, k: float(r[k]) if r.get(k, "") not in ("", None) else float("nan")
    out = {
        "max_force_mean": mean([f(r, "max_force") for r in rows]),
        "max_force_peak": max([f(r, "max_force") for r in rows] or [float("nan")]),
        "replaced": sum(f(r, "supervised_steps") for r in rows) / max(1.0, sum(f(r, "steps") for r in rows)),
    }
    for key in METRICS:
        if rows and key in rows[0]:
            out[key] = mean([f(r, key) for r in rows])
    return out


def main():
    d = sys.argv[1]
    with open(os.path.join(d, "sweep.csv")) as f:
        reader = csv.DictReader(f)
        header, rows = reader.fieldnames, list(reader)
    # The variant axes stand between `dir` and the cell's own plant and condition columns; an axis named
    # `plant` is the plant column itself.
    axes = [k for k in header[2:header.index("condition")] if k != "plant"]
    extra = None
    lines = []
    for r in rows:
        if not r.get("trials"):
            continue
        n = int(r["trials"])
        fig = cell_figures(os.path.join(d, r["dir"], "trials.csv"))
        if extra is None:
            extra = [k for k in METRICS if k in fig]
        cells = [r[a] for a in axes] + [r["plant"], r["condition"], str(n), rate(int(r["reached"]), n),
                                         rate(int(r["collisions"]), n), rate(int(r["timeouts"]), n),
                                         r["closest_approach_m"][:5], f"{fig['max_force_mean']:.2f}",
                                         f"{fig['max_force_peak']:.2f}", f"{100 * fig['replaced']:.1f}"]
        cells += [f"{fig[k]:.3f}" for k in extra]
        cells.append(r.get("elapsed_s", ""))
        lines.append("| " + " | ".join(cells) + " |")
    names = {"force_rms_n": "RMS force (N)", "conflict_fraction": "conflict (time share)",
             "override_fraction": "overridden (time share)", "intent_latency_s": "intent latency (s)"}
    head = axes + ["plant", "condition", "trials", "reached", "collided", "timed out", "closest (m)",
                   "max force, mean", "max force, peak", "steps replaced (%)"] + [names[k] for k in extra or []] + \
        ["wall (s)"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
