#!/usr/bin/env python3
"""scripts/plot_results.py time history on a hand-made hub.csv: the channels that vary get
a panel and the constant ones do not (the rule of scripts/plot_channels.py: a range
below 0.5 % of the magnitude and below the unit's floor is constant), a ripple is not
stretched over its panel, and the PNG has data drawn in every panel."""
import math
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import plot_results  # noqa: E402

plot_results.load_matplotlib()
import matplotlib.image as mpimg  # noqa: E402

COLUMNS = ["step", "t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "omega_radps", "slip",
           "slip_angle_rad", "Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"]


def write_hub(folder, rows):
    with open(os.path.join(folder, "hub.csv"), "w") as f:
        f.write(",".join(COLUMNS) + "\n")
        for r in rows:
            f.write(",".join(repr(r.get(c, 0.0)) for c in COLUMNS) + "\n")


def lateral_run(n=501, fz_ripple=1.0):
    """A side-slip run: F_y, M_z, v_x and the slip angle build up; F_z = 4000 N with a
    ripple of fz_ripple N, z = 0.3 m with a 2 um ripple, no spin-plane slip."""
    rows = []
    for k in range(n):
        t = 0.01 * k
        s = 1.0 - math.exp(-t / 0.5)
        rows.append({"step": k, "t_s": t, "x_m": 2.0 * t, "z_m": 0.3 + 2e-6 * math.sin(40 * t),
                     "vx_mps": 4.0 * s, "omega_radps": 13.0 * s,
                     "slip_angle_rad": -math.radians(3.0) * s, "Fy_N": 2500.0 * s,
                     "Fz_N": 4000.0 + fz_ripple * math.sin(30 * t), "Mz_Nm": -40.0 * s})
    return rows


class TimeHistory(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.figs = []
        self.real_save = plot_results.save

        def keep(fig, path, written):  # the figure is inspected, then saved as usual
            self.figs.append(fig)
            fig.savefig(path, dpi=plot_results.DPI)
            written.append(path)

        plot_results.save = keep

    def tearDown(self):
        plot_results.save = self.real_save
        for f in self.figs:
            plot_results.plt.close(f)
        self.tmp.cleanup()

    def draw(self, rows):
        write_hub(self.dir, rows)
        written = []
        plot_results.plot_time_history(self.dir, self.dir, "test", written)
        fig = self.figs[-1]
        panels = {ax.get_ylabel(): ax for ax in fig.axes if ax.get_visible()}
        return written, panels

    def test_varying_channels_get_panels_and_constant_ones_do_not(self):
        written, panels = self.draw(lateral_run())
        labels = " | ".join(panels)
        for sym in ("$F_y$", "$M_z$", r"$\alpha$", "$v_x$", r"$\omega$"):
            self.assertTrue(any(sym in k for k in panels), f"{sym} not drawn: {labels}")
        # 1 N on 4000 N (0.025 %), 2 um of hub height, and the zero channels: constant.
        for sym in ("$F_z$", "$F_x$", "$M_x$", "$M_y$", r"$\kappa$", "$z$", "$v_y$"):
            self.assertFalse(any(sym in k for k in panels), f"{sym} drawn: {labels}")
        self.assertIn("  drawn: Fy_N Mz_Nm slip_angle_rad vx_mps omega_radps", written)
        const = [w for w in written if w.startswith("  constant:")][0].split()[1:]
        self.assertEqual(set(const), {"Fx_N", "Fz_N", "Mx_Nm", "My_Nm", "slip", "vy_mps", "z_m"})
        # Every panel has its data line, in its limits.
        for label, ax in panels.items():
            (line,) = ax.get_lines()
            lo, hi = ax.get_ylim()
            y = line.get_ydata()
            self.assertTrue(lo <= min(y) and max(y) <= hi, label)

    def test_a_ripple_is_not_stretched_over_its_panel(self):
        # F_z 4000 N +- 15 N (0.75 % peak to peak): drawn, on an axis at least 5 % of
        # 4015 N wide (200 N), not autoscaled to the 30 N ripple.
        _, panels = self.draw(lateral_run(fz_ripple=15.0))
        (fz,) = [ax for k, ax in panels.items() if "$F_z$" in k]
        lo, hi = fz.get_ylim()
        self.assertGreaterEqual(hi - lo, 0.05 * 4014.0)
        self.assertLess(lo, 3985.0)
        self.assertGreater(hi, 4015.0)
        self.assertFalse(fz.yaxis.get_major_formatter().get_useOffset())

    def test_nothing_varying_still_draws_the_load_and_the_height(self):
        rows = [{"step": k, "t_s": 0.01 * k, "z_m": 0.3, "Fz_N": 1500.0} for k in range(50)]
        written, panels = self.draw(rows)
        self.assertEqual(len(panels), 2, list(panels))
        self.assertIn("  drawn: Fz_N z_m", written)

    def test_png_is_not_blank(self):
        written, panels = self.draw(lateral_run())
        img = mpimg.imread(written[0])
        rgb = img[:, :, :3]
        # Data lines are in colour (axes and text are grey): every panel has some.
        colour = rgb.max(axis=2) - rgb.min(axis=2) > 0.25
        fig = self.figs[-1]
        h = img.shape[0]
        for label, ax in panels.items():
            b = ax.get_window_extent()
            box = colour[int(h - b.y1):int(h - b.y0), int(b.x0):int(b.x1)]
            self.assertGreater(box.mean(), 0.003, f"panel {label}: no data drawn")
        self.assertEqual(fig.dpi, plot_results.DPI)


if __name__ == "__main__":
    unittest.main()
