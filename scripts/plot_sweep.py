#!/usr/bin/env python3
"""Draws the results of a `beamtire sweep` against its axes.

    python3 scripts/plot_sweep.py SWEEP_DIR --out DIR

Reads SWEEP_DIR/sweep.csv (the columns between `case` and `status` are the swept keys)
and writes into DIR:
  - one PNG per result column (and wall_time_s), named after the column: the result
    against the first swept key, one line per combination of the other keys' values;
  - overview.png: the main results on one page.
Axes are labelled with names and units (LABELS, KEY_LABELS; other keys by their unit
suffix), never with an offset. A result at noise level in every case (a lateral force of
1e-10 N in a straight pull) is skipped and named on stdout. A key whose values are not
all numbers (a friction law, say) is drawn as categories. Failed cases have no results
and leave gaps; they are listed on stdout.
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

# Result columns (engine/sweep_case.cpp, sweep.csv): label and factor to the shown unit.
LABELS = {
    "Fz_max_N": ("peak $F_z$ (N)", 1.0),
    "Fx_absmax_N": ("peak $|F_x|$ (N)", 1.0),
    "Fy_absmax_N": ("peak $|F_y|$ (N)", 1.0),
    "Mz_absmax_Nm": ("peak $|M_z|$ (N m)", 1.0),
    "Fx_final_N": ("final $F_x$ (N)", 1.0),
    "Fy_final_N": ("final $F_y$ (N)", 1.0),
    "Fz_final_N": ("final $F_z$ (N)", 1.0),
    "Mz_final_Nm": ("final $M_z$ (N m)", 1.0),
    "omega_final_radps": (r"final spin rate $\omega$ (rad/s)", 1.0),
    "slip_final": (r"final slip $\kappa$ (-)", 1.0),
    "slip_angle_final_rad": (r"final slip angle $\alpha$ (deg)", 180.0 / math.pi),
    "sinkage_mean_m": ("mean sinkage (mm)", 1e3),
    "sinkage_final_m": ("final sinkage (mm)", 1e3),
    "x_final_m": ("final hub position $x$ (m)", 1.0),
    "y_final_m": ("final hub position $y$ (m)", 1.0),
    "z_final_m": ("final hub height $z$ (mm)", 1e3),
    "evaluations_per_step": ("tyre evaluations per step (-)", 1.0),
    "wall_time_s": ("wall time per case (s)", 1.0),
}
# Swept keys with a name of their own; any other is labelled by its unit suffix.
KEY_LABELS = {
    "rig.x.velocity_mps": "towing speed $v_x$ (m/s)",
    "friction.mu": r"friction coefficient $\mu$ (-)",
    "friction.law": "friction law",
    "rig.extra_load_N": "extra wheel load (N)",
    "rig.mass_kg": "wheel mass (kg)",
    "rig.camber_deg": r"camber $\gamma$ (deg)",
    "rig.yaw_deg": "yaw (deg)",
    "tyre.n_circ": "elements around $N_c$ (-)",
    "tyre.n_lat": "elements across $N_l$ (-)",
    "soil.cell_m": "soil cell (m)",
    "scenario.dt_s": r"time step $\Delta t$ (s)",
}
UNIT_SUFFIXES = [("_Pa_per_m", "Pa/m"), ("_Npm", "N/m"), ("_mps", "m/s"), ("_radps", "rad/s"),
                 ("_Nm", "N m"), ("_N", "N"), ("_kgm2", "kg m²"), ("_kg", "kg"), ("_deg", "deg"),
                 ("_rad", "rad"), ("_Pa", "Pa"), ("_m", "m"), ("_s", "s")]
# Below these (shown units) in every case a result is noise: forces and moments also
# below 1e-4 of the sweep's largest force.
NOISE = {"N": 1e-3, "N m": 1e-4, "-": 1e-6, "deg": 1e-4, "rad/s": 1e-5, "mm": 1e-4, "m": 1e-6,
         "s": 0.0}
REL_SPAN = 0.05  # an axis spans at least 5 % of its values' magnitude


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


def result_label(column):
    """-> (axis label, factor to the shown unit)."""
    if column in LABELS:
        return LABELS[column]
    return key_label(column), 1.0


def key_label(key):
    """'rig.x.velocity_mps' -> its KEY_LABELS entry, else 'rig.x.velocity (m/s)'."""
    if key in KEY_LABELS:
        return KEY_LABELS[key]
    for suffix, unit in UNIT_SUFFIXES:
        if key.endswith(suffix) and len(key) > len(suffix):
            return f"{key[:-len(suffix)]} ({unit})"
    return key


def unit_of(label):
    return label[label.rfind("(") + 1:-1] if label.endswith(")") else ""


def noise_level(cases, results):
    """The result columns whose every value is at noise level (NOISE)."""
    forces = [abs(number(c[col])) for col in results if col.endswith("_N")
              for c in cases if number(c[col]) is not None]
    f_scale = max(forces, default=0.0)
    out = []
    for col in results:
        label, scale = result_label(col)
        unit = unit_of(label)
        if unit not in NOISE:
            continue
        floor = NOISE[unit]
        if unit in ("N", "N m"):
            floor = max(floor, 1e-4 * f_scale * (1.0 if unit == "N" else 0.01))
        v = [abs(scale * number(c[col])) for c in cases if number(c[col]) is not None]
        if v and max(v) < floor:
            out.append(col)
    return out


def widen(ax, values):
    """Keeps the y axis at least REL_SPAN of the values' magnitude wide (a flat result is
    drawn flat, not stretched to its last digits), without an offset."""
    v = [y for y in values if y is not None and math.isfinite(y)]
    if v:
        lo, hi = ax.get_ylim()
        span = REL_SPAN * max(abs(y) for y in v)
        if hi - lo < span:
            mid = 0.5 * (min(v) + max(v))
            ax.set_ylim(mid - span / 2, mid + span / 2)
    ax.ticklabel_format(axis="y", useOffset=False)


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


def draw(ax, cases, keys, column, legend=True):
    """One result against the first key, a line per combination of the others."""
    label, scale = result_label(column)

    def values(members):
        return [scale * number(c[column]) if number(c[column]) is not None else math.nan
                for c in members]

    if not keys:
        xs = [int(c["case"]) for c in cases]
        ax.plot(xs, values(cases), "o-")
        ax.set_xlabel("case")
        ax.set_ylabel(label)
        widen(ax, values(cases))
        return
    x_key, others = keys[0], keys[1:]
    x_vals, x_numeric = axis_values(cases, x_key)
    pos = {v: (float(v) if x_numeric else i) for i, v in enumerate(x_vals)}
    groups = {}
    for c in cases:
        groups.setdefault(tuple(c[k] for k in others), []).append(c)
    for group, members in groups.items():
        members.sort(key=lambda c: pos[c[x_key]])
        xs = [pos[c[x_key]] for c in members]
        name = ", ".join(f"{k} = {v}" for k, v in zip(others, group)) if others else None
        ax.plot(xs, values(members), "o-", label=name)
    if x_numeric:
        ax.ticklabel_format(axis="x", useOffset=False)
    else:
        ax.set_xticks(range(len(x_vals)))
        ax.set_xticklabels(x_vals)
    ax.set_xlabel(key_label(x_key))
    ax.set_ylabel(label)
    widen(ax, values(cases))
    ax.grid(True, alpha=0.3)
    if legend and others and len(groups) <= 12:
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
    noise = noise_level(cases, drawable)
    if noise:
        print(f"plot_sweep: skipped at noise level in every case: {', '.join(noise)}")
    drawable = [col for col in drawable if col not in noise]
    os.makedirs(a.out, exist_ok=True)
    written = []
    for col in drawable:
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        draw(ax, cases, keys, col)
        ax.set_title(f"{result_label(col)[0]}: {os.path.basename(os.path.normpath(a.sweep_dir))}")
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
            draw(ax, cases, keys, col, legend=False)
        for ax in list(axes.flat)[n:]:
            ax.set_visible(False)
        fig.suptitle(f"sweep {a.sweep_dir}: {len(cases)} cases, {len(failed)} failed")
        # One legend for the page (every panel has the same lines): in the first free
        # cell, else above the panels.
        handles, labels = axes.flat[0].get_legend_handles_labels()
        title = None
        if len(keys) == 2:  # "friction.mu = 0.3" -> "0.3" under the key's name
            title = key_label(keys[1])
            labels = [lab.split(" = ", 1)[-1] for lab in labels]
        free = n < nrows * cols
        fig.tight_layout(rect=(0, 0, 1, 0.97 if free or not handles else 0.91))
        if handles and len(handles) <= 12:
            if free:
                box = axes.flat[n].get_position()
                fig.legend(handles, labels, loc="center", title=title,
                           bbox_to_anchor=(box.x0, box.y0, box.width, box.height))
            else:
                fig.legend(handles, labels, loc="upper center", ncol=min(len(handles), 6),
                           title=title,
                           bbox_to_anchor=(0.5, 0.965), fontsize="small")
        out = os.path.join(a.out, "overview.png")
        fig.savefig(out, dpi=90)
        plt.close(fig)
        written.append(out)
    print(f"plot_sweep: {len(written)} plots in {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
