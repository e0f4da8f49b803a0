"""A third-party die that only follows the documented contract (tests/integration/linear_die.py:
linear elastic, written on the Python client, no residual-force correction and no equilibrium
iteration of its own) coupled with flexdie's sheet on coarse scene A, the paper's scheme
(tests/integration/scenes/python_die_scene_a.textproto), three processes.

The die is linear, so it is in equilibrium with the interface forces the coupler gave it; the
only out-of-balance force is their lag behind the penalty contact's total force, which the
coupler corrects (coupler/InterfaceForceCorrection.hpp). The piston reaction must then equal the
total contact force on the die (top and wall faces; the frictionless container wall takes no
axial force) within 0.1 % at every reported height: what is left is the lag of a single
increment (measured 0.037 % at h = 5 and 0.046 % at h = 8). Without the coupler's correction
the same die drifts to 1.3 % and 3.4 %.
"""
import os
import subprocess
import tempfile
import unittest

from coupled_history import read_history

BIN = os.environ["FLEXDIE_BIN"]
SCENE = os.path.join(os.environ["FLEXDIE_SOURCE"], "tests", "integration", "scenes",
                     "python_die_scene_a.textproto")


class PythonDieFollowingTheContract(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = tempfile.mkdtemp(prefix="flexdie_python_die_")
        subprocess.run([os.path.join(BIN, "flexdie-coupler"), "--scene", SCENE, "--launch",
                        "--output", cls.out], check=True, timeout=240)
        cls.rows = read_history(cls.out)

    def test_piston_force_equals_contact_force_at_every_reported_height(self):
        for h in (5.0, 8.0):
            rows = [r for r in self.rows if abs(r["h"] - h) <= 1e-9 * h]
            self.assertEqual(len(rows), 1, "h = %g landed once" % h)
            r = rows[0]
            with self.subTest(h=h):
                self.assertLessEqual(abs(r["piston_force"] - r["contact_force_z"]),
                                     1e-3 * r["contact_force_z"])

    def test_the_die_is_the_python_one(self):
        with open(os.path.join(self.out, "run.json")) as f:
            self.assertIn('"software": "linear_die.py 1.0"', f.read())
        self.assertTrue(os.path.exists(os.path.join(self.out, "die_h8.csv")))


if __name__ == "__main__":
    unittest.main()
