# beamtire.MagicFormula.evaluate: one vectorised call equals `beamtire mf-eval` on the
# example grid (every column to its printed digits), broadcasts like NumPy, and keeps
# the MF identities (cornering stiffness = slope of F_y at zero slip).
import numpy as np
import pytest

import beamtire
from conftest import read_csv_text

TYRES = ["tir/MagicFormula52_Parameters.tir", "tir/MagicFormula61_Parameters.tir",
         "tir/MagicFormula62_Parameters.tir", "tir/chrono_HMMWV_Pac02Tire.tir",
         "thesis_205_60R15.tire"]


def printed(v):
    """A cell as mf-eval prints it: %.10g, no negative zero."""
    return "%.10g" % (0.0 if v == 0.0 else v)


@pytest.mark.parametrize("tyre", TYRES)
def test_vectorised_call_equals_mf_eval(tyre, source_dir, run_program, tmp_path):
    tir = source_dir / "examples" / tyre
    grid = source_dir / "examples" / "mf_grid.csv"
    run_program("mf-eval", tir, "--input", grid, "--out", tmp_path / "mf.csv")
    header, rows = read_csv_text(tmp_path / "mf.csv")
    assert header == beamtire.MagicFormula.columns
    _, grid_rows = read_csv_text(grid)
    g = np.array(grid_rows, dtype=float)
    r = beamtire.MagicFormula.load(tir).evaluate(
        Fz=g[:, 0], kappa=g[:, 1], alpha=g[:, 2], gamma=g[:, 3], phit=g[:, 4], Vx=g[:, 5],
        p=g[:, 6], omega=g[:, 7])
    assert sorted(r) == sorted(header)
    for k, name in enumerate(header):
        assert r[name].shape == (len(rows),)
        assert [printed(v) for v in r[name]] == [row[k] for row in rows], name
    assert np.abs(r["Fy_N"]).max() > 100.0  # the grid has side slip


def test_broadcasting_and_scalars(source_dir):
    tyre = beamtire.MagicFormula.load(source_dir / "examples" / TYRES[1])
    alpha = np.radians(np.linspace(-12.0, 12.0, 7))
    Fz = np.array([2000.0, 4000.0, 6000.0])
    carpet = tyre.evaluate(Fz=Fz[:, None], alpha=alpha[None, :], Vx=16.7)
    assert carpet["Fy_N"].shape == (3, 7)
    assert carpet["Fz_N"].shape == (3, 7) and (carpet["Fz_N"][:, 0] == Fz).all()
    for a in range(3):
        for b in (0, 3, 6):
            one = tyre.evaluate(Fz=Fz[a], alpha=alpha[b], Vx=16.7)
            assert one["Fy_N"].shape == ()
            assert one["Fy_N"] == carpet["Fy_N"][a, b]
    # ISO-W sign convention of the usual coefficients: alpha > 0 gives Fy < 0.
    assert (carpet["Fy_N"][:, -1] < 0).all() and (carpet["Fy_N"][:, 0] > 0).all()


def test_cornering_stiffness_is_the_steepest_slope(source_dir):
    # K_ya = B C D is the slope of F_y0 at alpha = -S_Hy, its inflection: the steepest
    # slope of the pure-slip curve (kappa = 0, gamma = 0), found on a fine grid.
    tyre = beamtire.MagicFormula.load(source_dir / "examples" / TYRES[1])
    Fz = np.array([2000.0, 4000.0, 6000.0])
    alpha = np.linspace(-0.02, 0.02, 4001)
    r = tyre.evaluate(Fz=Fz[:, None], alpha=alpha[None, :], Vx=16.7)
    slope = np.diff(r["Fy_N"], axis=1) / np.diff(alpha)
    np.testing.assert_allclose(np.abs(slope).max(axis=1), np.abs(r["Kya_Nprad"][:, 0]),
                               rtol=1e-6)


def test_bad_inputs_and_files(source_dir, tmp_path):
    tyre = beamtire.MagicFormula.load(source_dir / "examples" / TYRES[1])
    with pytest.raises(ValueError, match="Fz_N"):
        tyre.evaluate(Fz=[1000.0, -1.0], Vx=10.0)
    with pytest.raises(ValueError, match="alpha_rad"):
        tyre.evaluate(Fz=1000.0, alpha=np.nan, Vx=10.0)
    with pytest.raises(ValueError):
        tyre.evaluate(Fz=[1.0, 2.0], alpha=[0.0, 0.1, 0.2], Vx=10.0)  # shapes do not broadcast
    with pytest.raises(ValueError, match="side"):
        tyre.evaluate(Fz=1000.0, Vx=10.0, side="middle")
    lines = (source_dir / "examples" / TYRES[1]).read_text().splitlines()
    at = next(k for k, l in enumerate(lines) if l.strip().startswith("FNOMIN"))
    lines[at] = "FNOMIN = abc"
    bad = tmp_path / "bad.tir"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(beamtire.TyreFileError) as e:
        beamtire.MagicFormula.load(bad)
    assert (e.value.file, e.value.line, e.value.key) == (str(bad), at + 1, "FNOMIN")
