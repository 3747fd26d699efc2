#!/usr/bin/env python3
"""scripts/plot_sweep.py: the drawn lines carry the sweep's values grouped by the other
axes, a text axis becomes categories, failed cases leave gaps, axes are labelled with
names and units and no offset, a flat result is not stretched, a noise-level result is
skipped, the overview is not blank, and bad input exits 2."""
import math
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "plot_sweep.py")
sys.path.insert(0, os.path.dirname(SCRIPT))
import plot_sweep  # noqa: E402
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

HEAD = ("case,rig.x.velocity_mps,friction.law,status,message,wall_time_s,worker,"
        "Fz_max_N,Fx_final_N,Fy_final_N,sinkage_mean_m\n")


def write_sweep(folder, rows):
    with open(os.path.join(folder, "sweep.csv"), "w") as f:
        f.write(HEAD)
        for r in rows:
            f.write(r + "\n")


class PlotSweep(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        # 2 speeds x 2 laws, written out of order; case 3 failed.
        write_sweep(self.dir, [
            # Fz_max_N: 2980 N to 0.3 N (an offset axis would show +2.98e3); Fy_final_N:
            # round-off of a straight pull.
            "0,1.0,kinematic,completed,,0.1,job 0,2980.1,-10.0,3e-11,",
            "1,0.5,kinematic,completed,,0.1,job 0,2980.3,-5.0,-2e-10,",
            "2,0.5,coulomb,completed,,0.1,job 1,2980.2,-4.0,1e-12,",
            "3,1.0,coulomb,failed,\"Newton, step 3\",0.1,job 1,,,,",
        ])

    def tearDown(self):
        self.tmp.cleanup()

    def test_lines_group_by_the_other_axes_sorted_along_the_first(self):
        keys, results, cases = plot_sweep.read_sweep(os.path.join(self.dir, "sweep.csv"))
        self.assertEqual(keys, ["rig.x.velocity_mps", "friction.law"])
        self.assertEqual(results,
                         ["wall_time_s", "Fz_max_N", "Fx_final_N", "Fy_final_N", "sinkage_mean_m"])
        fig, ax = plt.subplots()
        plot_sweep.draw(ax, cases, keys, "Fx_final_N")
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        self.assertEqual(set(lines), {"friction.law = kinematic", "friction.law = coulomb"})
        kin = lines["friction.law = kinematic"]
        self.assertEqual(list(kin.get_xdata()), [0.5, 1.0])
        self.assertEqual(list(kin.get_ydata()), [-5.0, -10.0])
        cou = lines["friction.law = coulomb"]
        self.assertEqual(list(cou.get_xdata()), [0.5, 1.0])
        self.assertEqual(cou.get_ydata()[0], -4.0)
        self.assertTrue(math.isnan(cou.get_ydata()[1]))  # the failed case: a gap
        plt.close(fig)

    def test_axes_have_names_and_units_and_no_offset(self):
        keys, _, cases = plot_sweep.read_sweep(os.path.join(self.dir, "sweep.csv"))
        fig, ax = plt.subplots()
        plot_sweep.draw(ax, cases, keys, "Fz_max_N")
        self.assertEqual(ax.get_xlabel(), "towing speed $v_x$ (m/s)")
        self.assertEqual(ax.get_ylabel(), "peak $F_z$ (N)")
        fig.canvas.draw()
        self.assertFalse(ax.yaxis.get_major_formatter().get_useOffset())
        self.assertEqual(ax.yaxis.get_major_formatter().get_offset(), "")
        # 0.2 N of 2980 N is drawn flat: the axis spans at least 5 % of 2980 N.
        lo, hi = ax.get_ylim()
        self.assertGreaterEqual(hi - lo, 0.05 * 2980.0)
        self.assertTrue(lo < 2980.1 and 2980.3 < hi)
        plt.close(fig)
        # A key without a name of its own: by its unit suffix; a result in other units.
        self.assertEqual(plot_sweep.key_label("tyre.k_r_axial_Npm"), "tyre.k_r_axial (N/m)")
        self.assertEqual(plot_sweep.result_label("slip_angle_final_rad"),
                         (r"final slip angle $\alpha$ (deg)", 180.0 / math.pi))

    def test_text_axis_is_drawn_as_categories(self):
        keys, _, cases = plot_sweep.read_sweep(os.path.join(self.dir, "sweep.csv"))
        fig, ax = plt.subplots()
        plot_sweep.draw(ax, cases, ["friction.law", "rig.x.velocity_mps"], "Fx_final_N")
        self.assertEqual([t.get_text() for t in ax.get_xticklabels()], ["kinematic", "coulomb"])
        plt.close(fig)

    def test_command_writes_one_png_per_result_and_an_overview(self):
        out = os.path.join(self.dir, "plots")
        r = subprocess.run([sys.executable, SCRIPT, self.dir, "--out", out],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("case 3 failed", r.stdout)
        # sinkage_mean_m is empty in every row (no soil), Fy_final_N at noise level: no
        # plot for them.
        self.assertIn("skipped at noise level in every case: Fy_final_N", r.stdout)
        self.assertEqual(sorted(os.listdir(out)),
                         ["Fx_final_N.png", "Fz_max_N.png", "overview.png", "wall_time_s.png"])
        for name in os.listdir(out):
            img = mpimg.imread(os.path.join(out, name))
            rgb = img[:, :, :3]
            # The data are drawn in colour (axes and text are grey): not blank.
            colour = (rgb.max(axis=2) - rgb.min(axis=2) > 0.25).mean()
            self.assertGreater(colour, 0.001, f"{name}: blank")

    def test_folder_without_sweep_csv_exits_2(self):
        empty = os.path.join(self.dir, "empty")
        os.makedirs(empty)
        r = subprocess.run([sys.executable, SCRIPT, empty, "--out", os.path.join(self.dir, "o")],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("sweep.csv", r.stderr)


if __name__ == "__main__":
    unittest.main()
