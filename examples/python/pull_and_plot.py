#!/usr/bin/env python3
"""Tow the beam tyre at 0.5 m/s from standstill (examples/pull.toml) and plot the spin
rate omega and the longitudinal force F_x against time, stepping the run from Python.

    PYTHONPATH=build/python python3 examples/python/pull_and_plot.py [-o pull.png]
"""
import argparse
import tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt
import numpy as np

import beamtire

HERE = Path(__file__).resolve().parent


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default=HERE.parent / "pull.toml")
    ap.add_argument("-o", "--output", default="pull.png", help="plot file (PNG, PDF, SVG)")
    ap.add_argument("--set", action="append", default=[], metavar="section.key=value",
                    help="override a scenario key, as `beamtire run --set`")
    ap.add_argument("--threads", type=int, default=1, help="OpenMP threads (0: all cores)")
    args = ap.parse_args()

    overrides = {}
    for s in args.set:
        key, _, value = s.partition("=")
        try:  # a TOML value (number, boolean, quoted string), else the text
            overrides[key] = tomllib.loads(f"v = {value}")["v"]
        except tomllib.TOMLDecodeError:
            overrides[key] = value
    sim = beamtire.Simulation(beamtire.Scenario.load(args.scenario, set=overrides),
                              threads=args.threads)
    t, omega, Fx = [sim.t], [sim.hub["omega_radps"]], [sim.hub["Fx_N"]]
    while not sim.done:
        sim.step()
        hub = sim.hub
        t.append(hub["t_s"])
        omega.append(hub["omega_radps"])
        Fx.append(hub["Fx_N"])
    t, omega, Fx = map(np.asarray, (t, omega, Fx))

    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5))
    a.plot(t, omega, color="C0")
    a.set_ylabel("spin rate ω (rad/s)")
    a.set_title(f"{sim.tyre} tyre towed at {sim.hub['vx_mps']:.2g} m/s ({Path(args.scenario).name})")
    b.plot(t, Fx, color="C3")
    b.set_ylabel("longitudinal force $F_x$ (N), TYDEX W")
    b.set_xlabel("time t (s)")
    for ax in (a, b):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"{len(t) - 1} steps to t = {t[-1]:g} s: final omega {omega[-1]:.6g} rad/s, "
          f"Fx {Fx[-1]:.6g} N -> {args.output}")


if __name__ == "__main__":
    main()
