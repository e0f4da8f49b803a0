"""The refinement study (tools/flexdie_convergence.py, issue 21) against closed forms, and a run
of it on coarse scene A.

- richardson() on f_k = 1 + 3 (2/k)^p for p = 1.3 at k = 1, 2, 4 returns p and the limit 1
  (1e-12: the three values lie exactly on the model); a non-monotone sequence gives no estimate;
- refine() at k = 4 doubles the die's node intervals per direction (sqrt(4) = 2) and multiplies
  the sheet's elements by 4, and turns the output off;
- the tool on coarse scene A to h = 4 at k = 1 and 2 writes convergence.csv with one row per run,
  k = 2 with twice the sheet's elements, and the k = 1 row's force and pole thickness equal that
  run's history.csv at h = 4 (the landed row).
"""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

import flexdie_convergence as conv
from flexdie_reference import bodies, load_scene

SOURCE = os.environ["FLEXDIE_SOURCE"]
BUILD = os.environ["FLEXDIE_BUILD"]
COARSE_A = os.path.join(SOURCE, "tests", "integration", "scenes", "coarse_scene_a.textproto")


class Richardson(unittest.TestCase):
    def test_order_and_limit_of_an_exact_power_law(self):
        p = 1.3
        f = [1 + 3 * (2.0 / k) ** p for k in (1, 2, 4)]
        order, limit = conv.richardson(*f)
        self.assertAlmostEqual(order, p, delta=1e-12)
        self.assertAlmostEqual(limit, 1.0, delta=1e-12)

    def test_a_sequence_that_is_not_monotone_has_no_estimate(self):
        order, limit = conv.richardson(1.0, 0.9, 0.95)
        self.assertNotEqual(limit, limit)  # nan
        self.assertNotEqual(order, order)


class Refine(unittest.TestCase):
    def test_factor_four(self):
        base = load_scene(COARSE_A)
        die0, sheet0 = bodies(base)
        scene = conv.refine(base, 4)
        die, sheet = bodies(scene)
        self.assertEqual(die.nodes_radial - 1, 2 * (die0.nodes_radial - 1))
        self.assertEqual(die.nodes_axial - 1, 2 * (die0.nodes_axial - 1))
        self.assertEqual(sheet.elements, 4 * sheet0.elements)
        self.assertFalse(scene.output.vtk or scene.output.plots)


class Run(unittest.TestCase):
    def test_coarse_scene_a(self):
        out = tempfile.mkdtemp(prefix="flexdie_convergence_")
        done = subprocess.run([sys.executable, os.path.join(SOURCE, "tools", "flexdie_convergence.py"),
                               "--scene", COARSE_A, "--heights", "4", "--factors", "1", "2",
                               "--output", out, "--build", BUILD],
                              capture_output=True, text=True, timeout=240)
        self.assertEqual(done.returncode, 0, done.stderr[-2000:])
        with open(os.path.join(out, "convergence.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([float(r["k"]) for r in rows], [1.0, 2.0])
        with open(os.path.join(out, "k1", "history.csv")) as f:
            landed = [r for r in csv.DictReader(f) if abs(float(r["h"]) - 4) < 1e-6][0]
        self.assertEqual(float(rows[0]["piston_force"]), float(landed["piston_force"]))
        self.assertEqual(float(rows[0]["pole_thickness"]), float(landed["pole_thickness"]))
        sheet1 = bodies(load_scene(os.path.join(out, "k1", "scene.textproto")))[1]
        sheet2 = bodies(load_scene(os.path.join(out, "k2", "scene.textproto")))[1]
        self.assertEqual(sheet2.elements, 2 * sheet1.elements)
        self.assertIn("Cost: coupler wall time ~ DOFs^", done.stdout)


if __name__ == "__main__":
    unittest.main()
