#!/usr/bin/python3
"""Steady-state skidpad: which tyre (and pressure) holds the car on the circle.

A car of mass m runs at speed V on a circle of radius R: lateral acceleration a_y =
V^2/R. A half-car (axle) model splits the lateral force between the axles by the
static weight distribution (steady state: no yaw acceleration) and gives each axle a
lateral load transfer dFz = m a_y h s / t (h centre-of-gravity height, t track, s the
axle's share of the roll stiffness; all load transfer elastic, roll centres at ground
level). Each axle's two tyres run at the same slip angle (no camber, no toe); the
slip angle is the one at which F_y(inner load) + F_y(outer load) carries the axle's
share. Curves come from `beamtire mf-curves` (steady-state Magic Formula of each .tir).

    python3 examples/skidpad.py examples/tir/MagicFormula61_Parameters.tir \
        examples/tir/MagicFormula62_Parameters.tir --pressure 200000,240000 \
        --radius 9.125 --speed 9 --out skidpad_out

Prints per tyre, pressure and axle the loads, slip angle and forces at the given speed,
and the highest speed (and a_y) before an axle saturates; writes skidpad.csv and, with
python3-matplotlib, one PNG per tyre with F_y(alpha) at the four wheel loads and the
operating points. Defaults: a Formula Student car (280 kg with driver).
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
G = 9.81


def curves(beamtire, tir, loads, pressure, n=301, alpha_max=0.3):
    """F_y(|alpha|) for alpha from 0 to -alpha_max (side force toward +y: a left-hand
    circle) at each load: {load: [(alpha_abs, Fy), ...]}."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "c.csv")
        cmd = [beamtire, "mf-curves", tir, "--sweep", "alpha", "--fz", ",".join(f"{x:.6g}" for x in loads),
               "--from", f"{-alpha_max}", "--to", "0", "-n", str(n), "-o", out]
        if pressure:
            cmd += ["--pressure", f"{pressure:.6g}"]
        subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
        res = {}
        with open(out, newline="") as f:
            for r in csv.DictReader(f):
                res.setdefault(float(r["Fz_N"]), []).append((-float(r["alpha_rad"]), float(r["Fy_N"])))
    for k in res:
        res[k].sort()
    return res


def axle_slip(beamtire, tir, pressure, fz_in, fz_out, fy_needed):
    """Slip angle (rad, magnitude) at which the axle's two tyres give fy_needed, or None
    when the axle saturates before; also the two forces and the axle's peak."""
    c = curves(beamtire, tir, [fz_in, fz_out], pressure)
    a_in, a_out = c[min(c, key=lambda k: abs(k - fz_in))], c[min(c, key=lambda k: abs(k - fz_out))]
    total = [(a, fi + fo, fi, fo) for (a, fi), (_, fo) in zip(a_in, a_out)]
    peak = max(t[1] for t in total)
    for (a0, s0, i0, o0), (a1, s1, i1, o1) in zip(total, total[1:]):
        if s0 <= fy_needed <= s1 and s1 > s0:
            u = (fy_needed - s0) / (s1 - s0)
            return a0 + u * (a1 - a0), i0 + u * (i1 - i0), o0 + u * (o1 - o0), peak
    return None, None, None, peak


def operating_point(args, tir, pressure, speed):
    ay = speed**2 / args.radius
    m, L = args.mass, args.wheelbase
    a = L * (1 - args.front_weight)  # CG to front axle
    b = L - a
    rows = []
    for axle, share_w, track, roll in (("front", b / L, args.track_front, args.roll_front),
                                       ("rear", a / L, args.track_rear, 1 - args.roll_front)):
        static = m * G * share_w / 2
        dfz = m * ay * args.cg_height * roll / track
        fy = m * ay * share_w
        fz_in, fz_out = static - dfz, static + dfz
        if fz_in <= 0:
            return ay, None
        alpha, fi, fo, peak = axle_slip(args.beamtire, tir, pressure, fz_in, fz_out, fy)
        rows.append(dict(axle=axle, Fz_inner_N=fz_in, Fz_outer_N=fz_out, Fy_axle_N=fy, alpha_deg=(
            math.degrees(alpha) if alpha is not None else math.nan), Fy_inner_N=fi, Fy_outer_N=fo,
            axle_peak_N=peak, utilisation=fy / peak))
        if alpha is None:
            return ay, None
    return ay, rows


def max_speed(args, tir, pressure):
    lo, hi = 1.0, 60.0
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        _, rows = operating_point(args, tir, pressure, mid)
        lo, hi = (mid, hi) if rows is not None else (lo, mid)
        if hi - lo < 1e-3:
            break
    return lo


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("tir", nargs="+", help=".tir files to compare")
    p.add_argument("--pressure", default="", help="inflation pressures in Pa, comma separated (default: file's)")
    p.add_argument("--radius", type=float, default=9.125, help="path radius (m); FS skidpad 9.125")
    p.add_argument("--speed", type=float, default=9.0, help="speed (m/s)")
    p.add_argument("--mass", type=float, default=280.0, help="car mass with driver (kg)")
    p.add_argument("--wheelbase", type=float, default=1.53, help="(m)")
    p.add_argument("--front-weight", type=float, default=0.47, help="static front weight fraction")
    p.add_argument("--cg-height", type=float, default=0.28, help="(m)")
    p.add_argument("--track-front", type=float, default=1.22, help="(m)")
    p.add_argument("--track-rear", type=float, default=1.18, help="(m)")
    p.add_argument("--roll-front", type=float, default=0.5, help="front share of roll stiffness")
    p.add_argument("--beamtire", default=os.path.join(REPO, "build", "bin", "beamtire"))
    p.add_argument("--out", default="skidpad_out", help="output directory")
    args = p.parse_args()
    pressures = [float(x) for x in args.pressure.split(",") if x] or [0.0]
    os.makedirs(args.out, exist_ok=True)
    table = []
    for tir in args.tir:
        for pr in pressures:
            ay, rows = operating_point(args, tir, pr, args.speed)
            vmax = max_speed(args, tir, pr)
            name = os.path.basename(tir)
            label = f"{name} at {pr / 1e3:.0f} kPa" if pr else f"{name} at the file's pressure"
            print(f"{label}: a_y = {ay:.2f} m/s^2 ({ay / G:.2f} g) at {args.speed} m/s; "
                  f"max speed {vmax:.2f} m/s, a_y {vmax**2 / args.radius / G:.2f} g")
            for r in rows or []:
                print(f"  {r['axle']:5s}: Fz {r['Fz_inner_N']:.0f}/{r['Fz_outer_N']:.0f} N, "
                      f"alpha {r['alpha_deg']:.2f} deg, Fy {r['Fy_inner_N']:.0f} + {r['Fy_outer_N']:.0f} N, "
                      f"{100 * r['utilisation']:.0f} % of the axle's peak")
                table.append(dict(tyre=name, p_Pa=pr, speed_mps=args.speed, ay_mps2=ay,
                                  max_speed_mps=vmax, **r))
            if rows is None:
                print("  saturated: the tyres cannot hold this speed on this radius")
                table.append(dict(tyre=name, p_Pa=pr, speed_mps=args.speed, ay_mps2=ay, max_speed_mps=vmax,
                                  axle="saturated"))
            plot(args, tir, pr, rows, os.path.join(args.out, f"skidpad_{name}_{int(pr)}.png"))
    keys = ["tyre", "p_Pa", "speed_mps", "ay_mps2", "max_speed_mps", "axle", "Fz_inner_N", "Fz_outer_N",
            "Fy_axle_N", "alpha_deg", "Fy_inner_N", "Fy_outer_N", "axle_peak_N", "utilisation"]
    path = os.path.join(args.out, "skidpad.csv")
    with open(path + ".partial", "w", newline="") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        for r in table:
            w.writerow(r)
    os.replace(path + ".partial", path)
    print(f"-> {path}")


def plot(args, tir, pressure, rows, png):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    if not rows:
        return
    loads = [r[k] for r in rows for k in ("Fz_inner_N", "Fz_outer_N")]
    c = curves(args.beamtire, tir, loads, pressure)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for i, (fz, pts) in enumerate(sorted(c.items())):
        ax.plot([math.degrees(a) for a, _ in pts], [f for _, f in pts], color=f"C{i}", label=f"F_z = {fz:.0f} N")
    for r in rows:
        for k in ("inner", "outer"):
            ax.plot(r["alpha_deg"], r[f"Fy_{k}_N"], "ko", ms=4)
            ax.annotate(f"{r['axle']} {k}", (r["alpha_deg"], r[f"Fy_{k}_N"]), fontsize=7,
                        textcoords="offset points", xytext=(4, -10))
    ax.set_xlabel("|alpha| (deg)")
    ax.set_ylabel("F_y (N)")
    ax.set_title(f"{os.path.basename(tir)}: skidpad R = {args.radius} m, V = {args.speed} m/s", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
