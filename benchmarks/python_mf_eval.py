#!/usr/bin/env python3
"""Points per second of beamtire.MagicFormula.evaluate on an N x N grid (default 1000 x
1000: load against slip angle, with a longitudinal slip and camber that vary along the
grid), through the batch path (mf-eval's) and, for reference, one point at a time.

The evaluation runs on one thread, so CPU time is the time of one core; run it pinned to
one core on an otherwise quiet machine and note the machine, e.g.

    PYTHONPATH=build/python taskset -c 1 /usr/bin/python3 benchmarks/python_mf_eval.py \\
        --machine "2-core VM, AMD EPYC 2.1 GHz, AVX2"

Prints, per formulation and path, the median over --repeat calls of CPU and wall time
and the points/s they give; the figure to compare with the target (>= 2 M points/s
per core) is the CPU one of the batch path with every output.
"""
import argparse
import pathlib
import platform
import statistics
import time

import numpy as np

import beamtire

SOURCE = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_TYRES = ["MagicFormula61_Parameters.tir", "MagicFormula62_Parameters.tir",
                 "MagicFormula52_Parameters.tir"]


def grid(tyre, n):
    """The evaluate() keyword arguments of an n x n grid (broadcast, not materialised)."""
    F0 = tyre.nominal_load_N
    Fz = np.linspace(0.2 * F0, 2.0 * F0, n)[:, None]
    alpha = np.linspace(-0.25, 0.25, n)[None, :]
    kappa = np.linspace(-0.2, 0.2, n)[:, None]
    gamma = np.linspace(-0.05, 0.05, n)[None, :]
    return dict(Fz=Fz, alpha=alpha, kappa=kappa, gamma=gamma, Vx=20.0)


def timed(call, repeat):
    """Median CPU and wall seconds of `repeat` calls."""
    cpu, wall = [], []
    for _ in range(repeat):
        c0, w0 = time.process_time(), time.perf_counter()
        call()
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    return statistics.median(cpu), statistics.median(wall)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("tyres", nargs="*", help="tyre property files (default: the MF 6.1, 6.2 "
                    "and 5.2 examples in examples/tir)")
    ap.add_argument("--n", type=int, default=1000, help="grid side (N x N points)")
    ap.add_argument("--repeat", type=int, default=3, help="calls per figure (median)")
    ap.add_argument("--outputs", nargs="+", default=None,
                    help="also time evaluate(outputs=[...]) with these columns")
    ap.add_argument("--no-point", action="store_true",
                    help="skip the one-point-at-a-time reference (batch=False)")
    ap.add_argument("--machine", default="(not given)", help="the machine, for the record")
    a = ap.parse_args()
    tyres = a.tyres or [SOURCE / "examples" / "tir" / t for t in DEFAULT_TYRES]
    points = a.n * a.n
    print(f"beamtire {beamtire.__version__}; {a.n} x {a.n} = {points} points; "
          f"machine: {a.machine}; {platform.machine()}, Python {platform.python_version()}")
    print(f"{'file':34} {'path':22} {'CPU s':>7} {'wall s':>7} {'M pts/s CPU':>12} "
          f"{'M pts/s wall':>13}")
    for path in tyres:
        tyre = beamtire.MagicFormula.load(path)
        kw = grid(tyre, a.n)
        cases = [("batch, all outputs", dict(kw))]
        if a.outputs:
            cases.append(("batch, " + ",".join(a.outputs), dict(kw, outputs=a.outputs)))
        if not a.no_point:
            cases.append(("one point at a time", dict(kw, batch=False)))
        for label, args in cases:
            cpu, wall = timed(lambda: tyre.evaluate(**args), a.repeat)
            print(f"{pathlib.Path(path).name:34} {label:22} {cpu:7.3f} {wall:7.3f} "
                  f"{points / cpu / 1e6:12.2f} {points / wall / 1e6:13.2f}")


if __name__ == "__main__":
    main()
