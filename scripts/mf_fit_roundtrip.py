#!/usr/bin/python3
"""Round trip of `beamtire mf-fit` on a .tir file: generate measured-like data from it
(mf-eval on a flat-track style grid: pure kappa and alpha sweeps at 0.5/1/1.5 FNOMIN,
cambers 0 and 0.06 rad, for 6.x files two pressures; combined kappa sweeps at three slip
angles; normal noise of 1.5 % of each value, seeded), fit it from generic start values
(no --start) or from the file itself (--from-file), and print the RMS of the fitted
minus the generating curves per channel, in % of the channel's peak.

    python3 scripts/mf_fit_roundtrip.py examples/tir/MagicFormula61_Parameters.tir 61
"""
import csv
import math
import os
import random
import re
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BEAMTIRE = os.path.join(REPO, "build", "bin", "beamtire")


def value(tir, key):
    for line in open(tir, encoding="latin-1"):
        m = re.match(rf"\s*{key}\s*=\s*([-+0-9.eE]+)", line)
        if m:
            return float(m.group(1))
    return None


def mf_eval(tir, grid, d):
    gpath, opath = os.path.join(d, "grid.csv"), os.path.join(d, "eval.csv")
    with open(gpath, "w") as f:
        f.write("Fz_N,kappa,alpha_rad,gamma_rad,phit_1pm,Vx_mps,p_Pa,omega_radps\n")
        for r in grid:
            f.write(",".join(repr(x) for x in r) + "\n")
    subprocess.run([BEAMTIRE, "mf-eval", tir, "-i", gpath, "-o", opath], check=True,
                   stderr=subprocess.DEVNULL)
    with open(opath, newline="") as f:
        return list(csv.DictReader(f))


def main():
    tir, version = sys.argv[1], sys.argv[2]
    from_file = "--from-file" in sys.argv
    fz0 = value(tir, "FNOMIN")
    vx = value(tir, "LONGVL") or 16.7
    nom = value(tir, "NOMPRES") or 0.0
    pressures = [nom, 0.85 * nom] if version != "52" and nom else [nom]
    # Inside the file's validity ranges (measured data lies inside them).
    def rng_of(lo_key, hi_key, lo, hi):
        lo_f, hi_f = value(tir, lo_key), value(tir, hi_key)
        return max(lo, lo_f) if lo_f is not None else lo, min(hi, hi_f) if hi_f is not None else hi

    k_lo, k_hi = rng_of("KPUMIN", "KPUMAX", -0.24, 0.24)
    a_lo, a_hi = rng_of("ALPMIN", "ALPMAX", -0.2, 0.2)
    z_lo, z_hi = rng_of("FZMIN", "FZMAX", 0.5 * fz0, 1.5 * fz0)
    g_hi = min(0.06, value(tir, "CAMMAX") or 0.06)
    loads = (z_lo, 0.5 * (z_lo + z_hi), z_hi)
    grid = []
    for p in pressures:
        for fz in loads:
            for g in (0.0, g_hi):
                grid += [(fz, k_lo + (k_hi - k_lo) * i / 16, 0.0, g, 0, vx, p, 0) for i in range(17)]
                grid += [(fz, 0.0, a_lo + (a_hi - a_lo) * i / 16, g, 0, vx, p, 0) for i in range(17)]
    for fz in loads:
        for a in (-0.08, 0.04, 0.1):
            grid += [(fz, k_lo + (k_hi - k_lo) * i / 10, a, 0.0, 0, vx, nom, 0) for i in range(11)
                     if abs(k_lo + (k_hi - k_lo) * i / 10) > 1e-9]
    rng = random.Random(12345)
    chans = ("Fx_N", "Fy_N", "Mz_Nm", "Mx_Nm")
    with tempfile.TemporaryDirectory() as d:
        truth = mf_eval(tir, grid, d)
        data = os.path.join(d, "data.csv")
        with open(data, "w") as f:
            f.write("Fz_N,kappa,alpha_rad,gamma_rad,p_Pa,Vx_mps," + ",".join(chans) + "\n")
            for r in truth:
                meas = [float(r[c]) * (1 + 0.015 * rng.gauss(0, 1)) for c in chans]
                f.write(",".join([r["Fz_N"], r["kappa"], r["alpha_rad"], r["gamma_rad"], r["p_Pa"], r["Vx_mps"]]
                                 + [repr(x) for x in meas]) + "\n")
        fitted = os.path.join(d, "fit.tir")
        cmd = [BEAMTIRE, "mf-fit", data, "--version", version, "--out", fitted]
        if from_file:
            cmd += ["--start", tir]
        subprocess.run(cmd, check=True, stderr=None if "-v" in sys.argv else subprocess.DEVNULL)
        fit = mf_eval(fitted, grid, d)
    print(f"{os.path.basename(tir)} (MF {version}), {len(grid)} points, start: "
          f"{'the file' if from_file else 'generic'}")
    for c in chans:
        e = [float(a[c]) - float(b[c]) for a, b in zip(fit, truth)]
        peak = max(abs(float(b[c])) for b in truth)
        if peak == 0.0:
            print(f"  {c}: zero in the file (not compared)")
            continue
        rms = math.sqrt(sum(x * x for x in e) / len(e))
        print(f"  {c}: RMS(fitted - generating) {rms:.4g} = {100 * rms / peak:.3f} % of peak {peak:.4g}")


if __name__ == "__main__":
    main()
