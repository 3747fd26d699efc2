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


def test_simulation_takes_a_path_with_overrides(source_dir):
    # Free fall before touch-down (0.35 m hub, 0.305 m tyre): z = z0 - g t^2 / 2, which
    # Newmark's average acceleration integrates exactly; g and the duration come from
    # set=, so the overrides are seen to apply to a scenario given by its path.
    drop = source_dir / "examples" / "spring_drop.toml"
    overrides = {"scenario.duration_s": 0.05, "rig.gravity_mps2": 4.0}
    for scenario in (drop, str(drop), beamtire.Scenario.load(drop)):
        sim = beamtire.Simulation(scenario, set=overrides, threads=1)
        assert sim.total_steps == 50
        sim.run()
        assert sim.t == pytest.approx(0.05, rel=1e-12)
        assert sim.hub["z_m"] == pytest.approx(0.35 - 0.5 * 4.0 * 0.05**2, rel=1e-12)
        assert sim.hub["contact"] == 0
    with pytest.raises(beamtire.ScenarioError) as e:
        beamtire.Simulation(drop, set={"rig.mass_kg": -1.0})
    assert (e.value.line, e.value.key) == (None, "rig.mass_kg")
    with pytest.raises(beamtire.ScenarioError) as e:
        beamtire.Simulation(source_dir / "examples" / "nowhere.toml")
    assert e.value.file == str(source_dir / "examples" / "nowhere.toml")
    with pytest.raises(TypeError, match="scenario: expected a beamtire.Scenario or a path"):
        beamtire.Simulation(42)


def test_negative_threads_are_refused(source_dir, tmp_path):
    drop = source_dir / "examples" / "spring_drop.toml"
    for threads in (-1, 1025):
        with pytest.raises(ValueError, match="threads: expected 0 .all cores. or 1 to 1024"):
            beamtire.Simulation(drop, threads=threads)
        with pytest.raises(ValueError, match="threads"):
            beamtire.run(drop, out=tmp_path / "out", threads=threads)
        assert not (tmp_path / "out").exists()  # refused before anything is written
    sim = beamtire.Simulation(drop, threads=0, set={"scenario.duration_s": 0.01})
    assert sim.run() == 10


# Overrides the scenario rejects: (scenario, key, value, the key the error names).
BAD_OVERRIDES = [
    ("spring_drop.toml", "rig.mass_kg", -1, "rig.mass_kg"),            # out of range
    ("spring_drop.toml", "rig.masss_kg", 1.0, "rig.masss_kg"),         # unknown key
    ("spring_drop.toml", "scenario.dt_s", "fast", "scenario.dt_s"),    # wrong type
    ("spring_drop.toml", "rig.phi.motion", "spin", "rig.phi.motion"),  # a table set= makes
    ("mf_pull.toml", "tyre.property_file", "nowhere.tir", "tyre.property_file"),
    ("spring_drop.toml", "friction.law", "coulomb", "friction"),       # a section set= makes
]


@pytest.mark.parametrize("name,key,value,named", BAD_OVERRIDES)
def test_override_errors_carry_the_set_tag(source_dir, run_program, tmp_path, name, key,
                                           value, named):
    # The value comes from set=, not from a line of the file: the message says so with
    # the program's "FILE (--set): ..." for every entry point, and line is None.
    path = source_dir / "examples" / name
    expected = program_error(run_program, path, tmp_path / "cli", "--set", f"{key}={value}")
    assert expected.startswith(f"{path} (--set): ")
    calls = [lambda: beamtire.Scenario.load(path, set={key: value}),
             lambda: beamtire.Scenario.load(path).set(key, value),
             lambda: beamtire.Simulation(path, set={key: value}),
             lambda: beamtire.run(path, out=tmp_path / "py", set={key: value})]
    for call in calls:
        with pytest.raises(beamtire.ScenarioError) as e:
            call()
        assert str(e.value) == expected
        assert (e.value.file, e.value.line, e.value.key) == (str(path), None, named)
