"""Failure behaviour of real multi-process runs (foundation issue, item 9).

Each test starts the real executables (flexdie-coupler, flexdie-spring-chain, the Python
spring_chain.py) on its own scene under tests/integration/scenes/, or a fake peer that sends
malformed messages, and checks the exit codes, the time to exit and the messages.
Environment (set by CTest): FLEXDIE_BIN, FLEXDIE_SOURCE, PYTHONPATH (generated coupling_pb2).
"""
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import zmq

import coupling_pb2 as wire

from flexdie import PROTOCOL_VERSION  # protocol/Version.hpp, docs/protocol.md

BIN = os.environ["FLEXDIE_BIN"]
SCENES = os.path.join(os.environ["FLEXDIE_SOURCE"], "tests", "integration", "scenes")
COUPLER = os.path.join(BIN, "flexdie-coupler")


def scene(name):
    return os.path.join(SCENES, name)


def rows(path):
    try:
        with open(path) as f:
            return max(0, sum(1 for _ in f) - 1)
    except FileNotFoundError:
        return 0


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie still answers kill(0): look at its state.
    with open(f"/proc/{pid}/stat") as f:
        return f.read().split()[2] != "Z"


class KilledParticipant(unittest.TestCase):
    """A participant killed mid-run: the coupler and the other participant exit non-zero within
    10 s with a message naming who died and at which increment; history.csv is kept."""

    def run_and_kill(self, victim, survivor, survivor_message):
        out = tempfile.mkdtemp(prefix="flexdie_kill_")
        coupler = subprocess.Popen(
            [COUPLER, "--scene", scene("long_chains.textproto"), "--launch", "--output", out],
            stderr=subprocess.PIPE, text=True)
        history = os.path.join(out, "history.csv")
        deadline = time.time() + 60
        while rows(history) < 20 and time.time() < deadline and coupler.poll() is None:
            time.sleep(0.05)
        self.assertGreaterEqual(rows(history), 20, "the run did not get going")
        pids = dict(line.split() for line in open(os.path.join(out, "participants.pid")))
        os.kill(int(pids[victim]), signal.SIGKILL)
        killed_at = time.time()
        try:
            _, err = coupler.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            coupler.kill()
            self.fail("the coupler did not exit within 10 s of the kill")
        elapsed = time.time() - killed_at
        self.assertLess(elapsed, 10.0)
        self.assertNotEqual(coupler.returncode, 0)
        self.assertIn(f"'{victim}' is gone", err)
        self.assertRegex(err, r"at increment \d+")
        self.assertIn("killed by signal 9", err)
        # The survivor was told, said so, and exited.
        self.assertRegex(err, survivor_message + r" at increment \d+: the coupler aborted the run")
        self.assertFalse(alive(int(pids[survivor])))
        kept = rows(history)
        self.assertGreaterEqual(kept, 20)
        with open(history) as f:
            lines = f.read().splitlines()
        # As many fields as the header (the stand-in's rows have no quoted commas).
        self.assertEqual(len(lines[-1].split(",")), len(lines[0].split(",")),
                         "the last history row is complete")
        self.assertEqual(len(lines[0].split(",")), 37)
        print(f"killed {victim}: coupler exited after {elapsed:.2f} s, history kept {kept} rows")

    def test_killing_the_cpp_participant_stops_the_run(self):
        self.run_and_kill("left", "right", r"spring_chain.py \(right\): error")

    def test_killing_the_python_participant_stops_the_run(self):
        self.run_and_kill("right", "left", r"flexdie-spring-chain \(left\): error")


class FakePeer:
    """A participant that speaks the wire protocol by hand, to send malformed messages."""

    def __init__(self, endpoint, role="left"):
        self.context = zmq.Context.instance()
        self.socket = self.context.socket(zmq.DEALER)
        self.socket.setsockopt(zmq.ROUTING_ID, role.encode())
        self.socket.setsockopt(zmq.LINGER, 1000)
        self.socket.connect(endpoint)
        self.role = role

    def send(self, envelope, version=PROTOCOL_VERSION, increment=0):
        envelope.protocol_version = version
        envelope.sender = self.role
        envelope.increment = increment
        self.socket.send(envelope.SerializeToString())

    def receive(self, timeout_ms=10000):
        if not self.socket.poll(timeout_ms):
            return None
        e = wire.Envelope()
        e.ParseFromString(self.socket.recv())
        return e

    def hello(self, version=PROTOCOL_VERSION):
        e = wire.Envelope()
        e.hello.role = self.role
        e.hello.run_id = "single_chain"
        e.hello.interface_dofs = 2
        g = e.hello.geometry
        g.points.extend([3.0, 0.0, 3.5, 0.0, 4.0, 0.0])
        g.g.rows, g.g.cols = 6, 2
        g.g.row_index.extend([0, 2, 2, 4])
        g.g.col_index.extend([0, 0, 1, 1])
        g.g.values.extend([1.0, 0.5, 0.5, 1.0])
        s = g.surfaces.add()
        s.name, s.outward_side = "end", 1
        s.points.extend([0, 1, 2])
        self.send(e, version=version)

    def close(self):
        self.socket.close()


class MalformedMessages(unittest.TestCase):
    """Wrong protocol version, wrong sizes, non-finite numbers: rejected with a clear error
    naming the field and the sender; the coupler exits non-zero and does not crash."""

    def start_coupler(self, *extra):
        out = tempfile.mkdtemp(prefix="flexdie_fake_")
        endpoint = f"ipc://{out}/c.ipc"
        coupler = subprocess.Popen(
            [COUPLER, "--scene", scene("single_chain.textproto"), "--endpoint", endpoint,
             "--output", out, *extra], stderr=subprocess.PIPE, text=True)
        return coupler, endpoint

    def finish(self, coupler):
        _, err = coupler.communicate(timeout=15)
        self.assertNotEqual(coupler.returncode, 0)
        self.assertGreater(coupler.returncode, 0, "exited by a signal: a crash")
        return err

    def condensed(self, n_s=2, g=(0.0, 0.0)):
        e = wire.Envelope()
        c = e.condensed
        c.s.rows = c.s.cols = n_s
        c.s.values.extend([1.0 if i % (n_s + 1) == 0 else 0.0 for i in range(n_s * n_s)])
        c.g.extend(g)
        geometry = wire.InterfaceGeometry()
        geometry.points.extend([3.0, 0.0, 3.5, 0.0, 4.0, 0.0])
        geometry.g.rows, geometry.g.cols = 6, 2
        c.geometry.CopyFrom(geometry)
        c.symmetric = True
        return e

    def test_wrong_protocol_version_is_dropped_in_the_handshake(self):
        # Dropped and named, never obeyed: the coupler goes on waiting for a valid Hello of
        # 'left' until its handshake timeout, which then names the missing role.
        coupler, endpoint = self.start_coupler("--handshake-timeout", "2")
        peer = FakePeer(endpoint)
        peer.hello(version=PROTOCOL_VERSION + 1)
        err = self.finish(coupler)
        peer.close()
        self.assertIn("dropped a message from 'left' in the handshake: message from 'left'", err)
        self.assertIn("protocol_version is %d" % (PROTOCOL_VERSION + 1), err)
        self.assertIn("waiting for the participants ( left )", err)

    def test_strangers_are_dropped_and_the_run_goes_on(self):
        # Garbage under an unknown routing id (binary bytes included) and a Hello of a role the
        # scene does not have, before the real participant's Hello and again after the
        # handshake: each is named once, escaped, and the run completes.
        coupler, endpoint = self.start_coupler()
        intruder = FakePeer(endpoint, role="intru\x01der")
        intruder.socket.send(b"\xff\xfe not an envelope")
        stranger = FakePeer(endpoint, role="right")
        stranger.hello()
        refusal = stranger.receive()
        self.assertTrue(refusal.HasField("abort"))
        self.assertIn("role 'right' is not a participant", refusal.abort.reason)
        peer = FakePeer(endpoint)
        peer.hello()
        self.assertTrue(peer.receive().HasField("welcome"))
        self.assertTrue(peer.receive().HasField("begin_increment"))
        late = b"\x00 again, after the handshake"
        intruder.socket.send(late)
        peer.send(wire.Envelope(abort=wire.Abort(reason="test over")), increment=1)
        _, err = coupler.communicate(timeout=15)
        for p in (intruder, stranger, peer):
            p.close()
        self.assertIn("dropped a message from 'intru\\x01der' in the handshake", err)
        self.assertIn("is not a valid flexdie Envelope", err)
        self.assertIn("dropped a message from 'right' in the handshake: handshake refused", err)
        self.assertIn("dropped a message from 'intru\\x01der' (%d bytes): not a participant"
                      % len(late), err)
        self.assertIn("participant 'left' stopped the run: test over", err)

    def run_with_bad_condensed(self, envelope, expected):
        coupler, endpoint = self.start_coupler()
        peer = FakePeer(endpoint)
        peer.hello()
        self.assertTrue(peer.receive().HasField("welcome"))
        begin = peer.receive()
        self.assertTrue(begin.HasField("begin_increment"))
        peer.send(envelope, increment=1)
        abort = peer.receive()
        err = self.finish(coupler)
        peer.close()
        self.assertIn("message from 'left' at increment 1", err)
        self.assertIn(expected, err)
        self.assertIsNotNone(abort, "the coupler told the peer why it stopped")
        self.assertTrue(abort.HasField("abort"))
        self.assertIn(expected, abort.abort.reason)

    def test_wrong_sizes_are_rejected_naming_the_field(self):
        self.run_with_bad_condensed(self.condensed(n_s=3), "condensed.s is 3 x 3, expected 2 x 2")

    def test_non_finite_numbers_are_rejected_naming_the_entry(self):
        self.run_with_bad_condensed(self.condensed(g=(0.0, float("nan"))),
                                    "condensed.g[1] is not finite")

    def test_a_peer_that_never_connects_times_out(self):
        start = time.time()
        coupler, endpoint = self.start_coupler("--handshake-timeout", "1")
        err = self.finish(coupler)
        self.assertLess(time.time() - start, 10)
        self.assertIn("timed out after 1", err)
        self.assertIn("left", err)
        self.assertIn("--connect " + endpoint, err)


class BadSceneFiles(unittest.TestCase):
    """A scene file with a mistyped field in a participant's body: a file:line:column error
    from the participant that reads the body, also when the coupler launches it; a mistyped
    field of the coupler's own part stops the coupler before it launches anything."""

    def test_a_launched_participant_names_file_line_and_column(self):
        path = scene("mistyped_field.textproto")
        run = subprocess.run([COUPLER, "--scene", path, "--launch", "--output",
                              tempfile.mkdtemp()], capture_output=True, text=True, timeout=30)
        self.assertNotEqual(run.returncode, 0)
        self.assertIn(path + ":8:", run.stderr)
        self.assertIn("stiffnes", run.stderr)
        self.assertIn("participant 'left' stopped before connecting", run.stderr)

    def test_participant_names_file_line_and_column(self):
        path = scene("mistyped_field.textproto")
        run = subprocess.run([os.path.join(BIN, "flexdie-spring-chain"), "--scene", path,
                              "--connect", "ipc:///tmp/nothing", "--role", "left"],
                             capture_output=True, text=True, timeout=30)
        self.assertEqual(run.returncode, 1)
        self.assertIn("flexdie-spring-chain (left): error: " + path + ":8:", run.stderr)

    def test_coupler_names_file_line_and_column_of_its_own_part(self):
        folder = tempfile.mkdtemp(prefix="flexdie_bad_scene_")
        path = os.path.join(folder, "bad.textproto")
        with open(scene("single_chain.textproto")) as f:
            text = f.read().replace("end { increments: 5 }", "end { incremnts: 5 }")
        with open(path, "w") as f:
            f.write(text)
        line = text.splitlines().index("end { incremnts: 5 }") + 1
        run = subprocess.run([COUPLER, "--scene", path, "--launch", "--output", folder],
                             capture_output=True, text=True, timeout=30)
        self.assertNotEqual(run.returncode, 0)
        self.assertIn("%s:%d:" % (path, line), run.stderr)
        self.assertIn("incremnts", run.stderr)
        self.assertFalse(os.path.exists(os.path.join(folder, "participants.pid")))

    def test_a_program_path_is_relative_to_the_scene_folder(self):
        """command: ["bin/chain"] in a scene of folder F starts F/bin/chain."""
        folder = tempfile.mkdtemp(prefix="flexdie_relative_")
        os.makedirs(os.path.join(folder, "bin"))
        os.symlink(os.path.join(BIN, "flexdie-spring-chain"), os.path.join(folder, "bin", "chain"))
        path = os.path.join(folder, "relative.textproto")
        with open(scene("single_chain.textproto")) as f:
            text = f.read().replace('"{bin}/flexdie-spring-chain"', '"bin/chain"')
        with open(path, "w") as f:
            f.write(text)
        run = subprocess.run([COUPLER, "--scene", path, "--launch", "--output",
                              os.path.join(folder, "out")], capture_output=True, text=True,
                             cwd=tempfile.gettempdir(), timeout=60)
        self.assertEqual(run.returncode, 0, run.stderr)

    def test_a_bad_number_option_is_named(self):
        run = subprocess.run([COUPLER, "--scene", scene("single_chain.textproto"),
                              "--handshake-timeout", "soon"], capture_output=True, text=True,
                             timeout=30)
        self.assertNotEqual(run.returncode, 0)
        self.assertIn("--handshake-timeout takes a number of seconds >= 0, got 'soon'", run.stderr)

    def test_unknown_option_is_explained(self):
        run = subprocess.run([COUPLER, "--scene", "x", "--lanch"], capture_output=True,
                             text=True, timeout=30)
        self.assertNotEqual(run.returncode, 0)
        self.assertIn("unknown argument '--lanch'", run.stderr)
        self.assertIn("usage:", run.stderr)


if __name__ == "__main__":
    unittest.main()
