#!/usr/bin/env python3
"""scripts/plot_sweep.py: the drawn lines carry the sweep's values grouped by the other
axes, a text axis becomes categories, failed cases leave gaps, and bad input exits 2."""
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
import matplotlib.pyplot as plt  # noqa: E402

HEAD = ("case,rig.x.velocity_mps,friction.law,status,message,wall_time_s,worker,"
        "Fx_final_N,sinkage_mean_m\n")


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
            "0,1.0,kinematic,completed,,0.1,job 0,-10.0,",
            "1,0.5,kinematic,completed,,0.1,job 0,-5.0,",
            "2,0.5,coulomb,completed,,0.1,job 1,-4.0,",
            "3,1.0,coulomb,failed,\"Newton, step 3\",0.1,job 1,,",
        ])

    def tearDown(self):
        self.tmp.cleanup()

    def test_lines_group_by_the_other_axes_sorted_along_the_first(self):
        keys, results, cases = plot_sweep.read_sweep(os.path.join(self.dir, "sweep.csv"))
        self.assertEqual(keys, ["rig.x.velocity_mps", "friction.law"])
        self.assertEqual(results, ["wall_time_s", "Fx_final_N", "sinkage_mean_m"])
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
        # sinkage_mean_m is empty in every row (no soil): no plot for it.
        self.assertEqual(sorted(os.listdir(out)),
                         ["Fx_final_N.png", "overview.png", "wall_time_s.png"])
        for name in os.listdir(out):
            with open(os.path.join(out, name), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_folder_without_sweep_csv_exits_2(self):
        empty = os.path.join(self.dir, "empty")
        os.makedirs(empty)
        r = subprocess.run([sys.executable, SCRIPT, empty, "--out", os.path.join(self.dir, "o")],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("sweep.csv", r.stderr)


if __name__ == "__main__":
    unittest.main()
