#!/usr/bin/env python3
"""The standard plots of a beamtire output, as PNG files (run by `beamtire plot`).

    plot_results.py OUT [--out DIR]     OUT: a run's output folder, a slip-sweep folder,
                                        or an mf-curves CSV file

Written into DIR (default: OUT, or the CSV's folder), each only when its data exist:
  time_history.png      F_z, z, omega, slip and F_x against time       (OUT/hub.csv)
  contact_pressure.png  contact-patch pressure at the step of peak load (OUT/elements.csv)
  sinkage.png           sinkage against time (deformable soil: hub.csv has sinkage_m)
  rut_profile.png       the rut left in the soil: along the track and across it
                        (OUT/soil_final.asc)
  slip_sweep.png        F_x(kappa), F_y(alpha), M_z(alpha), every friction law on each
                        panel (OUT/slip_sweep.csv)
  mf_curves.png         F_x, F_y, M_z of a `beamtire mf-curves` CSV against the swept
                        input, one curve per load
Titles name the scenario (run.json's description and file). Exit status: 0 done,
2 nothing to plot or unreadable input (the message names the file).
"""
import argparse
import csv
import json
import os
import sys
import textwrap

plt = np = PatchCollection = Rectangle = None  # imported by load_matplotlib()


def load_matplotlib():
    """Imported only when there is something to plot (the import takes ~1 s)."""
    global plt, np, PatchCollection, Rectangle
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
        from matplotlib.collections import PatchCollection
        from matplotlib.patches import Rectangle
    except ImportError as e:  # depends on the machine
        print(f"beamtire plot: {e}; install python3-matplotlib and python3-numpy "
              "(scripts/install-deps.sh)", file=sys.stderr)
        sys.exit(2)


DPI = 100


class InputError(Exception):
    pass


def read_table(path):
    """CSV with a header -> (columns dict of float arrays, string columns dict)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise InputError(f"{path}: empty file")
    head = rows[0]
    body = [r for r in rows[1:] if r]
    cols, text = {}, {}
    for k, name in enumerate(head):
        values = [r[k] if k < len(r) else "" for r in body]
        try:
            cols[name] = np.array([float(v) for v in values])
        except ValueError:
            text[name] = values
    return cols, text


def need(cols, path, *names):
    missing = [n for n in names if n not in cols]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)}")


def run_title(out_dir):
    """'description (scenario file)' from run.json, or the folder's name."""
    try:
        with open(os.path.join(out_dir, "run.json")) as f:
            run = json.load(f)
    except (OSError, ValueError):
        return os.path.basename(os.path.abspath(out_dir))
    desc = run.get("scenario", {}).get("scenario", {}).get("description", "")
    label = os.path.basename(str(run.get("scenario_file", "")))
    return f"{desc} ({label})" if desc else label or os.path.basename(out_dir)


def heading(title, what):
    """Figure title: the scenario (wrapped to the figure) and what the plot shows."""
    return "\n".join(textwrap.wrap(title, 80) + [what])


def save(fig, path, written):
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    written.append(path)


def plot_time_history(out_dir, dest, title, written):
    path = os.path.join(out_dir, "hub.csv")
    c, _ = read_table(path)
    need(c, path, "t_s", "Fz_N", "z_m", "omega_radps", "slip", "Fx_N")
    panels = [("Fz_N", "$F_z$ (N)", 1.0), ("z_m", "hub height $z$ (mm)", 1e3),
              ("omega_radps", r"spin rate $\omega$ (rad/s)", 1.0),
              ("slip", r"slip $\kappa$ (-)", 1.0), ("Fx_N", "$F_x$ (N)", 1.0)]
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 10), sharex=True)
    for ax, (col, label, scale) in zip(axes, panels):
        ax.plot(c["t_s"], scale * c[col], lw=1.2)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time $t$ (s)")
    fig.suptitle(heading(title, "hub forces (TYDEX W) and state against time"))
    fig.tight_layout()
    save(fig, os.path.join(dest, "time_history.png"), written)


def plot_sinkage(out_dir, dest, title, written):
    c, _ = read_table(os.path.join(out_dir, "hub.csv"))
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(c["t_s"], 1e3 * c["sinkage_m"], lw=1.2)
    ax.set_xlabel("time $t$ (s)")
    ax.set_ylabel("sinkage (mm)")
    ax.grid(True, alpha=0.3)
    fig.suptitle(heading(title, "sinkage against time"))
    fig.tight_layout()
    save(fig, os.path.join(dest, "sinkage.png"), written)


def plot_contact_pressure(out_dir, dest, title, written):
    path = os.path.join(out_dir, "elements.csv")
    names = ("step", "t_s", "px_W_m", "py_W_m", "Fz_W_N", "pressure_Pa", "in_contact")
    # Two passes holding one step at a time (a whole-net file can be gigabytes): the
    # written step whose elements carry the largest vertical force, then its rows.
    with open(path, newline="") as f:
        rows = csv.reader(f)
        head = next(rows, None)
        if head is None:
            raise InputError(f"{path}: empty file")
        col = {n: k for k, n in enumerate(head)}
        need(col, path, *names)
        ks, kf = col["step"], col["Fz_W_N"]
        load = {}
        try:
            for r in rows:
                if r:
                    load[r[ks]] = load.get(r[ks], 0.0) + float(r[kf])
        except (ValueError, IndexError):
            raise InputError(f"{path}:{rows.line_num}: not a number in column Fz_W_N")
    if not load:
        return
    best = max(load, key=load.get)
    sel = []
    with open(path, newline="") as f:
        rows = csv.reader(f)
        next(rows)
        for r in rows:
            if r and r[ks] == best and r[col["in_contact"]] == "1":
                sel.append([float(r[col[n]]) for n in ("t_s", "px_W_m", "py_W_m", "pressure_Pa")])
    if not sel:
        return
    sel = np.array(sel)
    t_best, x, y, p = sel[0, 0], sel[:, 1], sel[:, 2], sel[:, 3]
    w = p / p.sum()
    xc, yc = float((w * x).sum()), float((w * y).sum())
    dx, dy = 1e3 * (x - xc), 1e3 * (y - yc)
    fig, ax = plt.subplots(figsize=(8, 6))
    # Squares the size of the element spacing (from the contact points' spacing).
    sx = np.diff(np.unique(np.round(dx, 3)))
    sy = np.diff(np.unique(np.round(dy, 3)))
    hx = float(np.median(sx)) if sx.size else 5.0
    hy = float(np.median(sy)) if sy.size else hx
    rects = [Rectangle((xi - hx / 2, yi - hy / 2), hx, hy) for xi, yi in zip(dx, dy)]
    pc = PatchCollection(rects, cmap="viridis")
    pc.set_array(1e-3 * p)
    ax.add_collection(pc)
    ax.set_xlim(dx.min() - hx, dx.max() + hx)
    ax.set_ylim(dy.min() - hy, dy.max() + hy)
    ax.set_aspect("equal")
    fig.colorbar(pc, ax=ax, label="normal pressure (kPa)")
    ax.set_xlabel("$x_W - x_{cp}$ (mm)")
    ax.set_ylabel("$y_W - y_{cp}$ (mm)")
    fig.suptitle(heading(title, f"contact pressure at the peak load: step {best}, "
                             f"t = {t_best:g} s, {load[best]:.0f} N on {len(p)} elements"))
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, os.path.join(dest, "contact_pressure.png"), written)


def read_esri(path):
    """ESRI ASCII grid -> (x of columns, y of rows south to north, z[row, col])."""
    with open(path) as f:
        lines = f.read().split("\n")
    head = {}
    while lines and lines[0].split() and lines[0].split()[0][0].isalpha():
        k, v = lines.pop(0).split()[:2]
        head[k.lower()] = float(v)
    try:
        nc, nr, cs = int(head["ncols"]), int(head["nrows"]), head["cellsize"]
    except KeyError as e:
        raise InputError(f"{path}: header lacks {e}")
    z = np.array([[float(v) for v in ln.split()] for ln in lines if ln.split()])
    if z.shape != (nr, nc):
        raise InputError(f"{path}: {z.shape[0]} x {z.shape[1]} values, header says "
                         f"{nr} x {nc}")
    nodata = head.get("nodata_value")
    if nodata is not None:
        z[z == nodata] = np.nan
    # Cell centres; rows are stored north to south.
    x0 = head["xllcorner"] + cs / 2 if "xllcorner" in head else head["xllcenter"]
    y0 = head["yllcorner"] + cs / 2 if "yllcorner" in head else head["yllcenter"]
    return x0 + cs * np.arange(nc), y0 + cs * np.arange(nr), z[::-1, :]


def plot_rut(out_dir, dest, title, written):
    x, y, z = read_esri(os.path.join(out_dir, "soil_final.asc"))
    # Along the track: the deepest point of each cross-section; across it: the
    # section through the deepest point of the rut.
    deepest = np.nanargmin(z, axis=0)
    i_min, j_min = np.unravel_index(np.nanargmin(z), z.shape)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7))
    a1.plot(x, 1e3 * z[deepest, np.arange(z.shape[1])], lw=1.2, label="rut bottom")
    a1.plot(x, 1e3 * np.nanmax(z, axis=0), lw=1.0, ls="--", label="highest point of the section")
    a1.set_xlabel("$x$ (m)")
    a1.set_ylabel("soil surface $z$ (mm)")
    a1.set_title("along the track")
    a1.legend()
    a1.grid(True, alpha=0.3)
    a2.plot(y, 1e3 * z[:, j_min], lw=1.2)
    a2.set_xlabel("$y$ (m)")
    a2.set_ylabel("soil surface $z$ (mm)")
    a2.set_title(f"across the track at x = {x[j_min]:.3f} m (deepest point)")
    a2.grid(True, alpha=0.3)
    fig.suptitle(heading(title, "rut profile (soil_final.asc)"))
    fig.tight_layout()
    save(fig, os.path.join(dest, "rut_profile.png"), written)


def plot_slip_sweep(out_dir, dest, written):
    path = os.path.join(out_dir, "slip_sweep.csv")
    c, t = read_table(path)
    need(c, path, "kappa", "alpha_deg", "Fx_N", "Fy_N", "Fz_N", "Mz_Nm")
    if "sweep" not in t or "law" not in t:
        raise InputError(f"{path}: missing column(s) sweep, law")
    sweep, law = np.array(t["sweep"]), np.array(t["law"])
    laws = list(dict.fromkeys(law))
    fig, axes = plt.subplots(1, 3, figsize=(15, 5))
    spec = [("kappa", "kappa", "Fx_N", r"longitudinal slip $\kappa$ (-)", "$F_x$ (N)"),
            ("alpha", "alpha_deg", "Fy_N", r"slip angle $\alpha$ (deg)", "$F_y$ (N)"),
            ("alpha", "alpha_deg", "Mz_Nm", r"slip angle $\alpha$ (deg)", "$M_z$ (N m)")]
    for ax, (s, xcol, ycol, xl, yl) in zip(axes, spec):
        for name in laws:
            sel = (sweep == s) & (law == name)
            if sel.any():
                ax.plot(c[xcol][sel], c[ycol][sel], "o-", ms=3, lw=1.2, label=name)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.grid(True, alpha=0.3)
        ax.legend(title="friction law")
    fz = float(np.mean(c["Fz_N"])) if c["Fz_N"].size else 0.0
    name = os.path.basename(os.path.abspath(out_dir))
    fig.suptitle(f"Steady-state slip sweep ({name}/slip_sweep.csv), $F_z$ = {fz:.0f} N")
    fig.tight_layout()
    save(fig, os.path.join(dest, "slip_sweep.png"), written)


def plot_mf_curves(path, dest, written):
    c, text = read_table(path)
    need(c, path, "Fz_N", "kappa", "alpha_rad", "gamma_rad", "Fx_N", "Fy_N", "Mz_Nm")
    # The sweep column names the swept input (the other slips may vary between curves:
    # lists of fixed --kappa / --alpha); without it, the first input that varies.
    by_name = {"kappa": "kappa", "alpha": "alpha_rad", "gamma": "gamma_rad"}
    sweeps = list(dict.fromkeys(text.get("sweep", [])))
    swept = [by_name[sweeps[0]]] if sweeps and sweeps[0] in by_name else [
        k for k in ("kappa", "alpha_rad", "gamma_rad") if np.ptp(c[k]) > 0]
    if not swept:
        raise InputError(f"{path}: no swept input (kappa, alpha_rad, gamma_rad are constant)")
    s = swept[0]
    if sweeps:
        first = np.array([v == sweeps[0] for v in text["sweep"]])
        c = {k: v[first] for k, v in c.items()}
    fixed = [k for k in ("kappa", "alpha_rad") if k != s]
    xs = c[s] if s == "kappa" else np.degrees(c[s])
    xl = {"kappa": r"longitudinal slip $\kappa$ (-)", "alpha_rad": r"slip angle $\alpha$ (deg)",
          "gamma_rad": r"inclination $\gamma$ (deg)"}[s]
    fig, axes = plt.subplots(1, 3, figsize=(15, 5))
    for ax, (col, yl) in zip(axes, [("Fx_N", "$F_x$ (N)"), ("Fy_N", "$F_y$ (N)"),
                                    ("Mz_Nm", "$M_z$ (N m)")]):
        curves = dict.fromkeys(zip(c["Fz_N"], *(c[k] for k in fixed)))
        for key in curves:
            sel = c["Fz_N"] == key[0]
            for k, v in zip(fixed, key[1:]):
                sel = sel & (c[k] == v)
            label = f"$F_z$ = {key[0]:.0f} N"
            for k, v in zip(fixed, key[1:]):
                if np.ptp(c[k]) > 0:  # name the fixed slip only where it differs
                    label += f", {k} = {v:g}"
            ax.plot(xs[sel], c[col][sel], lw=1.2, label=label)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.suptitle(f"Magic Formula, steady state ({os.path.basename(path)})")
    fig.tight_layout()
    save(fig, os.path.join(dest, "mf_curves.png"), written)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", help="output folder of a run or slip sweep, or an mf-curves CSV")
    ap.add_argument("--out", dest="dest", help="folder for the PNGs (default: OUT)")
    a = ap.parse_args()
    src = a.out
    written = []
    inputs = ("hub.csv", "elements.csv", "soil_final.asc", "slip_sweep.csv")
    if os.path.isdir(src) and not any(os.path.exists(os.path.join(src, f)) for f in inputs):
        print(f"beamtire plot: nothing to plot in {src} (expected hub.csv, elements.csv, "
              "slip_sweep.csv, soil_final.asc or an mf-curves CSV)", file=sys.stderr)
        sys.exit(2)
    if not os.path.exists(src):
        print(f"beamtire plot: {src}: no such file or folder", file=sys.stderr)
        sys.exit(2)
    load_matplotlib()
    try:
        if os.path.isfile(src):
            dest = a.dest or os.path.dirname(os.path.abspath(src))
            os.makedirs(dest, exist_ok=True)
            plot_mf_curves(src, dest, written)
        else:
            dest = a.dest or src
            os.makedirs(dest, exist_ok=True)
            title = run_title(src)
            if os.path.exists(os.path.join(src, "hub.csv")):
                plot_time_history(src, dest, title, written)
                # hub.csv always has sinkage_m (0 on rigid ground): plot it on soil only.
                hub = read_table(os.path.join(src, "hub.csv"))[0]
                if "sinkage_m" in hub and any(abs(v) > 0.0 for v in hub["sinkage_m"]):
                    plot_sinkage(src, dest, title, written)
            if os.path.exists(os.path.join(src, "elements.csv")):
                plot_contact_pressure(src, dest, title, written)
            if os.path.exists(os.path.join(src, "soil_final.asc")):
                plot_rut(src, dest, title, written)
            if os.path.exists(os.path.join(src, "slip_sweep.csv")):
                plot_slip_sweep(src, dest, written)
    except (InputError, OSError) as e:
        print(f"beamtire plot: {e}", file=sys.stderr)
        sys.exit(2)
    if not written:
        print(f"beamtire plot: nothing to plot in {src} (expected hub.csv, elements.csv, "
              "slip_sweep.csv, soil_final.asc or an mf-curves CSV)", file=sys.stderr)
        sys.exit(2)
    for p in written:
        print(p)


if __name__ == "__main__":
    main()
