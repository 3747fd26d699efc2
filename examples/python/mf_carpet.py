#!/usr/bin/env python3
"""Lateral force carpet F_y(alpha, F_z) of a Magic Formula tyre from one vectorised
call (pure side slip, no camber), plotted as curves over slip angle, one per load.

    PYTHONPATH=build/python python3 examples/python/mf_carpet.py [TYRE.tir] [-o carpet.png]
"""
import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt
import numpy as np

import beamtire

HERE = Path(__file__).resolve().parent


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("tir", nargs="?", default=HERE.parent / "tir/MagicFormula61_Parameters.tir")
    ap.add_argument("-o", "--output", default="mf_carpet.png", help="plot file")
    ap.add_argument("--vx", type=float, default=16.7, help="forward speed (m/s)")
    ap.add_argument("--alpha-max-deg", type=float, default=15.0, help="largest slip angle (deg)")
    ap.add_argument("--loads", type=int, default=6, help="number of loads up to 2 FNOMIN")
    args = ap.parse_args()

    tyre = beamtire.MagicFormula.load(args.tir)
    alpha_deg = np.linspace(-args.alpha_max_deg, args.alpha_max_deg, 121)
    # Loads from a quarter of the file's nominal load to twice it.
    Fz = np.linspace(0.25, 2.0, args.loads) * tyre.nominal_load_N
    # One call for the whole carpet: loads down the rows, slip angles along the columns.
    r = tyre.evaluate(Fz=Fz[:, None], alpha=np.radians(alpha_deg)[None, :], Vx=args.vx)
    Fy = r["Fy_N"]

    fig, ax = plt.subplots(figsize=(7, 5))
    for k, load in enumerate(Fz):
        ax.plot(alpha_deg, Fy[k] / 1e3, label=f"$F_z$ = {load / 1e3:.1f} kN")
    ax.set_xlabel("slip angle α (deg)")
    ax.set_ylabel("lateral force $F_y$ (kN), ISO-W")
    ax.set_title(f"{Path(args.tir).name} ({tyre.format}), $V_x$ = {args.vx:g} m/s")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    peak = np.abs(Fy).max(axis=1)
    print(f"{Fy.size} points in one call; peak |Fy| per load (N): "
          + ", ".join(f"{p:.0f}" for p in peak) + f" -> {args.output}")


if __name__ == "__main__":
    main()
