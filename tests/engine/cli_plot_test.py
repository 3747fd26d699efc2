#!/usr/bin/env python3
"""`beamtire plot` on real example outputs: every plot is produced, has the expected
size in pixels and is not blank (pixel variance, share of drawn pixels). The time
histories of a pull and of the lateral Magic Formula run show the channels that vary
there (checked against hub.csv: a range above 0.5 % of the magnitude) and not the ones
that are constant; the contact pressure of a pull is a rolling step, not the start.

Also: soil plots from a hand-made hub.csv with sinkage_m and a soil_final.asc, a sweep
folder handed to plot_sweep.py (and a clear error when it is missing), and exit 2 for
a folder with nothing to plot.

usage: cli_plot_test.py BEAMTIRE_EXE SOURCE_DIR
"""
import csv
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib.image as mpimg
import numpy as np

EXE, SRC = sys.argv[1], sys.argv[2]
EX = os.path.join(SRC, "examples")
failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
        print("FAIL:", msg)


def sh(*args, env=None, expect=0):
    p = subprocess.run(list(args), capture_output=True, text=True, env=env)
    if p.returncode != expect:
        print(p.stdout, p.stderr)
        check(False, f"{' '.join(args)}: exit {p.returncode}, expected {expect}")
    return p


def check_png(path, width, height):
    """width, height: the size in pixels, or None for at least 600 x 400."""
    check(os.path.exists(path), f"{path} not written")
    if not os.path.exists(path):
        return
    img = mpimg.imread(path)
    if width is None:
        check(img.shape[1] >= 600 and img.shape[0] >= 400,
              f"{path}: {img.shape[1]} x {img.shape[0]} px, expected at least 600 x 400")
    else:
        check(img.shape[1] == width and img.shape[0] == height,
              f"{path}: {img.shape[1]} x {img.shape[0]} px, expected {width} x {height}")
    grey = img[:, :, :3].mean(axis=2)
    drawn = (grey < 0.9).mean()
    # Axes, ticks and text are black or grey; the data are drawn in colour.
    rgb = img[:, :, :3]
    colour = (rgb.max(axis=2) - rgb.min(axis=2) > 0.25).mean()
    check(grey.var() > 1e-3 and drawn > 0.01 and colour > 0.002,
          f"{path}: blank (variance {grey.var():.2e}, {100 * drawn:.1f} % drawn, "
          f"{100 * colour:.2f} % in colour)")
    print(f"{os.path.basename(path)}: {img.shape[1]} x {img.shape[0]} px, variance "
          f"{grey.var():.3f}, {100 * drawn:.1f} % drawn, {100 * colour:.2f} % in colour")


def reported(stdout, what):
    """The columns on the script's '  what: a b c' line."""
    for line in stdout.splitlines():
        if line.startswith(f"  {what}: "):
            return line.split(":", 1)[1].split()
    check(False, f"no '{what}:' line in: {stdout}")
    return []


def hub_columns(out):
    with open(os.path.join(out, "hub.csv")) as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(rows[0])}


def check_channels(name, stdout, hub, must_draw, must_not_draw):
    drawn, const = reported(stdout, "drawn"), reported(stdout, "constant")
    for col in must_draw:
        check(col in drawn, f"{name}: {col} not drawn (drawn: {drawn})")
    for col in must_not_draw:
        check(col not in drawn and col in const, f"{name}: {col} drawn or not listed constant")
    check(not set(drawn) & set(const), f"{name}: drawn and constant overlap")
    # Against the data: what is drawn varies by more than 0.5 % of its magnitude.
    for col in drawn:
        v = hub[col]
        check(np.ptp(v) > 0.005 * np.abs(v).max(), f"{name}: {col} drawn but flat: {np.ptp(v)}")


with tempfile.TemporaryDirectory() as tmp:
    # A run with element output: time history and the contact pressure map.
    out = os.path.join(tmp, "pull")
    sh(EXE, "run", os.path.join(EX, "pull.toml"), "--out", out, "--no-progress",
       "--set", "scenario.duration_s=0.2", "--set", "output.elements=true")
    pngs = os.path.join(tmp, "pull_png")
    p = sh(EXE, "plot", out, "--out", pngs)
    check_png(os.path.join(pngs, "time_history.png"), None, None)
    check_png(os.path.join(pngs, "contact_pressure.png"), 1200, 550)
    check(not os.path.exists(os.path.join(pngs, "sinkage.png")), "no sinkage plot on rigid ground")
    # Towed from standstill at a fixed height: F_x, the slip and the spin-up vary; the
    # lateral loads, the slip angle, v_x (prescribed) and z (fixed) do not.
    check_channels("pull", p.stdout, hub_columns(out), ["Fx_N", "slip", "omega_radps"],
                   ["Fy_N", "Mz_Nm", "slip_angle_rad", "vx_mps", "vy_mps", "z_m"])
    # The pressure is of a rolling step (elements every 10 steps of 1 ms: 0 ... 200), in
    # the second half of the run, not the standstill of step 0.
    step = reported(p.stdout, "step")
    check(step and 100 <= int(step[0]) <= 200, f"pull: contact pressure at step {step}")

    # The lateral Magic Formula run: side force, aligning moment, slip angle and the
    # acceleration vary; the settled load and height do not.
    out = os.path.join(tmp, "mf_lateral")
    sh(EXE, "run", os.path.join(EX, "mf_lateral.toml"), "--out", out, "--no-progress",
       "--set", "scenario.duration_s=2.0")
    p = sh(EXE, "plot", out)
    check_png(os.path.join(out, "time_history.png"), None, None)
    check_channels("mf_lateral", p.stdout, hub_columns(out),
                   ["Fx_N", "Fy_N", "Mz_Nm", "slip_angle_rad", "vx_mps", "omega_radps"],
                   ["Fz_N", "vy_mps", "z_m"])

    # A slip sweep: all laws on each panel (default: PNGs beside the outputs).
    out = os.path.join(tmp, "slip")
    sh(EXE, "slip-sweep", os.path.join(EX, "slip_sweep.toml"), "--out", out,
       "--set", "slip_sweep.kappa_points=3", "--set", "slip_sweep.alpha_points=3",
       "--set", "slip_sweep.settle_m=0.15", "--set", "slip_sweep.average_m=0.05")
    sh(EXE, "plot", out)
    check_png(os.path.join(out, "slip_sweep.png"), 1500, 500)

    # Magic Formula curves.
    mf_csv = os.path.join(tmp, "mf", "fy.csv")
    os.makedirs(os.path.dirname(mf_csv))
    sh(EXE, "mf-curves", os.path.join(EX, "tir", "MagicFormula62_Parameters.tir"), "-o", mf_csv,
       "--sweep", "alpha", "-n", "41")
    sh(EXE, "plot", mf_csv)
    check_png(os.path.join(tmp, "mf", "mf_curves.png"), 1500, 500)

    # Soil: a hand-made hub.csv with sinkage_m and a rut in soil_final.asc.
    soil = os.path.join(tmp, "soil")
    os.makedirs(soil)
    shutil.copy(os.path.join(tmp, "pull", "hub.csv"), os.path.join(soil, "hub.csv"))
    with open(os.path.join(soil, "hub.csv")) as f:
        lines = f.read().splitlines()
    with open(os.path.join(soil, "hub.csv"), "w") as f:
        f.write(lines[0] + ",sinkage_m\n")
        for k, ln in enumerate(lines[1:]):
            f.write(f"{ln},{0.03 * (1 - np.exp(-k / 40.0)):.6f}\n")
    nx, ny, cs = 80, 30, 0.01
    y = -0.15 + cs * (np.arange(ny) + 0.5)
    x = cs * (np.arange(nx) + 0.5)
    z = np.zeros((ny, nx))
    rut = (np.abs(y) < 0.1)[:, None] & (x > 0.1)[None, :]
    z[rut] = np.broadcast_to(-0.02 * (1 - (y[:, None] / 0.1) ** 2), z.shape)[rut]
    with open(os.path.join(soil, "soil_final.asc"), "w") as f:
        f.write(f"ncols {nx}\nnrows {ny}\nxllcorner 0\nyllcorner -0.15\ncellsize {cs}\n"
                "NODATA_value -9999\n")
        for row in z[::-1]:  # north to south
            f.write(" ".join(f"{v:.5f}" for v in row) + "\n")
    sh(EXE, "plot", soil)
    check_png(os.path.join(soil, "sinkage.png"), 800, 400)
    check_png(os.path.join(soil, "rut_profile.png"), 800, 700)
    check_png(os.path.join(soil, "time_history.png"), None, None)

    # A sweep folder goes to scripts/plot_sweep.py SWEEP_DIR --out DIR.
    sweep = os.path.join(tmp, "sweep")
    os.makedirs(sweep)
    open(os.path.join(sweep, "sweep.csv"), "w").write("case,status\n0,ok\n")
    fake = os.path.join(tmp, "scripts")
    os.makedirs(fake)
    with open(os.path.join(fake, "plot_sweep.py"), "w") as f:
        f.write("import sys\nopen(sys.argv[1] + '/called.txt', 'w').write(' '.join(sys.argv[1:]))\n")
    env = dict(os.environ, BEAMTIRE_SCRIPTS_DIR=fake)
    sh(EXE, "plot", sweep, "--out", os.path.join(tmp, "sweep_png"), env=env)
    called = os.path.join(sweep, "called.txt")
    check(os.path.exists(called) and
          open(called).read() == f"{sweep} --out {os.path.join(tmp, 'sweep_png')}",
          "plot_sweep.py called with SWEEP_DIR --out DIR")
    os.remove(os.path.join(fake, "plot_sweep.py"))
    p = sh(EXE, "plot", sweep, env=env, expect=2)
    check("plot_sweep.py not found" in p.stderr, f"missing plot_sweep.py: '{p.stderr.strip()}'")

    # Nothing to plot.
    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    p = sh(EXE, "plot", empty, expect=2)
    check("nothing to plot" in p.stderr, "empty folder: message")
    sh(EXE, "plot", os.path.join(tmp, "missing"), expect=2)

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("plots: all checks passed")
