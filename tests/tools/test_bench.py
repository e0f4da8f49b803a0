"""The bench (tools/flexdie_bench.py, speed-against-error issue): its error measures against
closed forms, and a quick run of it on coarse scene A.

- fit_exponent on y = 3 x^1.5 returns 1.5 (1e-12);
- errors(): a run against itself is 0 in all four measures; a profile thicker by d everywhere
  has RMS d / t0, pole error d / t, and a history with every stroke 2 % larger has stroke
  error 0.02 (1e-12: linear interpolation of linear data is exact);
- `flexdie_bench.py --quick` on coarse scene A writes results.csv with one row per run, the
  run reached h = 15, and wall time and increments are filled.
"""
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import flexdie_bench as bench

SOURCE = os.environ["FLEXDIE_SOURCE"]
BUILD = os.environ["FLEXDIE_BUILD"]
COARSE_A = os.path.join(SOURCE, "tests", "integration", "scenes", "coarse_scene_a.textproto")


def write(path, keys, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        w.writerows(rows)


def fake_run(folder, thickness_shift=0.0, stroke_scale=1.0):
    os.makedirs(folder, exist_ok=True)
    write(os.path.join(folder, "history.csv"), ["h", "stroke", "piston_force", "pole_thickness"],
          [[h, stroke_scale * 0.7 * h, 1000.0 * h, 1.0 - 0.01 * h] for h in range(0, 21)])
    write(os.path.join(folder, "profile_h15.csv"), ["r0", "r", "z", "t", "eps_r", "eps_theta", "eps_t"],
          [[r0, r0, 0, 0.85 + 0.001 * r0 + thickness_shift, 0, 0, 0] for r0 in range(0, 51)])


class ErrorMeasures(unittest.TestCase):
    def test_exponent_of_a_power_law(self):
        self.assertAlmostEqual(bench.fit_exponent([(x, 3 * x ** 1.5) for x in (10, 40, 160)]), 1.5,
                               delta=1e-12)

    def test_measures_against_manufactured_runs(self):
        base = tempfile.mkdtemp(prefix="flexdie_bench_errors_")
        fake_run(os.path.join(base, "ref"))
        fake_run(os.path.join(base, "same"))
        fake_run(os.path.join(base, "thicker"), thickness_shift=0.004, stroke_scale=1.02)
        same = bench.errors(os.path.join(base, "same"), os.path.join(base, "ref"), 15.0, 1.0)
        for key in ("pole_t", "profile_rms", "stroke", "force"):
            self.assertEqual(same[key], 0.0, key)
        e = bench.errors(os.path.join(base, "thicker"), os.path.join(base, "ref"), 15.0, 1.0)
        self.assertAlmostEqual(e["profile_rms"], 0.004, delta=1e-12)
        self.assertAlmostEqual(e["pole_t"], 0.004 / 0.85, delta=1e-12)
        self.assertAlmostEqual(e["stroke"], 0.02, delta=1e-12)
        self.assertAlmostEqual(e["force"], 0.0, delta=1e-12)


class QuickBench(unittest.TestCase):
    def test_quick_bench_on_coarse_scene_a(self):
        out = tempfile.mkdtemp(prefix="flexdie_bench_quick_")
        subprocess.run([sys.executable, bench.__file__, "--build", BUILD, "--quick", "--scenes", "A",
                        "--scene-file", "A=" + COARSE_A, "--reference", "skip", "--no-docs",
                        "--output", out], check=True, timeout=240, capture_output=True)
        with open(os.path.join(out, "results.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([r["variant"] for r in rows], ["default", "die x0.5"])
        for r in rows:
            self.assertEqual(r["reached"], "1")
            self.assertGreater(float(r["wall_s"]), 0)
            self.assertGreater(int(r["increments"]), 10)
        # Python round() halves to even: (12 - 1) x 0.5 = 5.5 -> 6, (10 - 1) x 0.5 = 4.5 -> 4.
        self.assertEqual(int(rows[1]["die_nodes"]), 7 * 5)
        shutil.rmtree(out)


if __name__ == "__main__":
    unittest.main()
