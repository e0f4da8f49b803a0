"""Hard variants H1-H6 of docs/architecture.md (cases/hard/), coarse, through the real three
processes (issue 21: every variant reaches its target). Each case file is read with the scene
schema and coarsened here (die 12 x 10 nodes and 16 sheet elements for scene A variants, 13 x 11
and 26 for scene B's), to the case's own target h; H6 keeps its own resolutions: the quarter one
runs as it is, the 4x one runs 3 increments (~8 s each). Every variant must reach its target h
exactly, every row of history.csv must be finite, and the largest contact penetration within
1 % of t0. Two do not reach it yet (H1 at nu = 0.4999: the penetration guard at h = 29.34; H5:
r2 at h = 18.1; docs/validation-coupled.md, "The die's corner"): as open cases they must reach
it or stop with their diagnostic past a regression floor (OpenCase). A run that
breaks down instead must exit non-zero with a diagnostic naming the increment: the guard test
provokes one (a penalty 1000x too small) and checks the message and that history.csv is kept.
The full-resolution outcomes are measured by `./flexdie bench --hard` (docs/validation.md).
"""
import csv
import math
import os
import subprocess
import tempfile
import unittest

from google.protobuf import text_format

import die_pb2
import sheet_pb2
from flexdie import participant as fp

BIN = os.environ["FLEXDIE_BIN"]
CASES = os.path.join(os.environ["FLEXDIE_SOURCE"], "cases")
HARD = os.path.join(CASES, "hard")


def load(name, folder=HARD):
    return fp.load_scene(os.path.join(folder, name + ".textproto"))


def die_of(scene):
    """The die's body (editable in place)."""
    return fp.body(scene, "die", die_pb2.die)


def sheet_of(scene):
    """The sheet's body (editable in place)."""
    return fp.body(scene, "sheet", sheet_pb2.sheet)


def coarsen(scene, h=None):
    """The coarse version of a hard variant, to `h` (default: its own target)."""
    h = h if h is not None else scene.end.bulge_height
    b_like = any(tool.name == "die_ring" for tool in scene.rigid_tool)
    die_of(scene).nodes_radial, die_of(scene).nodes_axial = (13, 11) if b_like else (12, 10)
    sheet_of(scene).elements = 26 if b_like else 16
    return to_height(scene, h)


def to_height(scene, h):
    scene.end.bulge_height = h
    del scene.report.bulge_heights[:]
    scene.report.bulge_heights.append(h)
    return scene


def run(scene, folder):
    scene.output.vtk = scene.output.plots = False  # history.csv is all these tests read
    path = os.path.join(folder, scene.name + ".textproto")
    with open(path, "w") as f:
        f.write(text_format.MessageToString(scene))
    out = os.path.join(folder, scene.name)
    proc = subprocess.run([os.path.join(BIN, "flexdie-coupler"), "--scene", path, "--launch",
                           "--output", out], capture_output=True, text=True, timeout=600)
    with open(os.path.join(out, "history.csv")) as f:
        rows = list(csv.DictReader(f))
    return proc, rows


class HardCase:
    """One variant: `name` of the case file in `source`, `prepare` makes its coarse version."""
    name = None
    source = HARD

    def prepare(self, scene):
        return coarsen(scene)

    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="flexdie_hard_")
        cls.scene = cls.prepare(cls, load(cls.name, cls.source))
        cls.proc, cls.rows = run(cls.scene, cls.folder)

    def test_outcome(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr[-2000:])
        if self.scene.end.HasField("bulge_height"):
            self.assertAlmostEqual(float(self.rows[-1]["h"]), self.scene.end.bulge_height,
                                   delta=1e-9 * self.scene.end.bulge_height)

    def test_every_number_is_finite(self):
        for row in self.rows:
            for key, value in row.items():
                if key != "limit" and value != "":
                    self.assertTrue(math.isfinite(float(value)), (row["increment"], key, value))

    def test_penetration_stays_below_one_percent_of_t0(self):
        worst = max(float(r["contact.max_penetration"]) for r in self.rows)
        print("%s: %d increments, h = %s, max penetration %.3g %% t0"
              % (self.name, len(self.rows), self.rows[-1]["h"], 100 * worst / sheet_of(self.scene).thickness))
        self.assertLessEqual(worst, 0.01 * sheet_of(self.scene).thickness)


class H1DieNu0499(HardCase, unittest.TestCase):
    name = "h1_nu0499"


class OpenCase:
    """A variant that does not reach its target yet (issue 21): it must reach it, or stop past
    `floor` with the diagnostic `stop` naming its increment: the last history row's + `offset`
    (the penetration guard names the committed row that broke the bound, 0; an r_min stop the
    increment that could not be taken, 1). The floor is where it stops today less a margin for
    another machine's rounding."""
    floor = None
    stop = None
    offset = 1

    def test_outcome(self):
        if self.proc.returncode == 0:
            return super().test_outcome()
        print("%s: open case, stopped at h = %s" % (self.name, self.rows[-1]["h"]))
        self.assertIn(self.stop, self.proc.stderr)
        self.assertIn("increment %d: " % (int(self.rows[-1]["increment"]) + self.offset),
                      self.proc.stderr)
        self.assertGreater(float(self.rows[-1]["h"]), self.floor)


class H1DieNu04999(OpenCase, HardCase, unittest.TestCase):
    """Open: the penetration guard stops it at h = 29.34 (1.23 % of t0 at increment 677, in one
    increment from 3e-5 mm, where a die point passes a node of the 16-element sheet; at full
    resolution it reaches h = 30 with 0.075 %). The rows before the stop keep the bound."""
    name = "h1_nu04999"
    floor = 25.0
    stop = "exceeds numerics.max_penetration_fraction"
    offset = 0

    def test_penetration_stays_below_one_percent_of_t0(self):
        rows = self.rows if self.proc.returncode == 0 else self.rows[:-1]
        worst = max(float(r["contact.max_penetration"]) for r in rows)
        self.assertLessEqual(worst, 0.01 * sheet_of(self.scene).thickness)


class H2ThinSheet(HardCase, unittest.TestCase):
    name = "h2_thin_sheet"


class H3Friction05(HardCase, unittest.TestCase):
    name = "h3_friction05"


class H4PerturbedCloud(HardCase, unittest.TestCase):
    name = "h4_perturbed_cloud"


class H5SoftDie(OpenCase, HardCase, unittest.TestCase):
    """Open: r_min falls below min_step_fraction at h = 18.1 (r2 at a top-face node of the die,
    whose tangent has negative modes along the top face under |p| ~ 10 G)."""
    name = "h5_soft_die"
    floor = 15.0
    stop = "below min_step_fraction"


class HypoelasticDie(HardCase, unittest.TestCase):
    name = "a_hypoelastic_die"


class H6QuarterResolution(HardCase, unittest.TestCase):
    """The quarter-resolution case runs as it is, to its own h = 30: with the nodal-integration
    die it must reach it, landing exactly (the outcome measured: 30 in about 10 s)."""
    name = "h6_quarter_resolution"

    def prepare(self, scene):
        return scene


class H6QuarterResolutionBackgroundCells(HardCase, unittest.TestCase):
    """The same case with the background-cell die and the die model before the corner fixes
    (volumetric energy kappa/2 (J - 1)^2, no wall-face contact points): it stops at h = 29.22
    (increment 2159) with r_min below min_step_fraction, the die crushed in its corner cell
    (smallest det F 0.13). With the scene's own die it reaches h = 30. The diagnostic must say
    so and name the increment of the last history row + 1."""
    name = "h6_quarter_resolution"

    def prepare(self, scene):
        scene.name = "h6_quarter_resolution_background_cells"
        die_of(scene).meshfree.integration = die_of(scene).meshfree.BACKGROUND_CELLS
        die_of(scene).mooney_rivlin.volumetric = die_of(scene).mooney_rivlin.QUADRATIC
        die_of(scene).ClearField("wall_surface_depth")
        kept = [c for c in scene.contact if c.slave != "die.wall"]
        del scene.contact[:]
        scene.contact.extend(kept)
        return scene

    def test_outcome(self):
        self.assertNotEqual(self.proc.returncode, 0)
        last = int(self.rows[-1]["increment"])
        self.assertIn("increment %d: r_min = " % (last + 1), self.proc.stderr)
        self.assertIn("likely cause: the die is crushed locally", self.proc.stderr)
        self.assertGreater(float(self.rows[-1]["h"]), 25.0)
        self.assertLess(float(self.rows[-1]["die_min_jacobian"]), 0.25)

    def test_the_last_committed_state_is_written_at_the_stop(self):
        """Both participants write their last committed state under the tag "stop": the sheet's
        profile there must be the state of the last history row (pole thickness to 1e-9)."""
        out = os.path.join(self.folder, self.scene.name)
        with open(os.path.join(out, "profile_stop.csv")) as f:
            profile = list(csv.DictReader(f))
        self.assertAlmostEqual(float(profile[0]["t"]), float(self.rows[-1]["pole_thickness"]),
                               delta=1e-9)
        with open(os.path.join(out, "die_stop.csv")) as f:
            die = list(csv.DictReader(f))
        self.assertEqual(len(die), die_of(self.scene).nodes_radial * die_of(self.scene).nodes_axial)


class GrazingContactAtTheStart(HardCase, unittest.TestCase):
    """Scene B with the die at 20 x 16 nodes (the bench's die x0.75 variant), 40 increments: a
    die top point near the axis grazes the sheet at h = 0.1, separating whenever it is in
    contact and touching at once whenever it is free. Before the grazing point was held in
    contact after its third flip, its r4 shrank geometrically and the run stopped at increment
    8 with a zero step; it must run through."""
    name = "ss321_polyurethane"
    source = CASES

    def prepare(self, scene):
        scene.name = "grazing_contact_at_the_start"
        die_of(scene).nodes_radial, die_of(scene).nodes_axial = 20, 16
        scene.ClearField("end")
        scene.end.increments = 40
        del scene.report.bulge_heights[:]
        return scene


class H6FourTimesResolution(HardCase, unittest.TestCase):
    name = "h6_4x_resolution"

    def prepare(self, scene):
        scene.ClearField("end")
        scene.end.increments = 3
        del scene.report.bulge_heights[:]
        return scene

    def test_outcome(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr[-2000:])
        self.assertEqual(len(self.rows), 3)
        self.assertGreater(float(self.rows[-1]["h"]), 0.0)


class PenetrationGuard(unittest.TestCase):
    """A penetration bound the penalty cannot keep (max_penetration_fraction at its lower limit
    1e-6: 2e-7 mm of H2's t0): the run must stop with the diagnostic, naming the increment, not
    carry on with a wrong answer. (A penalty 1000x below the default does not provoke it: the
    thin pair's raised penalty restores what the bound needs, and the run reaches h = 8.)"""

    def test_a_run_whose_contact_does_not_hold_stops_with_a_diagnostic(self):
        scene = coarsen(load("h2_thin_sheet"), 8.0)
        scene.numerics.max_penetration_fraction = 1e-6
        scene.name = "penetration_guard"
        proc, rows = run(scene, tempfile.mkdtemp(prefix="flexdie_guard_"))
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("exceeds numerics.max_penetration_fraction", proc.stderr)
        self.assertRegex(proc.stderr, r"increment %s: contact penetration" % rows[-1]["increment"])
        self.assertGreater(float(rows[-1]["contact.max_penetration"]), 1e-6 * sheet_of(scene).thickness)


if __name__ == "__main__":
    unittest.main()
