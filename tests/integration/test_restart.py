"""Checkpoint and restart (docs/protocol.md, "Checkpoint and restart") on a coarse scene A.

Each test kills one of the three processes with SIGKILL at a random increment (the coupler from
outside, the sheet and the die half-way through writing a checkpoint file, through the test hook
FLEXDIE_TEST_KILL_DURING_CHECKPOINT), restarts with --restart and compares history.csv (every
non-timing column) and the profile files with an uninterrupted run: identical bytes. The
refusals: a checkpoint of another scene file, of another software version, a truncated state
file (the previous good checkpoint is used). The same on two spring chains, one of them the Python
stand-in (tests/fixtures/spring_chain.py on the Python client), killed with SIGKILL from outside
at a random increment and half-way through writing its checkpoint file.
Environment (set by CTest): FLEXDIE_BIN, FLEXDIE_SOURCE, PYTHONPATH.
"""
import csv
import filecmp
import glob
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


class Restart(UninterruptedRun):
    def test_sheet_killed_while_writing_its_checkpoint(self):
        self.killedDuringWrite("sheet")

    def test_die_killed_while_writing_its_checkpoint(self):
        self.killedDuringWrite("die")

    def test_coupler_killed_while_writing_its_checkpoint(self):
        self.killedDuringWrite("coupler")

    def test_coupler_killed_at_a_random_increment(self):
        output = os.path.join(self.tmp, "coupler_kill9")
        stop_at = self.random.randint(3 * EVERY, self.increments - 2 * EVERY)
        killed_after(output, stop_at, lambda p: p.send_signal(signal.SIGKILL))
        # The orphaned participants notice the coupler is gone and stop.
        wait_for_orphans(output)
        self.restartAndCompare(output)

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
