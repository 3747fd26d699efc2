# beamtire.MagicFormula.evaluate: one vectorised call equals `beamtire mf-eval` on the
# example grid (every column to its printed digits), broadcasts like NumPy, keeps the MF
# identities (cornering stiffness = slope of F_y at zero slip), returns the columns
# outputs= asks for, and its batch path agrees with the one-point path to rounding.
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
    # A slip far beyond the model without the limits: mf-eval's check and explanation.
    with pytest.raises(ValueError, match=r"non-finite result at point 1 .*Fx_N; .*kappa"):
        tyre.evaluate(Fz=1000.0, kappa=[0.1, 1e300], Vx=10.0, limits=False)
    lines = (source_dir / "examples" / TYRES[1]).read_text().splitlines()
    at = next(k for k, l in enumerate(lines) if l.strip().startswith("FNOMIN"))
    lines[at] = "FNOMIN = abc"
    bad = tmp_path / "bad.tir"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(beamtire.TyreFileError) as e:
        beamtire.MagicFormula.load(bad)
    assert (e.value.file, e.value.line, e.value.key) == (str(bad), at + 1, "FNOMIN")


def test_outputs_selects_the_returned_columns(source_dir):
    tyre = beamtire.MagicFormula.load(source_dir / "examples" / TYRES[2])
    alpha = np.radians(np.linspace(-10.0, 10.0, 5))
    kw = dict(Fz=np.array([3000.0, 5000.0])[:, None], alpha=alpha[None, :], Vx=16.7)
    full = tyre.evaluate(**kw)
    assert list(full) == beamtire.MagicFormula.columns  # default: all, mf-eval's order
    some = tyre.evaluate(**kw, outputs=["Mz_Nm", "Fy_N", "alpha_rad", "Fy_N"])
    assert list(some) == ["Mz_Nm", "Fy_N", "alpha_rad"]  # as asked, repeats dropped
    for name, values in some.items():
        assert values.shape == (2, 5)
        assert (values == full[name]).all(), name
    with pytest.raises(ValueError) as e:
        tyre.evaluate(**kw, outputs=["Fy_N", "Fy"])
    assert "unknown column 'Fy'" in str(e.value)
    for name in beamtire.MagicFormula.columns:
        assert name in str(e.value)  # the message lists every valid name
    with pytest.raises(TypeError, match="outputs"):
        tyre.evaluate(**kw, outputs="Fy_N")  # a name, not a list of names
    with pytest.raises(ValueError, match="outputs"):
        tyre.evaluate(**kw, outputs=[])


def dense_grid(F0):
    """Loads from 0 to beyond FZMAX, slips inside and beyond the limits, camber, turn
    slip, pressure, low and negative speed, given and estimated spin (as the C++ batch
    test's grid), as broadcastable axes."""
    Fz = np.array([0.0, 0.05, 0.5, 1.0, 1.8, 6.0]) * F0
    kappa = np.array([-1.2, -0.3, -0.05, 0.0, 0.02, 0.15, 0.9])
    alpha = np.array([-0.6, -0.2, -0.03, 0.0, 0.05, 0.3])
    gamma = np.array([-0.2, 0.0, 0.04, 0.3])
    cases = np.array([[0, 16.7, 0, 0], [0.3, 16.7, 0, 0], [0, 0.2, 0, 0], [0, -5, 0, 0],
                      [0, 16.7, 1.5e5, 60], [-0.5, 3, 2.6e5, 0], [0, 16.7, 4e5, 0]])
    ax = lambda v, k: v.reshape([-1 if i == k else 1 for i in range(5)])
    return dict(Fz=ax(Fz, 0), kappa=ax(kappa, 1), alpha=ax(alpha, 2), gamma=ax(gamma, 3),
                phit=ax(cases[:, 0], 4), Vx=ax(cases[:, 1], 4), p=ax(cases[:, 2], 4),
                omega=ax(cases[:, 3], 4))


@pytest.mark.parametrize("options", [{}, {"turn_slip": True}, {"limits": False},
                                     {"book_slip": True}, {"side": "right"},
                                     {"turn_slip": True, "limits": False, "side": "left"}])
def test_batch_path_agrees_with_the_one_point_path(source_dir, options):
    # The batch path (vector elementary functions) and the one-point path (the C
    # library's) evaluate the same expressions, so they agree to rounding: 1e-12
    # relative, or relative to 1e-3 of the channel's largest magnitude where a value
    # passes through zero (the tolerance of the C++ batch test).
    worst = 0.0
    examples = source_dir / "examples"
    for tyre_file in sorted((examples / "tir").glob("*.tir")) + [examples / TYRES[-1]]:
        tyre = beamtire.MagicFormula.load(tyre_file)
        grid = dense_grid(tyre.nominal_load_N)
        batch = tyre.evaluate(**grid, **options)
        one = tyre.evaluate(**grid, **options, batch=False)
        assert list(batch) == list(one) == beamtire.MagicFormula.columns
        for name in beamtire.MagicFormula.columns:
            b, s = batch[name], one[name]
            assert b.shape == (6, 7, 6, 4, 7)
            assert np.isfinite(b).all() and np.isfinite(s).all(), name
            ref = np.maximum(np.abs(s), 1e-3 * np.abs(s).max())
            err = np.abs(b - s) / np.where(ref > 0, ref, 1.0)
            assert err.max() <= 1e-12, (tyre_file.name, name, err.max())
            worst = max(worst, err.max())
    # Rounding differences were seen: batch=True is not the one-point path.
    assert worst > 0.0
