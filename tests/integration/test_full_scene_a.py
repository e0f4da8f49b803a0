"""Scene A as `./flexdie run` runs it (cases/al1060_elastic_die.textproto, three processes, full
resolution) to its target h = 30, the end-to-end run. The target depends on the scene file's die
settings (Simo-Taylor volumetric energy, the wall surface, stabilization 1.5;
docs/validation-coupled.md, "The die's corner"), so this test is what keeps it reached. Asserted:
- exit 0, the last row at h = 30 and the reported heights landed to 1e-9 relative (r_out);
- profile_h19.5.csv and profile_h30.csv with the pole's mid-surface at z = 40.5 + h (1e-6 mm);
- the issue's physical bounds over every increment from h = 1: piston force = contact force on
  the sheet within 2 % (measured 0.21 %), penetration below 1 % of t0 (0.19 %);
- the pole thickness at h = 30 inside [0.52, 0.54]: the other clouds that reach h = 30 give
  0.5328 (H4, perturbed cloud) and 0.5361 (H1, 10x the bulk modulus); this run 0.5287;
- report.md, the plots and the ParaView collection written.
"""
import csv
import os
import subprocess
import tempfile
import unittest

from coupled_history import read_history

BIN = os.environ["FLEXDIE_BIN"]
SCENE = os.path.join(os.environ["FLEXDIE_SOURCE"], "cases", "al1060_elastic_die.textproto")


class FullSceneA(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = tempfile.mkdtemp(prefix="flexdie_scene_a_")
        cls.proc = subprocess.run([os.path.join(BIN, "flexdie-coupler"), "--scene", SCENE, "--launch",
                                   "--output", cls.out], capture_output=True, text=True, timeout=600)
        cls.rows = read_history(cls.out)
        print("scene A: %d increments, h = %.4f, pole thickness %.5f, piston force %.1f N"
              % (len(cls.rows), cls.rows[-1]["h"], cls.rows[-1]["pole_thickness"],
                 cls.rows[-1]["piston_force"]))

    def test_reaches_h_30_and_lands_on_the_reported_heights(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr[-2000:])
        self.assertAlmostEqual(self.rows[-1]["h"], 30.0, delta=30e-9)
        for h in (19.5, 30.0):
            self.assertTrue(any(abs(r["h"] - h) <= 1e-9 * h for r in self.rows), h)
            with open(os.path.join(self.out, "profile_h%g.csv" % h)) as f:
                pole = next(csv.DictReader(f))
            self.assertAlmostEqual(float(pole["z"]), 40.5 + h, delta=1e-6)

    def test_physical_bounds(self):
        for r in self.rows:
            if r["h"] < 1.0:
                continue
            with self.subTest(increment=r["increment"]):
                self.assertLessEqual(abs(r["piston_force"] - r["contact_force_z"]),
                                     0.02 * r["contact_force_z"])
                self.assertLess(r["contact.max_penetration"], 0.01 * 1.0)

    def test_pole_thickness_at_h_30(self):
        t = self.rows[-1]["pole_thickness"]
        self.assertGreater(t, 0.52)
        self.assertLess(t, 0.54)

    def test_outputs_written(self):
        for name in ("report.md", "history.png", "profiles.png", "die.png",
                     "al1060_elastic_die.pvd", "die_h30.vtp", "sheet_h30.vtp"):
            self.assertTrue(os.path.exists(os.path.join(self.out, name)), name)


if __name__ == "__main__":
    unittest.main()
