"""Checkpoint and restart (docs/protocol.md, "Checkpoint and restart") on the coarse scenes A and B.

Each test kills one of the three processes with SIGKILL at a random increment (the coupler from
outside, the sheet and the die half-way through writing a checkpoint file, through the test hook
FLEXDIE_TEST_KILL_DURING_CHECKPOINT), restarts with --restart and compares history.csv (every
non-timing column), the profile files and (scene A) the ParaView files and their .pvd series with
an uninterrupted run: identical bytes. The
refusals: a checkpoint of another scene file, of another software version, a truncated state
file (the previous good checkpoint is used). The same on two spring chains, one of them the Python
stand-in (tests/fixtures/spring_chain.py on the Python client), killed with SIGKILL from outside
at a random increment and half-way through writing its checkpoint file; output.checkpoint_every_seconds
on the chains. The coarse scene B: each of its three processes killed half-way through writing
its checkpoint and killed at a random increment. Branching restarts (--restart DIR --output NEW
with a scene of changed numerical settings) on scene A: the first k rows, run.json's record of
the change, the refusals naming the field, and a branch without change equal to the
uninterrupted run.
Environment (set by CTest): FLEXDIE_BIN, FLEXDIE_SOURCE, PYTHONPATH.
"""
import csv
import filecmp
import glob
import json
import os
import random
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

BIN = os.environ["FLEXDIE_BIN"]
SCENE = os.path.join(os.environ["FLEXDIE_SOURCE"], "tests", "integration", "scenes",
                     "restart_scene_a.textproto")
COUPLER = os.path.join(BIN, "flexdie-coupler")
CHAINS = os.path.join(os.path.dirname(SCENE), "restart_chains.textproto")
R6_SCENE = os.path.join(os.path.dirname(SCENE), "restart_scene_a_r6.textproto")
EVERY = 10  # the scenes' output.checkpoint_every_increments


def run(output, *extra, env=None, scene=SCENE):
    return subprocess.run([COUPLER, "--scene", scene, "--launch", "--output", output, *extra],
                          capture_output=True, text=True, timeout=240, env=env)


def restart(output, scene=SCENE, bare=False):
    """--restart DIR; bare: --output DIR --restart (no folder: the run's own)."""
    where = ["--output", output, "--restart"] if bare else ["--restart", output]
    return subprocess.run([COUPLER, "--scene", scene, "--launch"] + where,
                          capture_output=True, text=True, timeout=240)


def killed_after(output, rows, kill, scene=SCENE):
    """Runs the scene and calls kill(process) once history.csv has more than `rows` lines; the
    coupler's exit status."""
    p = subprocess.Popen([COUPLER, "--scene", scene, "--launch", "--output", output],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    history = os.path.join(output, "history.csv")
    while p.poll() is None:
        if os.path.exists(history):
            with open(history) as f:
                if sum(1 for _ in f) > rows:
                    kill(p)
                    break
        time.sleep(0.002)
    return p.wait(timeout=60)


def wait_for_orphans(output, timeout=20):
    """After the coupler was killed: waits until the participants it launched (participants.pid)
    have noticed that it is gone and stopped, so that none of them can answer the restart's
    coupler; a fixed wait lets one that is still mid-increment through."""
    with open(os.path.join(output, "participants.pid")) as f:
        pids = [int(pid) for _, pid in (line.split() for line in f if line.strip())]

    def alive(pid):
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        return True

    deadline = time.monotonic() + timeout
    while any(alive(pid) for pid in pids) and time.monotonic() < deadline:
        time.sleep(0.02)


def physical_rows(path):
    """history.csv without its timing columns (seconds.*, time.*, bytes.*)."""
    with open(path) as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0])
            if not name.startswith(("seconds.", "time.", "bytes."))]
    return [[row[i] for i in keep] for row in rows]


class UninterruptedRun(unittest.TestCase):
    """The tests of one scene against its uninterrupted run, made once in `full`."""
    scene = SCENE

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="flexdie_restart_")
        cls.full = os.path.join(cls.tmp, "full")
        done = run(cls.full, scene=cls.scene)
        assert done.returncode == 0, done.stderr
        cls.increments = len(physical_rows(os.path.join(cls.full, "history.csv"))) - 1
        cls.random = random.Random(int(os.environ.get("FLEXDIE_TEST_SEED", "0")) or None)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def assertSameRun(self, output):
        self.assertEqual(physical_rows(os.path.join(self.full, "history.csv")),
                         physical_rows(os.path.join(output, "history.csv")))
        profiles = sorted(os.path.basename(p) for p in glob.glob(os.path.join(self.full, "*.csv"))
                          if not p.endswith("history.csv"))
        self.assertTrue(profiles)
        for name in profiles:
            self.assertTrue(filecmp.cmp(os.path.join(self.full, name), os.path.join(output, name),
                                        shallow=False), name)
        # run.json counts the whole run: the controlling limits carried on from the checkpoint.
        records = []
        for folder in (self.full, output):
            with open(os.path.join(folder, "run.json")) as f:
                records.append(json.load(f))
        self.assertEqual(records[0]["increments"], records[1]["increments"])
        self.assertEqual(records[0]["controlling_limits"], records[1]["controlling_limits"])
        # With VTK output: the ParaView files and their series, the entries before the
        # checkpoint restored from the coupler's state.
        for name in sorted(os.path.basename(p) for pattern in ("*.vtp", "*.pvd")
                           for p in glob.glob(os.path.join(self.full, pattern))):
            self.assertTrue(filecmp.cmp(os.path.join(self.full, name), os.path.join(output, name),
                                        shallow=False), name)

    def restartAndCompare(self, output, expect_from=None, bare=False):
        done = restart(output, scene=self.scene, bare=bare)
        self.assertEqual(done.returncode, 0, done.stderr)
        if expect_from is not None:
            self.assertIn("restarting from the checkpoint of increment %d" % expect_from,
                          done.stderr)
        self.assertSameRun(output)
        return done

    def killedDuringWrite(self, role):
        k = EVERY * self.random.randint(2, self.increments // EVERY - 2)
        output = os.path.join(self.tmp, "killed_" + role)
        env = dict(os.environ, FLEXDIE_TEST_KILL_DURING_CHECKPOINT="/checkpoint/%d/%s.state" % (k, role))
        self.assertNotEqual(run(output, env=env, scene=self.scene).returncode, 0)
        folder = os.path.join(output, "checkpoint", str(k))
        self.assertTrue(os.path.exists(os.path.join(folder, role + ".state.tmp")))  # half-written
        self.assertFalse(os.path.exists(os.path.join(folder, "manifest")))
        done = self.restartAndCompare(output, expect_from=k - EVERY)
        self.assertIn("checkpoint/%d/manifest is missing" % k, done.stderr)


class KilledWhileWriting:
    """Each of the sheet, the die and the coupler killed half-way through writing a checkpoint
    (mixed into an UninterruptedRun of a sheet-and-die scene)."""

    def test_sheet_killed_while_writing_its_checkpoint(self):
        self.killedDuringWrite("sheet")

    def test_die_killed_while_writing_its_checkpoint(self):
        self.killedDuringWrite("die")

    def test_coupler_killed_while_writing_its_checkpoint(self):
        self.killedDuringWrite("coupler")


class Restart(KilledWhileWriting, UninterruptedRun):

    def test_coupler_killed_at_a_random_increment(self):
        output = os.path.join(self.tmp, "coupler_kill9")
        stop_at = self.random.randint(3 * EVERY, self.increments - 2 * EVERY)
        killed_after(output, stop_at, lambda p: p.send_signal(signal.SIGKILL))
        # The orphaned participants notice the coupler is gone and stop.
        wait_for_orphans(output)
        self.restartAndCompare(output)

    def test_restart_at_once_after_the_coupler_is_killed(self):
        # No wait: the killed run's participants may still run and would connect to the new
        # coupler's endpoint with their roles' routing ids; the launcher stops those first
        # (ProcessLauncher::stopLeftovers, whose unit test makes it deterministic).
        output = os.path.join(self.tmp, "restart_at_once")
        killed_after(output, 3 * EVERY + 1, lambda p: p.send_signal(signal.SIGKILL))
        self.restartAndCompare(output)

    def test_restart_in_place_from_a_named_checkpoint(self):
        # --restart RUN/checkpoint/<k> with the last two kept, k and the end N: the run goes on
        # from k in RUN, the end's checkpoint written anew.
        output = os.path.join(self.tmp, "named")
        shutil.copytree(self.full, output, ignore=shutil.ignore_patterns("*.ipc"))
        kept = sorted(int(k) for k in os.listdir(os.path.join(output, "checkpoint")))
        done = restart(os.path.join(output, "checkpoint", str(kept[0])))
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("restarting from the checkpoint of increment %d" % kept[0], done.stderr)
        self.assertSameRun(output)
        self.assertEqual(sorted(int(k) for k in os.listdir(os.path.join(output, "checkpoint"))),
                         kept)

    def test_restart_without_a_folder_goes_on_in_the_run_folder(self):
        output = os.path.join(self.tmp, "bare_restart")
        killed_after(output, 3 * EVERY + 1, lambda p: p.send_signal(signal.SIGKILL))
        wait_for_orphans(output)
        self.restartAndCompare(output, bare=True)

    def test_refusals(self):
        output = os.path.join(self.tmp, "refused")
        shutil.copytree(self.full, output, ignore=shutil.ignore_patterns("*.ipc"))
        latest = max(int(k) for k in os.listdir(os.path.join(output, "checkpoint")))
        previous = latest - (latest % EVERY or EVERY)
        # Another scene file (the same scene with a comment more): refused, naming the digest.
        other = os.path.join(self.tmp, "other_scene.textproto")
        with open(SCENE) as f, open(other, "w") as g:
            g.write(f.read() + "\n# another file\n")
        done = restart(output, scene=other)
        self.assertNotEqual(done.returncode, 0)
        self.assertIn("is of another scene file", done.stderr)
        self.assertIn("no usable checkpoint", done.stderr)
        # Another version: refused, the previous good checkpoint used.
        manifest = os.path.join(output, "checkpoint", str(latest), "manifest")
        with open(manifest) as f:
            text = f.read()
        with open(manifest, "w") as f:
            f.write(text.replace("software ", "software 99."))
        # A truncated state file of the previous one: skipped too, nothing is left.
        die = os.path.join(output, "checkpoint", str(previous), "die.state")
        os.truncate(die, os.path.getsize(die) // 2)
        done = restart(output)
        self.assertNotEqual(done.returncode, 0)
        self.assertIn("is of flexdie 99.", done.stderr)
        self.assertIn("die.state is missing or truncated", done.stderr)
        # With the version put back, the latest is used again.
        with open(manifest, "w") as f:
            f.write(text)
        done = restart(output)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("restarting from the checkpoint of increment %d" % latest, done.stderr)


def changed_scene(folder, name, *replacements, scene=SCENE):
    """A copy of `scene` in `folder` with each (old, new) text replaced (each must occur)."""
    with open(scene) as f:
        text = f.read()
    for old, new in replacements:
        assert old in text, old
        text = text.replace(old, new)
    path = os.path.join(folder, name + ".textproto")
    with open(path, "w") as f:
        f.write(text)
    return path


def branch(checkpoint, output, scene):
    """--restart CHECKPOINT --output OUTPUT: a branch into a new folder."""
    return subprocess.run([COUPLER, "--scene", scene, "--launch", "--restart", checkpoint,
                           "--output", output], capture_output=True, text=True, timeout=240)


def folder_digest(folder):
    """Every file's bytes and modification time under `folder` (the old run's files must stay)."""
    found = {}
    for root, _, files in os.walk(folder):
        for name in files:
            path = os.path.join(root, name)
            if not os.path.isfile(path):
                continue  # the socket coupler.ipc
            with open(path, "rb") as f:
                found[os.path.relpath(path, folder)] = (f.read(), os.stat(path).st_mtime_ns)
    return found


class BranchingRestart(UninterruptedRun):
    """A branch (--restart RUN/checkpoint/<k> --output NEW) goes on from checkpoint k of a run
    killed (SIGKILL to the coupler) about half-way, with a scene whose numerical settings may
    differ; that run's folder is only read."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.part = os.path.join(cls.tmp, "part")
        killed_after(cls.part, cls.increments // 2, lambda p: p.send_signal(signal.SIGKILL))
        wait_for_orphans(cls.part)
        folder = os.path.join(cls.part, "checkpoint")
        cls.k = max(int(k) for k in os.listdir(folder)
                    if os.path.exists(os.path.join(folder, k, "manifest")))
        cls.checkpoint = os.path.join(folder, str(cls.k))

    def setUp(self):
        self.before = folder_digest(self.part)

    def tearDown(self):
        self.assertEqual(folder_digest(self.part), self.before)  # the old run is only read

    def record(self, output):
        with open(os.path.join(output, "run.json")) as f:
            return json.load(f)

    def test_a_branch_without_change_is_the_uninterrupted_run(self):
        output = os.path.join(self.tmp, "branch_same")
        done = branch(self.checkpoint, output, SCENE)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("restarting from the checkpoint of increment %d" % self.k, done.stderr)
        self.assertSameRun(output)
        restart = self.record(output)["restart"]
        self.assertEqual(restart["increment"], str(self.k))  # int64 is a JSON string
        self.assertEqual(restart["from"], os.path.realpath(self.checkpoint))
        self.assertEqual(restart.get("changed", {}), {})

    def test_a_branch_with_changed_numerics_starts_with_the_checkpoint_rows(self):
        scene = changed_scene(self.tmp, "branch_numerics",
                              ("strain_increment_limit: 0.001      # r2",
                               "strain_increment_limit: 0.0015     # r2"),
                              ("equilibrium_iterations: 2", "equilibrium_iterations: 1"))
        output = os.path.join(self.tmp, "branch_numerics")
        done = branch(self.checkpoint, output, scene)
        self.assertEqual(done.returncode, 0, done.stderr)
        full = physical_rows(os.path.join(self.full, "history.csv"))
        rows = physical_rows(os.path.join(output, "history.csv"))
        self.assertEqual(rows[:self.k + 1], full[:self.k + 1])  # header and the first k rows
        self.assertNotEqual(rows[self.k + 1:], full[self.k + 1:])
        self.assertEqual(self.record(output)["restart"]["changed"], {
            "sheet.strain_increment_limit": "0.001 -> 0.0015",
            "numerics.equilibrium_iterations": "2 -> 1"})
        # It lands on the end h = 8 (to the 12 digits history.csv keeps) and writes its profile.
        h = rows[0].index("h")
        self.assertAlmostEqual(float(rows[-1][h]), 8.0, places=9)
        self.assertTrue(os.path.exists(os.path.join(output, "profile_h8.csv")))
        self.assertTrue(os.path.exists(os.path.join(output, "profile_h5.csv")))  # copied or new

    def test_a_branch_that_changes_more_than_numerics_is_refused(self):
        for name, old, new, field in [
                ("branch_material", "young_modulus: 69800.0", "young_modulus: 70000.0",
                 "sheet.material.young_modulus: 69800 -> 70000"),
                ("branch_nodes", "nodes_radial: 12", "nodes_radial: 13",
                 "die.nodes_radial: 12 -> 13"),
                ("branch_friction", "master: \"sheet.bottom\" friction: 0.0 }\ncontact",
                 "master: \"sheet.bottom\" friction: 0.1 }\ncontact",
                 "contact[0].friction: 0 -> 0.1")]:
            with self.subTest(name):
                scene = changed_scene(self.tmp, name, (old, new))
                output = os.path.join(self.tmp, name)
                done = branch(self.checkpoint, output, scene)
                self.assertNotEqual(done.returncode, 0)
                self.assertIn(field, done.stderr)
                self.assertIn("A branch may change only numerical settings", done.stderr)
                self.assertFalse(os.path.exists(os.path.join(output, "history.csv")))

    def test_other_refusals(self):
        changed = changed_scene(self.tmp, "branch_eq", ("equilibrium_iterations: 2",
                                                        "equilibrium_iterations: 1"))
        # In place with another scene: refused, pointing to a branch.
        copy = os.path.join(self.tmp, "in_place")
        shutil.copytree(self.full, copy, ignore=shutil.ignore_patterns("*.ipc"))
        done = restart(copy, scene=changed)
        self.assertNotEqual(done.returncode, 0)
        self.assertIn("branch into a new folder", done.stderr)
        # Into a folder that holds a run.
        done = branch(self.checkpoint, copy, changed)
        self.assertNotEqual(done.returncode, 0)
        self.assertIn("is not empty", done.stderr)
        # A reported value the checkpoint is past.
        lower = changed_scene(self.tmp, "branch_report", ("bulge_heights: [5.0, 8.0]",
                                                          "bulge_heights: [0.5, 5.0, 8.0]"))
        done = branch(self.checkpoint, os.path.join(self.tmp, "branch_report"), lower)
        self.assertNotEqual(done.returncode, 0)
        self.assertIn("report.bulge_heights = 0.5 lies at or below the checkpoint's h", done.stderr)


class RestartSceneB(KilledWhileWriting, UninterruptedRun):
    """The coarse scene B (tests/integration/scenes/coarse_scene_b.textproto: friction 0.1, the
    rigid die ring, so sticking and slipping contact points and the tool's contact are in the
    coupler's state) checkpointed every EVERY increments: each process killed half-way through
    writing its checkpoint file, and each killed with SIGKILL from outside at a random increment
    (outside a checkpoint write, mostly), then restarted."""

    @classmethod
    def setUpClass(cls):
        cls.scene_folder = tempfile.mkdtemp(prefix="flexdie_restart_b_")
        cls.scene = changed_scene(cls.scene_folder, "restart_scene_b",
                                  ("output { vtk: false", "output { checkpoint_every_increments: "
                                   + str(EVERY) + " vtk: false"),
                                  scene=os.path.join(os.path.dirname(SCENE),
                                                     "coarse_scene_b.textproto"))
        super().setUpClass()

    @classmethod
    def tearDownClass(cls):
        super().tearDownClass()
        shutil.rmtree(cls.scene_folder, ignore_errors=True)

    def killedAtRandom(self, role):
        output = os.path.join(self.tmp, "kill9_" + role)
        stop_at = self.random.randint(2 * EVERY, self.increments - 2 * EVERY)

        def kill(coupler):
            if role == "coupler":
                coupler.send_signal(signal.SIGKILL)
                return
            with open(os.path.join(output, "participants.pid")) as f:
                pids = dict(line.split() for line in f)
            os.kill(int(pids[role]), signal.SIGKILL)

        self.assertNotEqual(killed_after(output, stop_at, kill, self.scene), 0)
        wait_for_orphans(output)
        self.restartAndCompare(output)

    def test_sheet_killed_at_a_random_increment(self):
        self.killedAtRandom("sheet")

    def test_die_killed_at_a_random_increment(self):
        self.killedAtRandom("die")

    def test_coupler_killed_at_a_random_increment(self):
        self.killedAtRandom("coupler")


class OutOfBalanceStepLimitRestart(UninterruptedRun):
    """restart_scene_a_r6: the out-of-balance step limit r6 sets some increments, from the
    coupler's saved reference step and residual after a restart as in the uninterrupted run."""
    scene = R6_SCENE

    def r6Increments(self):
        with open(os.path.join(self.full, "history.csv")) as f:
            return [int(row["increment"]) for row in csv.DictReader(f)
                    if row["limit"].startswith("r6 (coupler")]

    def test_r6_sets_increments(self):
        self.assertGreaterEqual(len(self.r6Increments()), 5)

    def test_coupler_killed_a_few_increments_before_r6_sets_one(self):
        # Killed once history.csv has the row of the third increment before the first that r6
        # sets after increment 3 x EVERY: the restart replays that one from the checkpoint before.
        first = min(k for k in self.r6Increments() if k > 3 * EVERY)
        output = os.path.join(self.tmp, "r6_kill9")
        killed_after(output, first - 2, lambda p: p.send_signal(signal.SIGKILL), scene=self.scene)
        wait_for_orphans(output)
        self.restartAndCompare(output)


class PythonParticipantRestart(UninterruptedRun):
    """restart_chains: 'left' the C++ spring chain, 'right' the Python one; the profiles
    compared are left_final.csv and right_final.csv."""
    scene = CHAINS

    def test_the_python_state_file_is_listed_in_the_manifest(self):
        # Header "FLXS", int64 version, int64 length + "right" (25 bytes), then the 6 nodes' u.
        manifest = os.path.join(self.full, "checkpoint", str(self.increments), "manifest")
        with open(manifest) as f:
            listed = [line.split() for line in f if line.startswith("file right ")]
        self.assertEqual(len(listed), 1)
        self.assertEqual(int(listed[0][2]), 25 + 8 * 6)

    def test_python_participant_killed_while_writing_its_checkpoint(self):
        self.killedDuringWrite("right")

    def test_a_checkpoint_every_seconds(self):
        # output.checkpoint_every_seconds: 1e-9 in place of every 10 increments: a checkpoint at
        # the end of every increment, the last two kept. A kill half-way through increment 3's
        # checkpoint shows it was taken at 3 (with no checkpoint_every_increments); the restart
        # goes on from 2's.
        program = os.path.join(os.path.dirname(SCENE), "..", "..", "fixtures", "spring_chain.py")
        scene = changed_scene(self.tmp, "every_seconds",
                              ("checkpoint_every_increments: 10", "checkpoint_every_seconds: 1e-9"),
                              ("{scene}/../../fixtures/spring_chain.py", os.path.abspath(program)),
                              scene=CHAINS)
        every = os.path.join(self.tmp, "every_seconds")
        done = run(every, scene=scene)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(sorted(int(k) for k in os.listdir(os.path.join(every, "checkpoint"))),
                         [self.increments - 1, self.increments])
        output = os.path.join(self.tmp, "every_seconds_killed")
        env = dict(os.environ, FLEXDIE_TEST_KILL_DURING_CHECKPOINT="/checkpoint/3/right.state")
        self.assertNotEqual(run(output, env=env, scene=scene).returncode, 0)
        self.assertTrue(os.path.exists(os.path.join(output, "checkpoint", "3", "right.state.tmp")))
        done = restart(output, scene=scene)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("restarting from the checkpoint of increment 2", done.stderr)
        self.assertSameRun(output)

    def test_python_participant_killed_at_a_random_increment(self):
        output = os.path.join(self.tmp, "python_kill9")
        stop_at = self.random.randint(2 * EVERY, self.increments - 3 * EVERY)

        def kill_python_participant(_):
            with open(os.path.join(output, "participants.pid")) as f:
                pids = dict(line.split() for line in f)
            os.kill(int(pids["right"]), signal.SIGKILL)

        self.assertNotEqual(killed_after(output, stop_at, kill_python_participant, CHAINS), 0)
        self.restartAndCompare(output)


if __name__ == "__main__":
    unittest.main()
