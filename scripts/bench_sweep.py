#!/usr/bin/env python3
"""Cases per minute of `beamtire sweep`: a 16-case sweep of short pulls (the beam tyre of
examples/pull.toml, 16 towing speeds) with --jobs 1, --jobs 2 and mpirun -n 2, and the
same sweep with one-step cases, whose wall time is almost all per-case overhead.

    python3 scripts/bench_sweep.py [--beamtire build/bin/beamtire] [--duration 2.0]

Prints a Markdown table (docs/sweeps.md holds the measured one). Each configuration runs
--repeat times, interleaved, and the fastest run counts (the machine is shared: the
fastest run is the one least disturbed by other work).
Times are the sweep's own wall clock (`ran N in X s`, from the first case to the last,
MPI start-up excluded) and the whole command (process and MPI start-up, checks, sweep.csv).
"""
import argparse
import datetime
import os
import platform
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
N = 16


def children_cpu_s():
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def run(cmd):
    """(sweep wall s, command wall s, CPU s of the command and its children)."""
    c0 = children_cpu_s()
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    total = time.perf_counter() - t0
    cpu = children_cpu_s() - c0
    if r.returncode != 0:
        sys.exit(f"bench_sweep: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    m = re.search(r"ran (\d+) in ([0-9.eE+-]+) s wall", r.stdout)
    if not m or int(m.group(1)) != N:
        sys.exit(f"bench_sweep: unexpected output:\n{r.stdout}")
    return float(m.group(2)), total, cpu


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--beamtire", default=os.path.join(ROOT, "build", "bin", "beamtire"))
    p.add_argument("--duration", type=float, default=2.0, help="simulated s per case")
    p.add_argument("--repeat", type=int, default=3, help="runs per configuration")
    p.add_argument("--mpirun", default=shutil.which("mpirun") or "")
    a = p.parse_args()
    tmp = tempfile.mkdtemp(prefix="bt_bench_sweep_")
    sweep = os.path.join(tmp, "sweep.toml")
    speeds = ", ".join(f"{0.25 + 0.05 * k:.2f}" for k in range(N))
    with open(sweep, "w") as f:
        f.write(f'[sweep]\nbase = "{os.path.join(ROOT, "examples", "pull.toml")}"\n'
                f'[[sweep.axis]]\nkey = "rig.x.velocity_mps"\nvalues = [{speeds}]\n')
    mpi = []
    if a.mpirun:
        mpi = [a.mpirun, "-n", "2"]
        if os.cpu_count() is not None and os.cpu_count() < 2:
            mpi.append("--oversubscribe")
        if os.geteuid() == 0:
            mpi.append("--allow-run-as-root")
    configs = [("--jobs 1 --threads 1", [], ["--jobs", "1", "--threads", "1"]),
               ("--jobs 1 (2 threads per case)", [], ["--jobs", "1"]),
               ("--jobs 2 (1 thread per case)", [], ["--jobs", "2"])]
    if mpi:
        configs.append(("mpirun -n 2 (1 thread per case)", mpi, []))
    results = {}
    for _ in range(a.repeat):
        for label, duration in (("pull", a.duration), ("one step", 0.001)):
            for name, prefix, args in configs:
                out = os.path.join(tmp, "out")
                cmd = prefix + [a.beamtire, "sweep", sweep, "--out", out, "--no-progress",
                                "--set", f"scenario.duration_s={duration}"] + args
                t = run(cmd)
                best = results.get((label, name))
                results[(label, name)] = t if best is None or t[0] < best[0] else best
                shutil.rmtree(out)
    shutil.rmtree(tmp)

    print(f"Machine: {platform.node()} ({os.cpu_count()} logical CPUs), "
          f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC; "
          f"{N} cases of examples/pull.toml, {a.duration} s simulated each; "
          f"fastest of {a.repeat} runs\n")
    print("| cases | configuration | sweep wall (s) | cases / min | speed-up | "
          "command wall (s) | CPU (s) | CPU / command wall |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for label in ("pull", "one step"):
        ref = results[(label, configs[0][0])][0]
        for name, _, _ in configs:
            sweep_s, total_s, cpu_s = results[(label, name)]
            print(f"| {label} | {name} | {sweep_s:.3f} | {60 * N / sweep_s:.0f} | "
                  f"{ref / sweep_s:.2f} | {total_s:.3f} | {cpu_s:.3f} | "
                  f"{cpu_s / total_s:.2f} |")
    print(f"\nLoad average (1, 5, 15 min) after the runs: {os.getloadavg()}")
    if mpi:
        for label in ("pull", "one step"):
            local = results[(label, configs[2][0])][0]
            m = results[(label, configs[3][0])][0]
            # Extra worker time per case: (wall difference) x 2 workers / N cases.
            print(f"\nMPI overhead per case ({label}): "
                  f"{1000 * (m - local) * 2 / N:.1f} ms of worker time "
                  f"(mpirun -n 2 against --jobs 2)")


if __name__ == "__main__":
    main()
