#!/usr/bin/python3
"""Plots of Magic Formula results (python3-matplotlib), reusable as a module.

    plot_mf.py fit REPORT_DIR          measured vs fitted curves of `beamtire mf-fit --report`
    plot_mf.py curves CURVES.csv OUTDIR  F_y(alpha), F_x(kappa), M_z(alpha) of `beamtire mf-curves`
                                       (one line per tyre file, pressure and load)

As a module: plot_fit(report_dir) and plot_curves(csv_path, out_dir) return the PNG paths.
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = []
    for r in rows:
        d = {}
        for k, v in r.items():
            try:
                d[k] = float(v) if v != "" else math.nan
            except (TypeError, ValueError):
                d[k] = v
        out.append(d)
    return out


def _levels(values, rel=0.05):
    """Groups sorted values into levels within rel of each other; returns level of each value."""
    s = sorted(set(values))
    starts = []
    for v in s:
        if not starts or v > starts[-1] * (1 + rel) + 1e-12:
            starts.append(v)

    def level(v):
        i = 0
        while i + 1 < len(starts) and v >= starts[i + 1]:
            i += 1
        return i

    return starts, level


def _save(fig, path):
    fig.tight_layout()
    tmp = path + ".partial.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)
    return path


def plot_fit(report_dir):
    """One PNG per channel: measured points and fitted curve against the channel's slip,
    pure-slip rows, one colour per load level (first camber and pressure level)."""
    rows = read_csv(os.path.join(report_dir, "fit_points.csv"))
    pngs = []
    spec = [("Fx_N", "Fx_fit_N", "kappa", "alpha_rad", "F_x (N)", "kappa (-)"),
            ("Fy_N", "Fy_fit_N", "alpha_rad", "kappa", "F_y (N)", "alpha (rad)"),
            ("Mz_Nm", "Mz_fit_Nm", "alpha_rad", "kappa", "M_z (N m)", "alpha (rad)"),
            ("Mx_Nm", "Mx_fit_Nm", "alpha_rad", "kappa", "M_x (N m)", "alpha (rad)")]
    for meas, fit, x, other, ylabel, xlabel in spec:
        pure = [r for r in rows if not math.isnan(r.get(meas, math.nan)) and abs(r[other]) <= 1e-3]
        if not pure:
            continue
        g0 = min((r["gamma_rad"] for r in pure), key=abs)
        p0 = sorted(r["p_Pa"] for r in pure)[len(pure) // 2]
        sel = [r for r in pure if abs(r["gamma_rad"] - g0) <= 1e-3 and abs(r["p_Pa"] - p0) <= 0.02 * p0]
        starts, level = _levels([r["Fz_N"] for r in sel])
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for i, _ in enumerate(starts):
            lv = sorted((r for r in sel if level(r["Fz_N"]) == i), key=lambda r: r[x])
            if not lv:
                continue
            fz = sum(r["Fz_N"] for r in lv) / len(lv)
            c = f"C{i % 10}"
            ax.plot([r[x] for r in lv], [r[meas] for r in lv], "o", ms=3, color=c, alpha=0.6)
            ax.plot([r[x] for r in lv], [r[fit] for r in lv], "-", color=c, label=f"F_z = {fz:.0f} N")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(f"{meas}: measured (points), fitted (lines); gamma {g0:.3g} rad, p {p0:.4g} Pa",
                     fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        pngs.append(_save(fig, os.path.join(report_dir, f"fit_{meas}.png")))
    return pngs


def plot_curves(csv_path, out_dir):
    """F_y(alpha), F_x(kappa), M_z(alpha) from an mf-curves CSV: one line per (tyre,
    pressure, load, fixed other slip); columns tyre, p_Pa, Fz_N, sweep and the mf-eval columns."""
    rows = read_csv(csv_path)
    os.makedirs(out_dir, exist_ok=True)
    pngs = []
    for sweep, x, ys in (("alpha", "alpha_rad", (("Fy_N", "F_y (N)"), ("Mz_Nm", "M_z (N m)"))),
                         ("kappa", "kappa", (("Fx_N", "F_x (N)"),))):
        sel = [r for r in rows if r.get("sweep", sweep) == sweep]
        if not sel:
            continue
        # The other slip's fixed value (mf-curves --kappa / --alpha lists) is part of
        # the curve's key too.
        other = "kappa" if sweep == "alpha" else "alpha_rad"
        curves = defaultdict(list)
        for r in sel:
            curves[(r.get("tyre", ""), r["p_Pa"], r["Fz_N"], r[other])].append(r)
        several = len({k[3] for k in curves}) > 1
        for y, ylabel in ys:
            fig, ax = plt.subplots(figsize=(7, 4.5))
            # Colour: tyre and load; line style: pressure.
            tyre_load = sorted({(k[0], k[2]) for k in curves})
            pressures = sorted({k[1] for k in curves})
            styles = ["-", "--", ":", "-."]
            for key, pts in sorted(curves.items()):
                tyre, p, fz, fixed = key
                i = tyre_load.index((tyre, fz))
                ls = styles[pressures.index(p) % len(styles)]
                label = f"{tyre} {p / 1e3:.0f} kPa {fz:.0f} N"
                if several:
                    label += f" {other} {fixed:g}"
                    i = i * 7 + sorted({k[3] for k in curves}).index(fixed)
                ax.plot([r[x] for r in pts], [r[y] for r in pts], ls, color=f"C{i % 10}",
                        label=label)
            ax.set_xlabel("alpha (rad)" if sweep == "alpha" else "kappa (-)")
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
            pngs.append(_save(fig, os.path.join(out_dir, f"curves_{y}.png")))
    return pngs


def main(argv):
    if len(argv) >= 3 and argv[1] == "fit":
        out = plot_fit(argv[2])
    elif len(argv) >= 4 and argv[1] == "curves":
        out = plot_curves(argv[2], argv[3])
    else:
        print(__doc__, file=sys.stderr)
        return 2
    for p in out:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
