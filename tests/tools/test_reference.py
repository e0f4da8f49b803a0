"""The CalculiX reference (tools/flexdie_reference.py, speed-against-error issue).

- CalculiX's convention for axisymmetric reactions: one CAX4 element under confined uniaxial
  compression, whose exact axial force is E (1 - nu) / ((1 + nu)(1 - 2 nu)) eps pi R^2; the
  tool's WEDGE_TO_FULL times the printed reaction must equal it to 1e-5 (a uniform strain is
  exact in one bilinear element; ccx prints 7 digits).
- A coarse reference of scene A (tests/integration/scenes/coarse_scene_a.textproto, CAX8R die
  11 x 9, sheet 32 x 4, stroke 3.3) against flexdie's coarse run of the same scene at h = 5:
  two different discretisations of one problem, measured 0.39 % apart in stroke, 3.1 % in
  piston force and 0.11 % in pole thickness; asserted 1 %, 5 % and 0.5 %.
"""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

import flexdie_reference as reference

BIN = os.environ["FLEXDIE_BIN"]
SOURCE = os.environ["FLEXDIE_SOURCE"]
COARSE_A = os.path.join(SOURCE, "tests", "integration", "scenes", "coarse_scene_a.textproto")

CONFINED = """*NODE
1, 0, 0
2, 10, 0
3, 10, 10
4, 0, 10
*ELEMENT, TYPE=CAX4, ELSET=E
1, 1, 2, 3, 4
*NSET, NSET=BOT
1, 2
*NSET, NSET=TOP
3, 4
*NSET, NSET=ALL
1, 2, 3, 4
*MATERIAL, NAME=M
*ELASTIC
1000, 0.3
*SOLID SECTION, ELSET=E, MATERIAL=M
*BOUNDARY
ALL, 1, 1
BOT, 2, 2
*STEP
*STATIC
*BOUNDARY
TOP, 2, 2, -0.01
*NODE PRINT, NSET=BOT, TOTALS=ONLY
RF
*END STEP
"""


def at_height(rows, h, key):
    hs = [float(r["h"]) for r in rows]
    k = next(k for k in range(1, len(hs)) if hs[k - 1] < h <= hs[k])
    w = (h - hs[k - 1]) / (hs[k] - hs[k - 1])
    return float(rows[k - 1][key]) + w * (float(rows[k][key]) - float(rows[k - 1][key]))


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


class WedgeConvention(unittest.TestCase):
    def test_reaction_times_wedge_factor_is_the_full_ring_force(self):
        folder = tempfile.mkdtemp(prefix="flexdie_ccx_confined_")
        with open(os.path.join(folder, "c.inp"), "w") as f:
            f.write(CONFINED)
        subprocess.run(["ccx", "-i", "c"], cwd=folder, check=True, capture_output=True, timeout=60)
        with open(os.path.join(folder, "c.dat")) as f:
            fy = float([l for l in f if l.strip()][-1].split()[1])
        e, nu, eps, radius = 1000.0, 0.3, 0.001, 10.0
        exact = e * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) * eps * 3.141592653589793 * radius ** 2
        self.assertAlmostEqual(reference.WEDGE_TO_FULL * fy / exact, 1.0, delta=1e-5)


class CoarseSceneA(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="flexdie_reference_")
        subprocess.run([sys.executable, reference.__file__, COARSE_A, "--output",
                        os.path.join(cls.folder, "ccx"), "--die-elements", "11", "9",
                        "--sheet-elements", "32", "--stroke", "3.3", "--max-increment", "0.05",
                        "--initial-increment", "0.02"], check=True, timeout=240)
        subprocess.run([os.path.join(BIN, "flexdie-coupler"), "--scene", COARSE_A, "--launch",
                        "--output", os.path.join(cls.folder, "flexdie")], check=True, timeout=240,
                       capture_output=True)
        cls.ccx = read(os.path.join(cls.folder, "ccx", "history.csv"))
        cls.flexdie = read(os.path.join(cls.folder, "flexdie", "history.csv"))

    def test_the_reference_completes_its_stroke(self):
        with open(os.path.join(self.folder, "ccx", "reference.txt")) as f:
            self.assertIn("completed the stroke 3.3", f.read())
        self.assertAlmostEqual(float(self.ccx[-1]["stroke"]), 3.3, delta=1e-9)

    def test_stroke_and_piston_force_at_h5_agree_with_flexdie(self):
        for key, bound in (("stroke", 0.01), ("piston_force", 0.05)):
            a, b = at_height(self.ccx, 5.0, key), at_height(self.flexdie, 5.0, key)
            print("h = 5: %s CalculiX %.5g, flexdie %.5g (%+.2f %%)" % (key, a, b, 100 * (b / a - 1)))
            self.assertLess(abs(b / a - 1), bound)

    def test_pole_thickness_profile_at_h5_agrees_with_flexdie(self):
        a = read(os.path.join(self.folder, "ccx", "profile_h5.csv"))
        b = read(os.path.join(self.folder, "flexdie", "profile_h5.csv"))
        self.assertEqual(list(a[0].keys()), ["r0", "r", "z", "t", "eps_r", "eps_theta", "eps_t"])
        self.assertAlmostEqual(float(a[0]["z"]), float(b[0]["z"]), delta=1e-6)  # both land on h
        ta, tb = float(a[0]["t"]), float(b[0]["t"])
        print("h = 5: pole thickness CalculiX %.5f, flexdie %.5f" % (ta, tb))
        self.assertLess(abs(tb / ta - 1), 0.005)


if __name__ == "__main__":
    unittest.main()
