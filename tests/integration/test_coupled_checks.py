"""Physical checks of a coupled forming run, on coarse versions of scenes A
and B (tests/integration/scenes/coarse_scene_a.textproto: 12 x 10 die nodes, 16 sheet
elements; coarse_scene_b.textproto: 13 x 11 die nodes, 26 sheet elements; both to h = 8)
through the real three processes (`flexdie-coupler --launch`). Each check reads
history.csv, one row per committed increment:

- force balance: the die's piston reaction equals the contact force on the sheet within 2 %
  (both are full 360-degree rings; they differ by the die's out-of-balance force);
- penetration: the largest penetration of an active contact point never exceeds 1 % of t0;
- die volume: the change of the volume enclosed by the die's deformed boundary equals
  -p / K (p the volume-weighted mean pressure, K the bulk modulus) within 5 %, once it is
  larger than 1e-3 (below that the polygon's chord error of the bulging top face matters);
- sheet volume: the metal volume is conserved within 0.5 % (plastic flow is isochoric; the
  elastic part is ~1e-3);
- equilibrium drift: each participant's out-of-balance force relative to its external force
  stays below 1 % through the whole run, with the scenes' two equilibrium iterations per
  increment; with none (the paper's scheme, CoarseSceneAPaperScheme) from h = 4 only;
- the reported heights are landed exactly and the run completes;
- sensitivity (separate runs of variants of the same scene): halving both r2 limits (sheet and
  die, 0.002 -> 0.001) changes the pole thickness at h = 8 by < 1 %; halving or doubling both
  penalty factors (300 -> 150, 600) changes it by < 0.5 %.
"""
import os
import re
import subprocess
import tempfile
import unittest

from coupled_history import read_history

BIN = os.environ["FLEXDIE_BIN"]
SCENES = os.path.join(os.environ["FLEXDIE_SOURCE"], "tests", "integration", "scenes")
SCENE = os.path.join(SCENES, "coarse_scene_a.textproto")


def run(scene, out):
    subprocess.run([os.path.join(BIN, "flexdie-coupler"), "--scene", scene, "--launch",
                    "--output", out], check=True, timeout=300)
    return read_history(out)


class CoupledChecks:
    """The checks every coupled scene must pass; a subclass names the scene, t0 and K."""
    scene = t0 = bulk = None

    @classmethod
    def setUpClass(cls):
        cls.out = tempfile.mkdtemp(prefix="flexdie_checks_")
        cls.rows = run(cls.scene, cls.out)

    def test_reaches_its_target_height_exactly(self):
        self.assertAlmostEqual(self.rows[-1]["h"], 8.0, delta=1e-9 * 8)
        for h in (5.0, 8.0):
            self.assertTrue(any(abs(r["h"] - h) <= 1e-9 * h for r in self.rows))
            self.assertTrue(os.path.exists(os.path.join(self.out, "profile_h%g.csv" % h)))

    def test_piston_force_equals_contact_force(self):
        for r in self.rows:
            with self.subTest(increment=r["increment"]):
                self.assertLessEqual(abs(r["piston_force"] - r["contact_force_z"]),
                                     0.02 * r["contact_force_z"])

    def test_penetration_stays_below_one_percent_of_t0(self):
        worst = max(r["contact.max_penetration"] for r in self.rows)
        self.assertLessEqual(worst, 0.01 * self.t0)

    def test_die_volume_follows_its_bulk_modulus(self):
        checked = 0
        for r in self.rows:
            if abs(r["die_volume_change"]) < 1e-3:
                continue
            checked += 1
            with self.subTest(increment=r["increment"]):
                predicted = -r["die_mean_pressure"] / self.bulk
                self.assertLessEqual(abs(r["die_volume_change"] / predicted - 1), 0.05)
        self.assertGreater(checked, 10)

    def test_sheet_metal_volume_is_conserved(self):
        for r in self.rows:
            self.assertLessEqual(abs(r["sheet_volume_change"]), 0.005)

    def drift_violations(self, from_height):
        return [(r["increment"], r["h"], r["residual_norm.sheet"], r["residual_norm.die"])
                for r in self.rows if r["h"] >= from_height and
                max(r["residual_norm.sheet"], r["residual_norm.die"]) >= 0.01]


class CoarseSceneA(CoupledChecks, unittest.TestCase):
    scene = SCENE
    t0 = 1.0
    bulk = 10.0 / (3 * 0.02)  # K = E / (3 (1 - 2 nu)), E = 10, nu = 0.49 [MPa]

    def test_equilibrium_drift_stays_below_one_percent_from_h_4(self):
        self.assertEqual(self.drift_violations(4.0), [])

    # With the scene's two equilibrium iterations per increment: 0.16 % at most over the whole
    # run (measured; the paper's scheme leaves 70 % in increment 1 and 3.9 % from h = 2, see
    # CoarseSceneAPaperScheme).
    def test_equilibrium_drift_stays_below_one_percent_through_the_run(self):
        self.assertEqual(self.drift_violations(0.0), [])

    def test_no_contact_chatter(self):
        self.assertEqual(max(r["contact.chatter"] for r in self.rows), 0)



class CoarseSceneB(CoupledChecks, unittest.TestCase):
    """Coarse scene B: Mooney-Rivlin pad, mu = 0.1 on both pairs, the rigid die ring."""
    scene = os.path.join(SCENES, "coarse_scene_b.textproto")
    t0 = 0.978
    bulk = 2000.0

    # With the scene's two equilibrium iterations: 0.23 % at most over the whole run (measured;
    # the paper's scheme: 15 %, 12 % from h = 4, after sheet points land on the ring's fillet).
    def test_equilibrium_drift_stays_below_one_percent_through_the_run(self):
        self.assertEqual(self.drift_violations(0.0), [])

    def test_no_contact_chatter(self):
        """No chatter hold after the first increment (measured: none; before the die's
        stabilization 1.5 one hold at h = 5.94, a point on the fillet). In the first increment
        every die point starts with zero normal force, so its friction cone has zero radius and
        stick against slip is undetermined: with the stiffer stabilization 6 of the 12 touching
        points flip three times there and are held in contact for that increment (the damping of
        docs/architecture.md, counted in history.csv). A hold is never more than one per active point."""
        first = self.rows[0]
        self.assertLessEqual(first["contact.chatter"], first["contact.active"])
        self.assertEqual(max(r["contact.chatter"] for r in self.rows[1:]), 0)


class CoarseSceneAPaperScheme(unittest.TestCase):
    """Coarse scene A with numerics.equilibrium_iterations: 0, the paper's static-explicit
    scheme (the default for scenes that do not ask for iterations): the out-of-balance force
    enters the next increment's right-hand side only, divided by the last r_min clamped to
    [0.02, 1]."""

    @classmethod
    def setUpClass(cls):
        folder = tempfile.mkdtemp(prefix="flexdie_paper_scheme_")
        path = os.path.join(folder, "coarse_scene_a_paper_scheme.textproto")
        with open(path, "w") as f:
            f.write(open(SCENE).read().replace("equilibrium_iterations: 2",
                                               "equilibrium_iterations: 0"))
        cls.rows = run(path, os.path.join(folder, "out"))
    drift_violations = CoupledChecks.drift_violations

    def test_reaches_its_target_height_exactly(self):
        self.assertAlmostEqual(self.rows[-1]["h"], 8.0, delta=1e-9 * 8)

    def test_equilibrium_drift_stays_below_one_percent_from_h_4(self):  # measured 0.64 %
        self.assertEqual(self.drift_violations(4.0), [])

    # The scheme's limit: between h = 2 and 3, while the clamp's plastic hinge forms point by
    # point (r1 steps), the sheet's out-of-balance force reaches 3.7 % of its external force
    # (a few kN then): the membrane stretch 1/2 (dw/L)^2 of the clamp element, second order in
    # the step, of which R / r_est leaves half after each r1 step of 0.01
    # (docs/validation-coupled.md, "What the drift is"). The equilibrium iterations remove it.
    @unittest.expectedFailure
    def test_equilibrium_drift_stays_below_one_percent_from_h_2(self):
        self.assertEqual(self.drift_violations(2.0), [])


class EquilibriumIteration(unittest.TestCase):
    """numerics.equilibrium_iterations: 4 on coarse scene A's first 8 increments
    (scenes/equilibrium_iteration_a.textproto). residual_norm.committed is the out-of-balance
    force the static-explicit trial step leaves (0.57 in increment 1: the clamp element's
    membrane stretch, second order in the step); residual_norm is what is left after the
    iteration (Newton for the sheet, modified Newton for the die, whose hyperelastic tangent
    hardly changes within a step; it stops below 1e-5). Increments 1-3 are elastic: measured
    1.4e-8 to 4.5e-8, bound 1e-6 (20 x above, 10^5 x below the trial's). In increments 4-7 the
    clamp element yields inside the step (r1): the sheet redoes its stress update from the
    increment's start with the whole step, as an implicit return mapping would, and the
    iteration leaves 3.6e-8 to 7.6e-6; bound 1e-4. (Applied as increments of their own, the
    corrections would unload the plastic points they strain backwards.)
    Increment 8 is the end: no iteration on a landing increment, whose h must stay where r_out
    put it. A run with no iteration is the paper's scheme, checked by the classes above."""

    @classmethod
    def setUpClass(cls):
        cls.rows = run(os.path.join(SCENES, "equilibrium_iteration_a.textproto"),
                       tempfile.mkdtemp(prefix="flexdie_equilibrium_"))

    def test_elastic_steps_converge_to_round_off(self):
        for r in self.rows[:3]:
            with self.subTest(increment=r["increment"]):
                self.assertGreater(r["residual_norm.committed"], 0.2)
                self.assertLess(r["residual_norm"], 1e-6)
                self.assertEqual(r["equilibrium.reverted"], 0)

    def test_steps_through_yield_converge_below_1e_4(self):
        for r in self.rows[3:7]:
            with self.subTest(increment=r["increment"]):
                self.assertGreater(r["residual_norm.committed"], 0.05)
                self.assertLess(r["residual_norm"], 1e-4)

    def test_no_iteration_on_the_landing_increment(self):
        self.assertEqual(len(self.rows), 8)
        self.assertEqual(self.rows[-1]["residual_norm.committed"], "")


class Sensitivity(unittest.TestCase):
    """Variants of the coarse scene written next to their output; pole thickness at h = 8."""

    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="flexdie_coarse_a_variants_")
        cls.text = open(SCENE).read()

    def pole_thickness(self, name, text):
        path = os.path.join(self.folder, name + ".textproto")
        with open(path, "w") as f:
            f.write(text)
        rows = run(path, os.path.join(self.folder, name))
        self.assertAlmostEqual(rows[-1]["h"], 8.0, delta=1e-9 * 8)
        return rows[-1]["pole_thickness"]

    def with_penalty(self, factor):
        return self.text.replace(
            "numerics {", "numerics { normal_penalty_factor: %g tangential_penalty_factor: %g"
            % (factor, factor), 1)

    def test_halving_r2_changes_the_pole_thickness_by_less_than_one_percent(self):
        base = self.pole_thickness("base", self.text)
        values = re.findall(r"strain_increment_limit: ([0-9.e-]+)", self.text)
        self.assertEqual(len(values), 2)  # the sheet's and the die's
        halved = re.sub(r"strain_increment_limit: ([0-9.e-]+)",
                        lambda m: "strain_increment_limit: %g" % (float(m.group(1)) / 2), self.text)
        t = self.pole_thickness("r2_halved", halved)
        print("pole thickness at h = 8: r2 %s %.6f, halved %.6f (%+.3f %%)"
              % (values[0], base, t, 100 * (t / base - 1)))
        self.assertLess(abs(t / base - 1), 0.01)

    def test_penalty_factors_do_not_change_the_answer(self):
        base = self.pole_thickness("penalty_300", self.with_penalty(300))
        for factor in (150, 600):
            t = self.pole_thickness("penalty_%d" % factor, self.with_penalty(factor))
            print("pole thickness at h = 8: penalty 300 %.6f, %d %.6f (%+.3f %%)"
                  % (base, factor, t, 100 * (t / base - 1)))
            self.assertLess(abs(t / base - 1), 0.005)


if __name__ == "__main__":
    unittest.main()
