#!/usr/bin/env python3
"""Turns bench_elements' JSON output into elements.csv, elements.md and elements.png.

usage: bench_elements_report.py RESULTS.json OUT_DIR
"""
import csv
import json
import os
import platform
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STAGES = ["rays", "radial_solve", "tangential_solve", "friction_law", "wrench", "jacobian", "soil"]


def main():
    src, out = sys.argv[1], sys.argv[2]
    data = json.load(open(src))
    ctx = data["context"]
    rows = []
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        scenario = b["label"].split()[0]
        r = {
            "scenario": scenario,
            "elements": int(b["elements"]),
            "threads": int(b["threads"]),
            "contact": b["contact"],
            "ms_per_step": b["ms_per_step"],
            "evals_per_step": b["evals_per_step"],
            "ns_per_contact_eval": b["ns_per_contact_eval"],
            "real_time_factor": b["rtf"],
            "peak_rss_MB": b["rss_MB"],
        }
        for s in STAGES:
            r["ms_" + s] = b.get("ms_" + s, 0.0)
        rows.append(r)
    # 2-thread speed-up: the 1-thread row's wall time per step over the 2-thread row's.
    one = {(r["scenario"], r["elements"]): r for r in rows if r["threads"] == 1}
    for r in rows:
        base = one.get((r["scenario"], r["elements"]))
        r["speedup_vs_1_thread"] = base["ms_per_step"] / r["ms_per_step"] if base else float("nan")
    rows.sort(key=lambda r: (r["scenario"], r["elements"], r["threads"]))

    cols = list(rows[0].keys())
    with open(os.path.join(out, "elements.csv.partial"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        w.writerows(rows)
    os.replace(os.path.join(out, "elements.csv.partial"), os.path.join(out, "elements.csv"))

    machine = (f"{ctx.get('num_cpus')} x {ctx.get('mhz_per_cpu')} MHz, {platform.system()} "
               f"{platform.release()}, load average {ctx.get('load_avg', ['?'])[0]:.2f} at start")
    policy = os.environ.get("OMP_WAIT_POLICY", "default")
    md = [f"Element-count benchmark, {ctx['date'][:16].replace('T', ' ')} UTC ({machine}; "
          f"OMP_WAIT_POLICY={policy}). Wall times of one run; the 2-thread speed-up is the "
          "ratio of the two rows.", "",
          "| scenario | N | threads | contact | ms/step | evals/step | ns/contact/eval | "
          "real-time factor | 2-thread speed-up | peak RSS MB |",
          "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        md.append(f"| {r['scenario']} | {r['elements']} | {r['threads']} | {r['contact']:.0f} | "
                  f"{r['ms_per_step']:.3g} | {r['evals_per_step']:.2f} | "
                  f"{r['ns_per_contact_eval']:.0f} | {r['real_time_factor']:.3g} | "
                  f"{r['speedup_vs_1_thread']:.2f} | {r['peak_rss_MB']:.0f} |")
    md += ["", "Stage times (ms per step, 1 thread):", "",
           "| scenario | N | " + " | ".join(STAGES) + " |",
           "|---|---:|" + "---:|" * len(STAGES)]
    for r in rows:
        if r["threads"] != 1:
            continue
        md.append(f"| {r['scenario']} | {r['elements']} | " +
                  " | ".join(f"{r['ms_' + s]:.3g}" for s in STAGES) + " |")
    with open(os.path.join(out, "elements.md.partial"), "w") as f:
        f.write("\n".join(md) + "\n")
    os.replace(os.path.join(out, "elements.md.partial"), os.path.join(out, "elements.md"))

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for scenario, marker in (("drop", "o"), ("pull", "s")):
        for threads, style in ((1, "-"), (2, "--")):
            pts = [(r["elements"], r["ms_per_step"]) for r in rows
                   if r["scenario"] == scenario and r["threads"] == threads]
            if pts:
                ax.loglog(*zip(*pts), style, marker=marker,
                          label=f"{scenario}, {threads} thread{'s' if threads > 1 else ''}")
    ax.set_xlabel("elements N")
    ax.set_ylabel("wall time per step (ms)")
    ax.set_title(f"Beam tyre cost against net size ({ctx['date'][:10]}, {ctx.get('num_cpus')} cores)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "elements.png.partial.png"), dpi=110)
    os.replace(os.path.join(out, "elements.png.partial.png"), os.path.join(out, "elements.png"))
    print("wrote", ", ".join(os.path.join(out, n) for n in ("elements.csv", "elements.md", "elements.png")))


if __name__ == "__main__":
    main()
