#!/usr/bin/env python3
"""The standard plots of a beamtire output, as PNG files (run by `beamtire plot`).

    plot_results.py OUT [--out DIR]     OUT: a run's output folder, a slip-sweep folder,
                                        or an mf-curves CSV file

Written into DIR (default: OUT, or the CSV's folder), each only when its data exist:
  time_history.png      the loads and hub motion that vary, against time; the constant
                        channels named with their mean (OUT/hub.csv, plot_channels.py)
  contact_pressure.png  footprint pressure map and pressure along the track at one step:
                        rolling, the largest load past the start-up (OUT/elements.csv)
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

import plot_channels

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


def heading(title, what, width=80):
    """Figure title: the scenario (wrapped to the figure: width characters) and what the
    plot shows."""
    return "\n".join(textwrap.wrap(title, width) + [what])


def save(fig, path, written):
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    written.append(path)


def plot_time_history(out_dir, dest, title, written):
    """The hub.csv channels that vary against time: loads (TYDEX W) on the left, the
    hub's motion on the right; the constant ones named with their value below."""
    path = os.path.join(out_dir, "hub.csv")
    c, _ = read_table(path)
    need(c, path, "t_s")
    loads, motion, const = plot_channels.select(c)
    groups = [g for g in (loads, motion) if g]
    if not groups:
        known = plot_channels.LOADS + plot_channels.MOTION
        raise InputError(f"{path}: none of the columns {', '.join(ch.column for ch in known)}")
    nrows = max(len(g) for g in groups)
    notes = [n for n in (plot_channels.constant_text(ch, c[ch.column]) for ch in const) if n]
    # The constants go into a free cell below the shorter column when there is one
    # (one per line), else into a line under the panels.
    free = [(len(g), k) for k, g in enumerate(groups) if len(g) < nrows]
    footer = bool(notes) and not (free and len(notes) <= 7 * (nrows - free[0][0]))
    # Panels 1.7 in high, taller when there are few (one or two rows fill 3.6 in).
    row_in = max(1.7, 3.6 / nrows)
    fig, axes = plt.subplots(nrows, len(groups), figsize=(6.5 * len(groups), row_in * nrows + 1.8),
                             sharex=True, squeeze=False)
    t = c["t_s"]
    for k, group in enumerate(groups):
        for r in range(nrows):
            ax = axes[r, k]
            if r >= len(group):
                ax.set_visible(False)
                continue
            ch = group[r]
            ax.plot(t, ch.scale * c[ch.column], lw=1.2, color=f"C{k}")
            ax.set_ylim(*plot_channels.limits(ch, c[ch.column]))
            ax.set_ylabel(ch.label())
            ax.ticklabel_format(axis="y", useOffset=False)
            ax.grid(True, alpha=0.3)
        # The bottom panel of each column carries the time axis.
        axes[len(group) - 1, k].set_xlabel("time $t$ (s)")
        axes[len(group) - 1, k].xaxis.set_tick_params(labelbottom=True)
        axes[0, k].set_title("loads (TYDEX W)" if group is loads else "hub motion")
    fig.suptitle(heading(title, "hub loads and motion against time",
                         80 if len(groups) == 1 else 130))
    # The footer's lines (9 pt, ~0.18 in each) below the panels, in figure units.
    footer_text = textwrap.fill("constant: " + ", ".join(notes), 80 * len(groups)) if footer else ""
    height_in = fig.get_size_inches()[1]
    bottom = (0.18 * (footer_text.count("\n") + 1) + 0.1) / height_in if footer else 0.0
    fig.tight_layout(rect=(0, bottom, 1, 1))
    # After the layout, which places the (hidden) free cell.
    if notes and not footer:
        r, k = free[0]
        box = axes[r, k].get_position()
        fig.text(box.x0, box.y1, "constant over the run (means):\n" + "\n".join(notes), ha="left",
                 va="top", fontsize=10, transform=fig.transFigure)
    elif notes:
        fig.text(0.5, 0.05 / height_in, footer_text, ha="center", va="bottom", fontsize=9)
    save(fig, os.path.join(dest, "time_history.png"), written)
    report(written, "drawn", [ch.column for ch in loads + motion])
    report(written, "constant", [ch.column for ch in const])


def report(written, what, columns):
    """Lines printed under the PNG's path: which channels it shows (tests read them)."""
    written.append(f"  {what}: {' '.join(columns) if columns else '-'}")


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


def element_loads(path):
    """elements.csv -> (column index, {step: (t_s, summed Fz_world_N)}), one pass holding
    one row at a time (a whole-net file can be gigabytes)."""
    names = ("step", "t_s", "i", "j", "px_world_m", "py_world_m", "Fz_world_N", "pressure_Pa",
             "in_contact")
    with open(path, newline="") as f:
        rows = csv.reader(f)
        head = next(rows, None)
        if head is None:
            raise InputError(f"{path}: empty file")
        col = {n: k for k, n in enumerate(head)}
        need(col, path, *names)
        ks, kt, kf = col["step"], col["t_s"], col["Fz_world_N"]
        load = {}
        try:
            for r in rows:
                if r:
                    t, f_sum = load.get(r[ks], (float(r[kt]), 0.0))
                    load[r[ks]] = (t, f_sum + float(r[kf]))
        except (ValueError, IndexError):
            raise InputError(f"{path}:{rows.line_num}: not a number in column Fz_world_N or t_s")
    return col, load


def pick_step(out_dir, load):
    """The step to show and why. A rolling run (the hub moves or spins: hub.csv): the
    largest load in the second half of the written steps' time span, after the start-up
    transient; otherwise the largest load of all."""
    hub = os.path.join(out_dir, "hub.csv")
    rolling = False
    if os.path.exists(hub):
        c, _ = read_table(hub)
        speed = [np.nanmax(np.abs(c[k])) for k in ("vx_mps", "vy_mps", "omega_radps")
                 if k in c and c[k].size]
        rolling = bool(speed) and max(speed) > 1e-3
    steps = list(load)
    if rolling:
        t0 = min(load[k][0] for k in steps)
        t1 = max(load[k][0] for k in steps)
        steps = [k for k in steps if load[k][0] >= t0 + 0.5 * (t1 - t0)]
    best = max(steps, key=lambda k: load[k][1])
    return best, ("rolling, largest load after the start-up" if rolling else "largest load")


def plot_contact_pressure(out_dir, dest, title, written):
    path = os.path.join(out_dir, "elements.csv")
    col, load = element_loads(path)
    if not load:
        return
    best, why = pick_step(out_dir, load)
    sel = []
    ks = col["step"]
    with open(path, newline="") as f:
        rows = csv.reader(f)
        next(rows)
        for r in rows:
            if r and r[ks] == best and r[col["in_contact"]] == "1":
                sel.append([float(r[col[n]])
                            for n in ("px_world_m", "py_world_m", "pressure_Pa", "j")])
    if not sel:
        return
    sel = np.array(sel)
    x, y, p, j = sel[:, 0], sel[:, 1], sel[:, 2], sel[:, 3].astype(int)
    t_best, f_best = load[best]
    w = p / p.sum()
    xc, yc = float((w * x).sum()), float((w * y).sum())
    dx, dy = 1e3 * (x - xc), 1e3 * (y - yc)
    fig, (ax, prof) = plt.subplots(1, 2, figsize=(12, 5.5), width_ratios=(1, 1.3))
    draw_pressure_map(fig, ax, dx, dy, p)
    # Along the track, one line per layer across the tread (j): the pressure profile.
    # (Dashes and markers differ: on a level road the layers' lines coincide.)
    for n, layer in enumerate(sorted(set(j))):
        m = j == layer
        order = np.argsort(dx[m])
        prof.plot(dx[m][order], 1e-3 * p[m][order], marker="os^Dv"[n % 5],
                  ls=("-", "--", ":", "-.")[n % 4], ms=3, lw=1.4, mfc="none",
                  label=f"layer j = {layer} ($y$ = {round(float(np.mean(dy[m]))) + 0:+d} mm)")
    prof.set_xlabel("$x_W - x_{cp}$ (mm), along the track")
    prof.set_ylabel("normal pressure (kPa)")
    prof.set_ylim(bottom=0.0)
    prof.grid(True, alpha=0.3)
    prof.legend(fontsize="small")
    prof.set_title("pressure along the track")
    fig.suptitle(heading(title, f"contact pressure ({why}): step {best}, t = {t_best:g} s, "
                             f"{f_best:.0f} N on {len(p)} elements", 120))
    fig.tight_layout()
    save(fig, os.path.join(dest, "contact_pressure.png"), written)
    report(written, "step", [best])


def draw_pressure_map(fig, ax, dx, dy, p):
    """The contact elements as cells the size of their spacing, coloured by pressure."""
    sx = np.diff(np.unique(np.round(dx, 3)))
    sy = np.diff(np.unique(np.round(dy, 3)))
    hx = float(np.median(sx)) if sx.size else 5.0
    hy = float(np.median(sy)) if sy.size else hx
    rects = [Rectangle((xi - hx / 2, yi - hy / 2), hx, hy) for xi, yi in zip(dx, dy)]
    # Edges in the face colour: no hairline gaps where the spacing is uneven.
    pc = PatchCollection(rects, cmap="viridis", edgecolor="face", linewidth=0.5)
    pc.set_array(1e-3 * p)
    ax.add_collection(pc)
    ax.set_xlim(dx.min() - hx, dx.max() + hx)
    ax.set_ylim(dy.min() - hy, dy.max() + hy)
    ax.set_aspect("equal")
    fig.colorbar(pc, ax=ax, label="normal pressure (kPa)")
    ax.set_xlabel("$x_W - x_{cp}$ (mm)")
    ax.set_ylabel("$y_W - y_{cp}$ (mm)")
    ax.set_title("footprint (centre of pressure at 0, 0)")
    ax.grid(True, alpha=0.3)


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
