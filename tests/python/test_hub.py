# The module steps the same run as the program: every hub.csv row of `beamtire run`
# (drop and pull) is reproduced from sim.hub to the printed digits, and the element
# columns of sim.elements() equal elements.csv and sum to the hub wrench.
import numpy as np
import pytest

import beamtire
from conftest import read_csv_text


def printed(value):
    """A hub.csv cell as HubCsvWriter prints it (%.10g; integers as %d)."""
    return str(value) if isinstance(value, int) else "%.10g" % value


@pytest.mark.parametrize("name", ["drop", "pull"])
def test_hub_rows_equal_program(name, source_dir, run_program, tmp_path):
    scenario = source_dir / "examples" / f"{name}.toml"
    run_program("run", scenario, "--out", tmp_path, "--threads", 1, "--set",
                "output.elements=false")
    header, rows = read_csv_text(tmp_path / "hub.csv")
    sim = beamtire.Simulation(beamtire.Scenario.load(scenario), threads=1)
    assert list(header) == beamtire.Simulation.hub_columns
    every = int(rows[1][0]) - int(rows[0][0])
    got = [[printed(sim.hub[c]) for c in header]]
    while not sim.done:
        sim.step()
        if sim.step_index % every == 0 or sim.done:
            got.append([printed(sim.hub[c]) for c in header])
    assert len(got) == len(rows) == sim.total_steps // every + 1
    for want, have in zip(rows, got):
        assert have == want, f"step {want[0]}"
    # Not a run at rest: the rows carry contact forces.
    assert max(float(r[header.index("Fz_N")]) for r in rows) > 100.0


def test_elements_equal_elements_csv_and_sum_to_hub(source_dir, run_program, tmp_path):
    scenario = source_dir / "examples" / "drop.toml"  # elements every 5 steps, all elements
    run_program("run", scenario, "--out", tmp_path, "--threads", 1)
    header, rows = read_csv_text(tmp_path / "elements.csv")
    table = np.array(rows, dtype=float)
    sim = beamtire.Simulation(beamtire.Scenario.load(scenario), threads=1)
    assert sim.element_columns == header[2:]
    n = 60 * 4
    checked_contact = 0
    for step in range(0, 400, 5):
        sim.run(until_s=step * sim.dt_s)
        assert sim.step_index == step
        e = sim.elements()
        assert all(len(v) == n for v in e.values())
        want = table[table[:, 0] == step]
        for k, name in enumerate(header[2:], start=2):
            # elements.csv: 9 decimals (1 nm, 1 nN), half a unit of the last digit.
            np.testing.assert_allclose(e[name].astype(float), want[:, k], rtol=1e-12,
                                       atol=6e-10 * max(1.0, np.abs(want[:, k]).max()),
                                       err_msg=f"{name} at step {step}")
        # Force balance: the element forces are the hub's ground force (world axes).
        hub = sim.hub
        for axis in "xyz":
            assert e[f"F{axis}_world_N"].sum() == pytest.approx(hub[f"F{axis}_world_N"], rel=1e-9, abs=1e-9)
        if hub["contact"]:
            checked_contact += 1
            c = sim.elements(contact_only=True)
            assert c["in_contact"].all() and len(c["i"]) == e["in_contact"].sum()
    assert checked_contact > 5  # the check covered steps in contact


def test_elements_need_a_beam_tyre(source_dir):
    sim = beamtire.Simulation(beamtire.Scenario.load(source_dir / "examples" / "spring_drop.toml"))
    with pytest.raises(ValueError, match="spring"):
        sim.elements()


def test_run_until_and_step_follow_the_clock(source_dir):
    sim = beamtire.Simulation(beamtire.Scenario.load(source_dir / "examples" / "spring_drop.toml"))
    assert sim.t == 0.0 and sim.step_index == 0
    assert sim.run(until_s=0.25) == 250
    assert sim.t == pytest.approx(0.25)
    sim.step()
    assert sim.step_index == 251
    sim.run()
    assert sim.done and sim.t == pytest.approx(sim.duration_s)
    sim.step()  # at the end: nothing happens
    assert sim.step_index == sim.total_steps


def test_stepping_releases_the_gil(source_dir):
    # While a worker thread is inside sim.run(), the main thread keeps running Python and
    # sees the step count move. run() executes no Python bytecode while it steps, so were
    # the GIL held there, the main thread could not run at all until run() returned: it
    # would see no count between 0 and the end. No clock is read here: the run is long
    # in steps (6000), and three intermediate counts are plenty on any machine load.
    import threading

    sim = beamtire.Simulation(beamtire.Scenario.load(source_dir / "examples" / "pull.toml",
                                                     set={"scenario.duration_s": 6.0}))
    total = sim.total_steps
    assert total >= 6000
    worker = threading.Thread(target=sim.run)
    seen = set()
    worker.start()
    while worker.is_alive():
        k = sim.step_index
        if 0 < k < total:
            seen.add(k)
    worker.join()
    assert sim.done and sim.step_index == total
    assert len(seen) >= 3, f"the main thread saw only {len(seen)} step counts during the run"
