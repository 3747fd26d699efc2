#!/usr/bin/env python3
"""Draws the results of a `beamtire sweep` against its axes.

    python3 scripts/plot_sweep.py SWEEP_DIR --out DIR

Reads SWEEP_DIR/sweep.csv (the columns between `case` and `status` are the swept keys)
and writes into DIR:
  - one PNG per result column (and wall_time_s), named after the column: the result
    against the first swept key, one line per combination of the other keys' values;
  - overview.png: the main results on one page.
A key whose values are not all numbers (a friction law, say) is drawn as categories.
Failed cases have no results and leave gaps; they are listed on stdout.
Exit status: 0 done, 2 bad input (no sweep.csv, no cases).
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Results drawn on the overview page, when present.
OVERVIEW = ["Fx_absmax_N", "Fz_max_N", "Fx_final_N", "Fy_final_N", "omega_final_radps",
            "slip_final", "sinkage_mean_m", "wall_time_s", "evaluations_per_step"]
NOT_RESULTS = {"case", "status", "message", "worker"}


def number(text):
    try:
        v = float(text)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def read_sweep(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or "case" not in rows[0] or "status" not in rows[0]:
        raise ValueError(f"{path}: not a sweep.csv (no case / status columns)")
    head = rows[0]
    keys = head[head.index("case") + 1:head.index("status")]
    results = [c for c in head[head.index("status") + 1:] if c not in NOT_RESULTS]
    cases = [dict(zip(head, r)) for r in rows[1:] if len(r) == len(head)]
    if not cases:
        raise ValueError(f"{path}: no cases")
    return keys, results, cases


def axis_values(cases, key):
    """The distinct values of a key in case order, and whether all are numbers."""
    seen = []
    for c in cases:
        if c[key] not in seen:
            seen.append(c[key])
    numeric = all(number(v) is not None for v in seen)
    if numeric:
        seen.sort(key=float)
    return seen, numeric


def draw(ax, cases, keys, column):
    """One result against the first key, a line per combination of the others."""
    if not keys:
        xs = [int(c["case"]) for c in cases]
        ys = [number(c[column]) for c in cases]
        ax.plot(xs, [y if y is not None else math.nan for y in ys], "o-")
        ax.set_xlabel("case")
        ax.set_ylabel(column)
        return
    x_key, others = keys[0], keys[1:]
    x_vals, x_numeric = axis_values(cases, x_key)
    pos = {v: (float(v) if x_numeric else i) for i, v in enumerate(x_vals)}
    groups = {}
    for c in cases:
        groups.setdefault(tuple(c[k] for k in others), []).append(c)
    for label, members in groups.items():
        members.sort(key=lambda c: pos[c[x_key]])
        xs = [pos[c[x_key]] for c in members]
        ys = [number(c[column]) for c in members]
        name = ", ".join(f"{k} = {v}" for k, v in zip(others, label)) if others else None
        ax.plot(xs, [y if y is not None else math.nan for y in ys], "o-", label=name)
    if not x_numeric:
        ax.set_xticks(range(len(x_vals)))
        ax.set_xticklabels(x_vals)
    ax.set_xlabel(x_key)
    ax.set_ylabel(column)
    ax.grid(True, alpha=0.3)
    if others and len(groups) <= 12:
        ax.legend(fontsize="small")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("sweep_dir", help="output folder of `beamtire sweep` (holds sweep.csv)")
    p.add_argument("--out", required=True, help="folder for the PNG files")
    a = p.parse_args(argv)
    path = os.path.join(a.sweep_dir, "sweep.csv")
    if not os.path.isfile(path):
        print(f"plot_sweep: error: {path}: no such file (is {a.sweep_dir} a sweep folder?)",
              file=sys.stderr)
        return 2
    try:
        keys, results, cases = read_sweep(path)
    except ValueError as e:
        print(f"plot_sweep: error: {e}", file=sys.stderr)
        return 2
    failed = [c for c in cases if c["status"] != "completed"]
    for c in failed:
        print(f"plot_sweep: case {c['case']} failed, no results: {c['message']}")
    drawable = [col for col in results if any(number(c[col]) is not None for c in cases)]
    os.makedirs(a.out, exist_ok=True)
    written = []
    for col in drawable:
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        draw(ax, cases, keys, col)
        ax.set_title(f"{col} ({os.path.basename(os.path.normpath(a.sweep_dir))})")
        fig.tight_layout()
        out = os.path.join(a.out, f"{col}.png")
        fig.savefig(out, dpi=110)
        plt.close(fig)
        written.append(out)
    page = [c for c in OVERVIEW if c in drawable]
    if page:
        n = len(page)
        cols = 3 if n > 4 else 2 if n > 1 else 1
        nrows = (n + cols - 1) // cols
        fig, axes = plt.subplots(nrows, cols, figsize=(5.0 * cols, 3.6 * nrows), squeeze=False)
        for ax, col in zip(axes.flat, page):
            draw(ax, cases, keys, col)
        for ax in list(axes.flat)[n:]:
            ax.set_visible(False)
        fig.suptitle(f"sweep {a.sweep_dir}: {len(cases)} cases, {len(failed)} failed")
        fig.tight_layout()
        out = os.path.join(a.out, "overview.png")
        fig.savefig(out, dpi=90)
        plt.close(fig)
        written.append(out)
    print(f"plot_sweep: {len(written)} plots in {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
