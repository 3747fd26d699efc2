# The Python examples run and write their plots; what they print is checked against
# the module (the example is a user of the API, not a second implementation).
import os
import subprocess
import sys

import beamtire


def run_example(source_dir, tmp_path, name, *args):
    out = tmp_path / f"{name}.png"
    r = subprocess.run([sys.executable, source_dir / "examples/python" / f"{name}.py", *args,
                        "-o", out], capture_output=True, text=True, cwd=tmp_path,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 10_000  # a plot, not an empty file
    return r.stdout


def test_pull_and_plot(source_dir, tmp_path):
    text = run_example(source_dir, tmp_path, "pull_and_plot", "--set", "scenario.duration_s=0.4")
    assert text.startswith("400 steps to t = 0.4 s")
    sim = beamtire.Simulation(beamtire.Scenario.load(source_dir / "examples/pull.toml",
                                                     set={"scenario.duration_s": 0.4}))
    sim.run()
    assert f"final omega {sim.hub['omega_radps']:.6g} rad/s" in text
    assert sim.hub["omega_radps"] > 0.5  # the towed tyre spins up (v / r ~ 1.7 rad/s)


def test_mf_carpet(source_dir, tmp_path):
    text = run_example(source_dir, tmp_path, "mf_carpet")
    assert text.startswith("726 points in one call")
