# Scenario loading from Python: the program's validation and messages, raised as
# beamtire.ScenarioError with file, line and key; overrides; beamtire.run().
import json
from pathlib import Path

import pytest

import beamtire


def program_error(run_program, path, out, *args):
    """The message `beamtire run` prints for bad input (exit status 2)."""
    r = run_program("run", path, "--out", out, *args, check=False)
    assert r.returncode == 2, r.stderr
    prefix = "beamtire: error: "
    line = [l for l in r.stderr.splitlines() if l.startswith(prefix)][0]
    return line[len(prefix):]


def bad_copy(source_dir, tmp_path, old, new):
    """examples/spring_drop.toml with one line changed; returns (path, 1-based line)."""
    lines = (source_dir / "examples" / "spring_drop.toml").read_text().splitlines()
    at = next(k for k, l in enumerate(lines) if l.startswith(old))
    lines[at] = new
    path = tmp_path / "bad.toml"
    path.write_text("\n".join(lines) + "\n")
    return path, at + 1


def test_out_of_range_value_names_file_line_and_key(source_dir, run_program, tmp_path):
    path, line = bad_copy(source_dir, tmp_path, "mass_kg", "mass_kg = -25.0")
    with pytest.raises(beamtire.ScenarioError) as e:
        beamtire.Scenario.load(path)
    assert (e.value.file, e.value.line, e.value.key) == (str(path), line, "rig.mass_kg")
    assert str(e.value) == program_error(run_program, path, tmp_path / "cli")
    assert isinstance(e.value, ValueError)


def test_unknown_key_and_wrong_type(source_dir, run_program, tmp_path):
    path, line = bad_copy(source_dir, tmp_path, "stiffness_Npm", "stiffnes_Npm = 2.0e5")
    with pytest.raises(beamtire.ScenarioError) as e:
        beamtire.Scenario.load(path)
    assert (e.value.line, e.value.key) == (line, "tyre.stiffnes_Npm")
    assert "unknown key" in str(e.value)
    assert str(e.value) == program_error(run_program, path, tmp_path / "cli")
    path, line = bad_copy(source_dir, tmp_path, "dt_s", 'dt_s = "fast"')
    with pytest.raises(beamtire.ScenarioError) as e:
        beamtire.Scenario.load(path)
    assert (e.value.line, e.value.key) == (line, "scenario.dt_s")


def test_syntax_error_and_missing_file(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("[scenario]\nkind = \"drop\"\nduration_s = = 1\n")
    with pytest.raises(beamtire.ScenarioError) as e:
        beamtire.Scenario.load(path)
    assert (e.value.file, e.value.line, e.value.key) == (str(path), 3, None)
    with pytest.raises(beamtire.ScenarioError) as e:
        beamtire.Scenario.load(tmp_path / "nowhere.toml")
    assert e.value.file == str(tmp_path / "nowhere.toml")
    with pytest.raises(beamtire.ScenarioError) as e:
        beamtire.Scenario.from_toml("[rig]\nmass_kg = 0.0\n", name="inline.toml")
    assert (e.value.file, e.value.line, e.value.key) == ("inline.toml", 2, "rig.mass_kg")


def test_overrides_as_the_set_option(source_dir, run_program, tmp_path):
    pull = source_dir / "examples" / "pull.toml"
    s = beamtire.Scenario.load(pull, set={"rig.x.velocity_mps": 1.0, "scenario.duration_s": 0.1})
    assert "velocity_mps = 1.0" in s.resolved_toml()
    sim = beamtire.Simulation(s)
    sim.run()
    assert sim.step_index == 100
    assert sim.hub["vx_mps"] == pytest.approx(1.0)  # prescribed towing speed
    assert sim.hub["x_m"] == pytest.approx(0.1, rel=1e-9)  # x = v t
    # A bad override: the place is "(--set)", the key the one given, as in the program.
    with pytest.raises(beamtire.ScenarioError) as e:
        beamtire.Scenario.load(pull, set={"rig.mass_kg": -1})
    assert (e.value.line, e.value.key) == (None, "rig.mass_kg")
    assert "(--set)" in str(e.value)
    assert str(e.value) == program_error(run_program, pull, tmp_path / "cli", "--set",
                                         "rig.mass_kg=-1")
    with pytest.raises(TypeError):
        beamtire.Scenario.load(pull, set={"rig.mass_kg": object()})
    s.set("tyre.n_lat", 2)
    assert "n_lat = 2" in s.resolved_toml()


def test_run_returns_the_summary_and_writes_outputs(source_dir, tmp_path):
    out = tmp_path / "out"
    summary = beamtire.run(source_dir / "examples" / "spring_drop.toml", out=out, threads=1,
                           set={"scenario.duration_s": 0.5})
    assert summary == json.loads((out / "run.json").read_text())
    assert summary["status"] == "ok" and summary["steps"] == 500
    assert (out / "hub.csv").exists() and (out / "scenario.toml").exists()
    # The spring tyre (k = 2e5 N/m, c = 500 N s/m) settles at m g: peak above, final near.
    assert summary["peaks"]["Fz_max_N"] > 25.0 * 9.81
    with pytest.raises(beamtire.ScenarioError) as e:
        beamtire.run(source_dir / "examples" / "spring_drop.toml", out=out,
                     set={"tyre.stiffness_Npm": 0.0})
    assert e.value.key == "tyre.stiffness_Npm"


def test_failed_run_raises_run_error(source_dir, run_program, tmp_path):
    # An extra load far beyond the beam tyre: the tread is pressed through the rim.
    drop = source_dir / "examples" / "drop.toml"
    args = {"rig.extra_load_N": 1.0e6, "output.elements": False}
    r = run_program("run", drop, "--out", tmp_path / "cli", *sum(
        (["--set", f"{k}={v}"] for k, v in {"rig.extra_load_N": "1.0e6",
                                             "output.elements": "false"}.items()), []),
        check=False)
    assert r.returncode == 1
    with pytest.raises(beamtire.RunError) as e:
        beamtire.run(drop, out=tmp_path / "py", set=args)
    assert e.value.summary["status"] == "failed"
    assert str(e.value) in r.stderr
    sim = beamtire.Simulation(beamtire.Scenario.load(drop, set=args))
    with pytest.raises(beamtire.RunError, match="rim"):
        sim.run()
