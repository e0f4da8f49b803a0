"""Failure behaviour of real multi-process runs (foundation issue, item 9).

Each test starts the real executables (flexdie-coupler, flexdie-spring-chain, the Python
spring_chain.py) on its own scene under tests/integration/scenes/, or a fake peer that sends
malformed messages, and checks the exit codes, the time to exit and the messages.
Environment (set by CTest): FLEXDIE_BIN, FLEXDIE_SOURCE, PYTHONPATH (generated coupling_pb2).
"""
import os
import re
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


def announced_run_id(coupler):
    """Reads the coupler's stderr up to its announcement (a coupler started without --launch
    prints the endpoint and the run id); returns the run id and the lines read."""
    head = []
    for line in coupler.stderr:
        head.append(line)
        found = re.search(r"--run-id (\S+)", line)
        if found:
            return found.group(1), "".join(head)
    raise AssertionError("the coupler exited without announcing its run id: " + "".join(head))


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


class DeadCoupler(unittest.TestCase):
    """A coupler that dies (kill -9) or freezes (SIGSTOP) mid-run, over ipc and tcp: both
    participants started by hand (the C++ and the Python client) exit non-zero within 10 s with
    a message naming the lost coupler. The first is seen by the dropped connection, the second
    by the heartbeats (docs/protocol.md, "Liveness")."""

    def start_run(self, transport):
        out = tempfile.mkdtemp(prefix=f"flexdie_dead_{transport}_")
        endpoint = f"ipc://{out}/c.ipc" if transport == "ipc" else "tcp://:*"
        path = scene("long_chains.textproto")
        coupler = subprocess.Popen([COUPLER, "--scene", path, "--endpoint", endpoint, "--output",
                                    out], stderr=subprocess.PIPE, text=True)
        run_id, head = announced_run_id(coupler)
        endpoint = re.search(r" at (\S+); start each", head).group(1)
        if transport == "tcp":
            self.assertRegex(endpoint, r"^tcp://127\.0\.0\.1:\d+$", "tcp://: is loopback")
        common = ["--connect", endpoint, "--scene", path, "--run-id", run_id]
        participants = {
            "left": subprocess.Popen([os.path.join(BIN, "flexdie-spring-chain"), "--role", "left",
                                      *common], stderr=subprocess.PIPE, text=True),
            "right": subprocess.Popen([sys.executable, os.path.join(
                os.environ["FLEXDIE_SOURCE"], "tests", "fixtures", "spring_chain.py"),
                "--role", "right", *common], stderr=subprocess.PIPE, text=True)}
        history = os.path.join(out, "history.csv")
        deadline = time.time() + 60
        while rows(history) < 20 and time.time() < deadline and coupler.poll() is None:
            time.sleep(0.05)
        self.assertGreaterEqual(rows(history), 20, "the run did not get going")
        return coupler, participants

    def lose_coupler(self, transport, sig):
        coupler, participants = self.start_run(transport)
        os.kill(coupler.pid, sig)
        lost_at = time.time()
        try:
            for role, p in participants.items():
                _, err = p.communicate(timeout=max(0.1, lost_at + 10 - time.time()))
                self.assertNotEqual(p.returncode, 0, role)
                self.assertRegex(err, r"\(%s\): error at increment \d+: " % role)
                self.assertRegex(err, r"connection to the coupler .* was dropped")
        except subprocess.TimeoutExpired:
            self.fail(f"a participant still runs 10 s after the coupler got signal {sig}")
        finally:
            for p in participants.values():
                p.kill()
            coupler.kill()
            coupler.communicate()
        elapsed = time.time() - lost_at
        self.assertLess(elapsed, 10.0)
        print(f"{transport}, signal {sig}: both participants exited after {elapsed:.2f} s")

    def test_a_killed_coupler_stops_the_participants_over_ipc(self):
        self.lose_coupler("ipc", signal.SIGKILL)

    def test_a_killed_coupler_stops_the_participants_over_tcp(self):
        self.lose_coupler("tcp", signal.SIGKILL)

    def test_a_frozen_coupler_stops_the_participants_over_ipc(self):
        self.lose_coupler("ipc", signal.SIGSTOP)

    def test_a_frozen_coupler_stops_the_participants_over_tcp(self):
        self.lose_coupler("tcp", signal.SIGSTOP)

    def test_a_slow_coupler_keeps_its_participants(self):
        """A coupler that computes longer than the heartbeat timeout between two messages (its
        ZeroMQ I/O thread still answers the heartbeats): both participants wait and finish."""
        out = tempfile.mkdtemp(prefix="flexdie_slow_")
        endpoint = f"ipc://{out}/c.ipc"
        router = zmq.Context.instance().socket(zmq.ROUTER)
        router.bind(endpoint)
        path = scene("long_chains.textproto")
        common = ["--connect", endpoint, "--scene", path, "--run-id", "slow"]
        participants = [
            subprocess.Popen([os.path.join(BIN, "flexdie-spring-chain"), "--role", "left",
                              *common], stderr=subprocess.PIPE, text=True),
            subprocess.Popen([sys.executable, os.path.join(
                os.environ["FLEXDIE_SOURCE"], "tests", "fixtures", "spring_chain.py"),
                "--role", "right", *common], stderr=subprocess.PIPE, text=True)]
        try:
            for _ in participants:
                self.assertTrue(router.poll(20000), "no Hello")
                peer, body = router.recv_multipart()
                self.assertTrue(wire.Envelope.FromString(body).HasField("hello"))
                welcome = wire.Envelope(protocol_version=PROTOCOL_VERSION, sender="coupler")
                welcome.welcome.run_id, welcome.welcome.output_folder = "slow", out
                router.send_multipart([peer, welcome.SerializeToString()])
            time.sleep(8.0)  # longer than the 5 s heartbeat timeout
            finish = wire.Envelope(protocol_version=PROTOCOL_VERSION, sender="coupler")
            finish.finish.reason = "done"
            for peer in (b"left", b"right"):
                router.send_multipart([peer, finish.SerializeToString()])
            for p in participants:
                _, err = p.communicate(timeout=20)
                self.assertEqual(p.returncode, 0, err)
        finally:
            for p in participants:
                p.kill()
            router.close(0)


class FakePeer:
    """A participant that speaks the wire protocol by hand, to send malformed messages."""

    def __init__(self, endpoint, role="left", run_id=None):
        self.context = zmq.Context.instance()
        self.socket = self.context.socket(zmq.DEALER)
        self.socket.setsockopt(zmq.ROUTING_ID, role.encode())
        self.socket.setsockopt(zmq.LINGER, 1000)
        self.socket.connect(endpoint)
        self.role = role
        self.run_id = run_id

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

    def hello(self, version=PROTOCOL_VERSION, role=None):
        e = wire.Envelope()
        e.hello.role = role or self.role
        e.hello.run_id = self.run_id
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
        self.run_id, self.head = announced_run_id(coupler)
        return coupler, endpoint

    def peer(self, endpoint, role="left"):
        return FakePeer(endpoint, role, self.run_id)

    def rest_of_stderr(self, coupler, timeout=15):
        _, err = coupler.communicate(timeout=timeout)
        return self.head + err

    def finish(self, coupler):
        err = self.rest_of_stderr(coupler)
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
        peer = self.peer(endpoint)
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
        intruder = self.peer(endpoint, role="intru\x01der")
        intruder.socket.send(b"\xff\xfe not an envelope")
        stranger = self.peer(endpoint, role="right")
        stranger.hello()
        refusal = stranger.receive()
        self.assertTrue(refusal.HasField("abort"))
        self.assertIn("role 'right' is not a participant", refusal.abort.reason)
        peer = self.peer(endpoint)
        peer.hello()
        self.assertTrue(peer.receive().HasField("welcome"))
        self.assertTrue(peer.receive().HasField("begin_increment"))
        late = b"\x00 again, after the handshake"
        intruder.socket.send(late)
        peer.send(wire.Envelope(abort=wire.Abort(reason="test over")), increment=1)
        err = self.rest_of_stderr(coupler)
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
        peer = self.peer(endpoint)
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

    def test_an_oversized_message_from_a_participant_stops_the_run(self):
        # n = 2, m = 3: the limit is 1 MiB + 64 (4 + 12 + 2 + 6) bytes (docs/protocol.md).
        coupler, endpoint = self.start_coupler()
        peer = self.peer(endpoint)
        peer.hello()
        self.assertTrue(peer.receive().HasField("welcome"))
        self.assertTrue(peer.receive().HasField("begin_increment"))
        peer.socket.send(b"\x00" * (2 << 20))
        abort = peer.receive()
        err = self.finish(coupler)
        peer.close()
        expected = (f"message from 'left' of {2 << 20} bytes exceeds the limit of "
                    f"{(1 << 20) + 64 * 24} bytes for its interface (n = 2, m = 3)")
        self.assertIn(expected, err)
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


class Strangers(unittest.TestCase):
    """Strangers before the handshake, during it and mid-run, each sending garbage, a Hello with
    a wrong run id and an oversized message: each is named on stderr and dropped, and the run
    finishes with the history of the same run without them (timing columns aside)."""

    def scene_file(self, folder):
        with open(scene("long_chains.textproto")) as f:
            text = f.read().replace("increments: 1000000", "increments: 1500")
        # The copy lives elsewhere: {scene} would name its folder, so the fixture by full path.
        text = text.replace("{scene}/../../fixtures", os.path.join(os.environ["FLEXDIE_SOURCE"], "tests", "fixtures"))
        path = os.path.join(folder, "strangers.textproto")
        with open(path, "w") as f:
            f.write(text)
        return path

    def history(self, folder):
        with open(os.path.join(folder, "history.csv")) as f:
            table = [line.split(",") for line in f.read().splitlines()]
        kept = [i for i, name in enumerate(table[0]) if not name.startswith("seconds.")]
        return [[row[i] for i in kept] for row in table]

    def intrude(self, endpoint, when):
        garbage = FakePeer(endpoint, "garbage-" + when)
        garbage.socket.send(b"\xff\x00 not an envelope")
        wrong = FakePeer(endpoint, "wrong-" + when, run_id="0" * 32)
        wrong.hello(role="left")
        big = FakePeer(endpoint, "big-" + when)
        big.socket.send(b"\x00" * (9 << 20))
        self.strangers += [garbage, wrong, big]
        return wrong

    def test_strangers_leave_the_history_unchanged(self):
        folder = tempfile.mkdtemp(prefix="flexdie_strangers_")
        path = self.scene_file(folder)
        reference = os.path.join(folder, "run_a")  # names of one length: the same bytes
        subprocess.run([COUPLER, "--scene", path, "--launch", "--output", reference],
                       check=True, capture_output=True, timeout=120)
        out = os.path.join(folder, "run_b")
        endpoint = f"ipc://{folder}/c.ipc"
        coupler = subprocess.Popen([COUPLER, "--scene", path, "--endpoint", endpoint, "--output",
                                    out], stderr=subprocess.PIPE, text=True)
        run_id, head = announced_run_id(coupler)
        self.strangers = []
        common = ["--connect", endpoint, "--scene", path, "--run-id", run_id]
        refused = self.intrude(endpoint, "before")
        left = subprocess.Popen([os.path.join(BIN, "flexdie-spring-chain"), "--role", "left",
                                 *common])
        self.intrude(endpoint, "during")
        right = subprocess.Popen([sys.executable, os.path.join(
            os.environ["FLEXDIE_SOURCE"], "tests", "fixtures", "spring_chain.py"),
            "--role", "right", *common])
        history = os.path.join(out, "history.csv")
        deadline = time.time() + 60
        while rows(history) < 20 and time.time() < deadline and coupler.poll() is None:
            time.sleep(0.02)
        self.assertIsNone(coupler.poll(), "the run ended before the mid-run strangers came")
        self.intrude(endpoint, "midrun")
        _, err = coupler.communicate(timeout=120)
        err = head + err
        self.assertEqual(coupler.returncode, 0, err)
        self.assertEqual(left.wait(timeout=30), 0)
        self.assertEqual(right.wait(timeout=30), 0)
        answer = refused.receive()
        for p in self.strangers:
            p.close()
        self.assertTrue(answer.HasField("abort"))
        self.assertNotIn(run_id, answer.abort.reason, "the refusal does not tell the run id")
        for when in ("before", "during"):
            self.assertIn(f"dropped a message from 'garbage-{when}' in the handshake", err)
            self.assertIn(f"dropped a message from 'wrong-{when}' in the handshake: handshake "
                          f"refused: run id '{'0' * 32}' is not this run's", err)
            self.assertIn(f"dropped a message from 'big-{when}' in the handshake: message from "
                          f"'big-{when}' of {9 << 20} bytes exceeds the limit of {8 << 20} bytes "
                          "before the handshake", err)
        for name in ("garbage-midrun", "wrong-midrun", "big-midrun"):
            self.assertRegex(err, f"dropped a message from '{name}' \\(\\d+ bytes\\): not a "
                                  "participant of this run")
        got, expected = self.history(out), self.history(reference)
        self.assertEqual(len(got), 1501)
        self.assertEqual(got, expected)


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
                              "--connect", "ipc:///tmp/nothing", "--role", "left", "--run-id",
                              "0"],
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
