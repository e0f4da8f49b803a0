"""The Python participant client (python/flexdie/participant.py) against a fake coupler.

The fake coupler is a ZeroMQ ROUTER in this test, run by a thread from a script; it sends
well-formed and malformed messages, and the client must raise naming the field and the
increment, as protocol/MessageCheck.cpp does for the C++ processes.
Environment (set by CTest): PYTHONPATH=<build>/python (flexdie and the generated coupling_pb2),
FLEXDIE_SOURCE (the source tree, for the spring chain's --help).
"""
import io
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import unittest
from contextlib import redirect_stderr, redirect_stdout

import numpy as np
import zmq

import coupling_pb2 as wire
import sheet_pb2
import spring_chain_pb2
from flexdie import participant as fp
from flexdie import state_file
from flexdie.participant import Kind

SOURCE = os.environ.get("FLEXDIE_SOURCE",
                        os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
N, M = 2, 3  # interface DOFs and points of the test participant
V = fp.PROTOCOL_VERSION  # 6


def test_geometry():
    """n = 2 DOFs, m = 3 points: two nodes and their midpoint, as the spring chain's."""
    return fp.geometry([(3.0, 0.0), (3.5, 0.0), (4.0, 0.0)],
                       fp.sparse((2 * M, N), [0, 2, 2, 4], [0, 0, 1, 1], [1.0, 0.5, 0.5, 1.0]),
                       surfaces=[("end", range(M), +1)], dof_names=["u3", "u4"])


def test_condensed():
    return fp.condensed(np.array([[2.0, -1.0], [-1.0, 2.0]]), [0.0, 0.5], test_geometry(),
                        symmetric=True)


class FakeCoupler:
    """A ROUTER at an ipc:// endpoint; `script(coupler)` runs in a thread."""

    def __init__(self, script):
        self.folder = tempfile.mkdtemp(prefix="flexdie_pyclient_")
        self.endpoint = f"ipc://{self.folder}/c.ipc"
        self.context = zmq.Context()
        self.router = self.context.socket(zmq.ROUTER)
        self.router.setsockopt(zmq.LINGER, 0)
        self.router.bind(self.endpoint)
        self.peer = None
        self.received = []  # every Envelope from the participant
        self.error = None
        self.thread = threading.Thread(target=self._run, args=(script,), daemon=True)
        self.thread.start()

    def _run(self, script):
        try:
            script(self)
        except BaseException as exc:  # reported by join()
            self.error = exc

    def receive(self, timeout_ms=20000):
        if not self.router.poll(timeout_ms):
            raise AssertionError("the participant sent nothing")
        peer, data = self.router.recv_multipart()
        self.peer = peer
        e = wire.Envelope()
        e.ParseFromString(data)
        self.received.append(e)
        return e

    def send(self, increment=0, version=fp.PROTOCOL_VERSION, sender="coupler", **body):
        (name, message), = body.items()
        e = wire.Envelope(protocol_version=version, sender=sender, increment=increment)
        getattr(e, name).CopyFrom(message)
        self.router.send_multipart([self.peer, e.SerializeToString()])

    def welcome(self, run_id="run"):
        hello = self.receive()
        assert hello.HasField("hello"), hello
        self.send(welcome=wire.Welcome(run_id=run_id, output_folder=self.folder))
        return hello

    def close(self):
        self.router.close(0)
        self.context.term()

    def join(self):
        self.thread.join(30)
        if self.thread.is_alive():
            raise AssertionError("the fake coupler's script did not end")
        if self.error is not None:
            raise self.error

    def cleanup(self):
        if not self.router.closed:
            self.close()
        shutil.rmtree(self.folder, ignore_errors=True)


def begin(stroke=0.1, residual_step_fraction=1.0):
    return wire.BeginIncrement(stroke_increment=stroke,
                               residual_step_fraction=residual_step_fraction)


def interface(dx=(0.01, 0.02), forces=()):
    return wire.InterfaceIncrement(dx=list(dx), point_forces=list(forces))


def increment_one(c, *then):
    """The coupler's side of increment 1: BeginIncrement, then each (body, message) of `then`
    after the participant's answer to the one before."""
    c.send(1, begin_increment=begin())
    for name, message in then:
        c.receive()
        c.send(1, **{name: message})


class ClientTest(unittest.TestCase):
    def start(self, script, role="left", timeout=60.0):
        coupler = FakeCoupler(script)
        self.addCleanup(coupler.cleanup)
        client = fp.Client(coupler.endpoint, role, "run", timeout=timeout)
        self.addCleanup(client.close)
        return coupler, client

    def connected(self, after_welcome, **kwargs):
        """A client past the handshake; the coupler then runs after_welcome(coupler)."""
        def script(c):
            c.welcome()
            after_welcome(c)
        coupler, client = self.start(script, **kwargs)
        client.connect(test_geometry(), software="test")
        return coupler, client

    def assertRejected(self, after_welcome, expected, answers=()):
        """The coupler sends what after_welcome sends; the client's receive() (after replying
        `answers` to the first requests) raises ProtocolError with `expected` in it."""
        coupler, client = self.connected(after_welcome)
        for answer in answers:
            client.receive()
            client.reply(answer)
        with self.assertRaises(fp.ProtocolError) as caught:
            client.receive()
        coupler.join()
        self.assertIn(expected, str(caught.exception))
        return str(caught.exception)


class Handshake(ClientTest):
    def test_hello_carries_role_run_id_sizes_and_geometry(self):
        coupler, client = self.connected(lambda c: c.send(finish=wire.Finish(reason="done")))
        self.assertEqual(client.output_folder, coupler.folder)
        request = client.receive()
        coupler.join()
        self.assertIs(request.kind, Kind.FINISH)
        self.assertEqual(request.reason, "done")
        hello = coupler.received[0]
        self.assertEqual(coupler.peer, b"left")  # the routing id is the role
        self.assertEqual((hello.protocol_version, hello.sender, hello.increment), (V, "left", 0))
        self.assertEqual((hello.hello.role, hello.hello.run_id, hello.hello.software),
                         ("left", "run", "test"))
        self.assertEqual(hello.hello.interface_dofs, N)
        self.assertEqual(list(hello.hello.geometry.points), [3.0, 0.0, 3.5, 0.0, 4.0, 0.0])
        self.assertEqual(list(hello.hello.geometry.surfaces[0].points), [0, 1, 2])

    def test_a_welcome_for_another_run_is_refused(self):
        coupler, client = self.start(lambda c: c.welcome(run_id="other"))
        with self.assertRaises(fp.Error) as caught:
            client.connect(test_geometry())
        coupler.join()
        self.assertIn("the coupler runs 'other', this participant was started for run 'run'",
                      str(caught.exception))

    def test_an_abort_in_the_handshake_raises(self):
        def script(c):
            c.receive()
            c.send(abort=wire.Abort(reason="role 'left' is not in the scene"))
        coupler, client = self.start(script)
        with self.assertRaises(fp.CouplerAborted) as caught:
            client.connect(test_geometry())
        coupler.join()
        self.assertIn("role 'left' is not in the scene", str(caught.exception))

    def test_a_wrong_protocol_version_is_rejected_in_the_handshake(self):
        def script(c):
            c.receive()
            c.send(version=V + 1, welcome=wire.Welcome(run_id="run", output_folder=c.folder))
        coupler, client = self.start(script)
        with self.assertRaises(fp.ProtocolError) as caught:
            client.connect(test_geometry())
        coupler.join()
        self.assertIn(f"message from 'coupler' at increment 0: protocol_version is {V + 1}",
                      str(caught.exception))

    def test_no_welcome_within_the_handshake_timeout(self):
        coupler, client = self.start(lambda c: c.receive())
        client.handshake_timeout = 0.3
        with self.assertRaises(fp.CouplerLost) as caught:
            client.connect(test_geometry())
        coupler.join()
        self.assertIn("no message from the coupler within 0.3 s", str(caught.exception))


class MalformedMessages(ClientTest):
    """Each malformed message raises ProtocolError naming the field and the increment."""

    def test_wrong_protocol_version(self):
        self.assertRejected(lambda c: c.send(1, version=V - 1, begin_increment=begin()),
                            f"message from 'coupler' at increment 1: protocol_version is {V - 1}, "
                            f"this client speaks version {V}")

    def test_wrong_sender(self):
        self.assertRejected(lambda c: c.send(1, sender="right", begin_increment=begin()),
                            "message from 'right' at increment 1: sender is 'right', expected "
                            "'coupler'")

    def test_nan_in_the_trial_load(self):
        self.assertRejected(lambda c: c.send(1, begin_increment=begin(float("nan"))),
                            "message from 'coupler' at increment 1: "
                            "begin_increment.stroke_increment is not finite (nan)")

    def test_nan_in_dx(self):
        self.assertRejected(
            lambda c: increment_one(c, ("interface_increment", interface((0.0, math.nan)))),
            "message from 'coupler' at increment 1: interface_increment.dx[1] is not finite "
            "(nan)", answers=[test_condensed()])

    def test_infinity_in_the_point_forces(self):
        forces = [0.0] * (2 * M)
        forces[4] = -math.inf
        self.assertRejected(
            lambda c: increment_one(c, ("interface_increment", interface(forces=forces))),
            "at increment 1: interface_increment.point_forces[4] is not finite (-inf)",
            answers=[test_condensed()])

    def test_wrong_size_of_dx(self):
        self.assertRejected(
            lambda c: increment_one(c, ("interface_increment", interface((1.0, 2.0, 3.0)))),
            "message from 'coupler' at increment 1: interface_increment.dx has 3 entries, "
            "expected 2", answers=[test_condensed()])

    def test_wrong_size_of_the_point_forces(self):
        self.assertRejected(
            lambda c: increment_one(c, ("interface_increment", interface(forces=[1.0]))),
            "interface_increment.point_forces has 1 entries, expected 6",
            answers=[test_condensed()])

    def commit_one(self, commit, dx=(0.01, 0.02)):
        return lambda c: increment_one(c, ("interface_increment", interface(dx)),
                                            ("commit", commit))

    def test_r_min_zero(self):
        self.assertRejected(self.commit_one(wire.Commit(r_min=0.0)),
                            "message from 'coupler' at increment 1: commit.r_min = 0 lies "
                            "outside (0, 1]", answers=[test_condensed(), fp.limits()])

    def test_r_min_above_one_and_nan(self):
        self.assertRejected(self.commit_one(wire.Commit(r_min=1.5)),
                            "at increment 1: commit.r_min = 1.5 lies outside (0, 1]",
                            answers=[test_condensed(), fp.limits()])
        self.assertRejected(self.commit_one(wire.Commit(r_min=math.nan)),
                            "at increment 1: commit.r_min = nan lies outside (0, 1]",
                            answers=[test_condensed(), fp.limits()])

    def test_wrong_size_of_the_contact_forces(self):
        self.assertRejected(self.commit_one(wire.Commit(r_min=1.0, contact_forces=[0.0] * 4)),
                            "at increment 1: commit.contact_forces has 4 entries, expected 6",
                            answers=[test_condensed(), fp.limits()])

    def test_next_with_an_equilibrium_iteration(self):
        commit = wire.Commit(r_min=1.0, equilibrium_iteration=True, next=begin())
        self.assertRejected(self.commit_one(commit),
                            "at increment 1: commit.next is sent with equilibrium_iteration",
                            answers=[test_condensed(), fp.limits()])

    def test_nan_in_the_next_load(self):
        commit = wire.Commit(r_min=1.0, next=wire.BeginIncrement(pressure_increment=math.inf,
                                                                 residual_step_fraction=1.0))
        self.assertRejected(self.commit_one(commit),
                            "at increment 1: commit.next.pressure_increment is not finite (inf)",
                            answers=[test_condensed(), fp.limits()])

    def test_residual_step_fraction_outside_its_range(self):
        # The coupler clamps it to [0.02, 1]; 0 is a coupler that did not set it.
        for bad in (0.0, 0.01, 1.5):
            with self.subTest(residual_step_fraction=bad):
                self.assertRejected(
                    lambda c: c.send(1, begin_increment=begin(residual_step_fraction=bad)),
                    "message from 'coupler' at increment 1: "
                    "begin_increment.residual_step_fraction = %g outside [0.02, 1]" % bad)

    def test_an_empty_envelope(self):
        def script(c):
            c.router.send_multipart([c.peer, wire.Envelope(protocol_version=V, sender="coupler",
                                                           increment=1).SerializeToString()])
        self.assertRejected(script, "message from 'coupler' at increment 1: the envelope has "
                                    "no body")

    def test_bytes_that_are_no_envelope(self):
        self.assertRejected(lambda c: c.router.send_multipart([c.peer, b"\xff\xff\xff"]),
                            "is not a valid flexdie Envelope (3 bytes)")


class MessageSize(ClientTest):
    """docs/protocol.md, "Message size": 1 MiB + 64 (n^2 + 2 m n + n + 2 m) bytes after the
    handshake (n = 2, m = 3: 1 049 600), 8 MiB before it; checked before the bytes are parsed."""

    def test_the_limit_follows_from_the_hellos_shape(self):
        self.assertEqual(fp.message_size_limit(N, M), 1048576 + 64 * (4 + 12 + 2 + 6))
        self.assertEqual(fp.HANDSHAKE_MESSAGE_LIMIT, 8388608)

    def test_a_message_one_byte_over_the_limit_is_refused_before_parsing(self):
        limit = fp.message_size_limit(N, M)
        message = self.assertRejected(
            lambda c: c.router.send_multipart([c.peer, b"\x00" * (limit + 1)]),
            "exceeds the limit of %d bytes for this interface (n = 2, m = 3)" % limit)
        self.assertIn("message from 'coupler' of %d bytes" % (limit + 1), message)

    def test_a_message_at_the_limit_passes_the_size_check(self):
        """limit bytes are parsed (and, being no Envelope, refused as such)."""
        limit = fp.message_size_limit(N, M)
        self.assertRejected(lambda c: c.router.send_multipart([c.peer, b"\xff" * limit]),
                            "is not a valid flexdie Envelope (%d bytes)" % limit)

    def test_an_oversized_message_in_the_handshake_is_refused(self):
        def script(c):
            c.receive()
            c.router.send_multipart([c.peer, b"\x00" * (fp.HANDSHAKE_MESSAGE_LIMIT + 1)])
        coupler, client = self.start(script)
        with self.assertRaises(fp.ProtocolError) as caught:
            client.connect(test_geometry(), software="test")
        coupler.join()
        self.assertIn("exceeds the limit of 8388608 bytes before the handshake",
                      str(caught.exception))


class Sequence(ClientTest):
    def test_a_message_out_of_order(self):
        self.assertRejected(lambda c: c.send(1, interface_increment=interface()),
                            "message from 'coupler' at increment 1: got interface_increment, "
                            "expected begin_increment or finish")

    def test_a_gap_in_the_increments(self):
        self.assertRejected(lambda c: c.send(2, begin_increment=begin()),
                            "message from 'coupler' at increment 2: begin_increment for "
                            "increment 2, expected increment 1")

    def test_two_increments_with_the_next_load_on_the_commit(self):
        """BeginIncrement 1 -> Condensed; InterfaceIncrement -> Limits; Commit(next) ->
        Committed(next); InterfaceIncrement 2 -> Limits; Commit -> Committed; Finish."""
        def script(c):
            c.welcome()
            c.send(1, begin_increment=begin(0.25))
            c.receive()
            c.send(1, interface_increment=interface((0.5, 1.0), forces=[1.0] * 6))
            c.receive()
            c.send(1, commit=wire.Commit(r_min=0.5, output_tags=["h1"], next=begin(0.125)))
            c.receive()
            c.send(2, interface_increment=interface((0.25, 0.5)))
            c.receive()
            c.send(2, commit=wire.Commit(r_min=1.0, contact_forces=[2.0] * 6))
            c.receive()
            c.send(2, finish=wire.Finish(reason="end.increments"))
        coupler, client = self.start(script)
        client.connect(test_geometry())
        kinds = []
        for request in client.requests():
            kinds.append((request.kind, request.increment))
            if request.kind is Kind.BEGIN_INCREMENT:
                self.assertEqual(request.load.stroke_increment, 0.25)
                client.reply(test_condensed())
            elif request.kind is Kind.INTERFACE_INCREMENT:
                self.assertIsInstance(request.dx, np.ndarray)
                client.reply(fp.limits([fp.step_limit(0.5, "r2", "spring 1", r=3.5)],
                                       {"stroke": 0.25}))
            elif request.kind is Kind.COMMIT:
                following = test_condensed() if request.next is not None else None
                client.reply(fp.committed({"stroke": request.r_min}, next=following))
        coupler.join()
        self.assertEqual(kinds, [(Kind.BEGIN_INCREMENT, 1), (Kind.INTERFACE_INCREMENT, 1),
                                 (Kind.COMMIT, 1), (Kind.INTERFACE_INCREMENT, 2),
                                 (Kind.COMMIT, 2), (Kind.FINISH, 2)])
        self.assertTrue(client.finished)
        sent = coupler.received
        self.assertEqual([e.WhichOneof("body") for e in sent],
                         ["hello", "condensed", "limits", "committed", "limits", "committed"])
        self.assertEqual([e.increment for e in sent], [0, 1, 1, 1, 2, 2])
        self.assertTrue(sent[3].committed.HasField("next"))
        self.assertFalse(sent[5].committed.HasField("next"))
        self.assertEqual(list(sent[1].condensed.s.values), [2.0, -1.0, -1.0, 2.0])  # row-major
        self.assertEqual(sent[2].limits.limits[0].kind, "r2")
        self.assertIn("time.transport_s", sent[3].committed.summary)

    def test_an_equilibrium_iteration_that_stands(self):
        """Commit(equilibrium_iteration) -> Correction; CorrectionIncrement(last, next) ->
        Correction(committed(next)); InterfaceIncrement of increment 2."""
        def script(c):
            c.welcome()
            c.send(1, begin_increment=begin())
            c.receive()
            c.send(1, interface_increment=interface())
            c.receive()
            c.send(1, commit=wire.Commit(r_min=1.0, equilibrium_iteration=True))
            c.receive()
            c.send(1, correction_increment=wire.CorrectionIncrement(dx=[0.0, 0.0], last=True,
                                                                    next=begin()))
            c.receive()
            c.send(2, interface_increment=interface())
            c.receive()
            c.send(2, abort=wire.Abort(reason="stopped", output_tag="stop"))
        coupler, client = self.start(script)
        client.connect(test_geometry(), iterates=True)
        client.receive(), client.reply(test_condensed())
        client.receive(), client.reply(fp.limits())
        self.assertTrue(client.receive().equilibrium_iteration)
        with self.assertRaises(fp.Error):  # a Commit that iterates is answered by Correction
            client.reply(fp.committed())
        client.reply(fp.correction(1e-3, g=[0.0, 0.0], geometry=test_geometry()))
        last = client.receive()
        self.assertTrue(last.last)
        self.assertIsNotNone(last.next)
        client.reply(fp.correction(1e-6, committed=fp.committed({}, next=test_condensed())))
        self.assertEqual(client.receive().increment, 2)
        client.reply(fp.limits())
        abort = client.receive()
        coupler.join()
        self.assertIs(abort.kind, Kind.ABORT)
        self.assertEqual((abort.reason, abort.output_tag), ("stopped", "stop"))
        with self.assertRaises(fp.CouplerAborted):
            client.receive()

    def test_an_equilibrium_iteration_is_refused_by_a_participant_that_does_not_iterate(self):
        coupler, client = self.connected(lambda c: increment_one(
            c, ("interface_increment", interface()),
            ("commit", wire.Commit(r_min=1.0, equilibrium_iteration=True))))
        client.receive(), client.reply(test_condensed())
        client.receive(), client.reply(fp.limits())
        with self.assertRaises(fp.Error) as caught:
            client.receive()
        coupler.join()
        self.assertIn("numerics.equilibrium_iterations", str(caught.exception))

    def test_a_dead_coupler_is_noticed(self):
        """The coupler's socket closes while the client waits: CouplerLost, from the socket
        monitor's ZMQ_EVENT_DISCONNECTED (the client's own timeout is 60 s)."""
        coupler, client = self.connected(lambda c: None)
        coupler.join()
        coupler.close()
        with self.assertRaises(fp.CouplerLost) as caught:
            client.receive()
        self.assertIn("the connection to the coupler at " + coupler.endpoint + " was dropped",
                      str(caught.exception))

    def test_no_message_within_the_timeout(self):
        coupler, client = self.connected(lambda c: None, timeout=0.3)
        coupler.join()
        with self.assertRaises(fp.CouplerLost) as caught:
            client.receive()
        self.assertIn("no message from the coupler within 0.3 s", str(caught.exception))


class Checkpoints(ClientTest):
    """Checkpoint and restart (docs/protocol.md): the state file of flexdie.state_file."""

    def test_the_digest_is_fnv1a_64_as_the_cpp_one(self):
        # The published FNV-1a 64 test vectors, and a header's digest, asserted for
        # contentDigest in tests/base/StateFileTest.cpp too.
        self.assertEqual(state_file.content_digest(b""), "cbf29ce484222325")
        self.assertEqual(state_file.content_digest(b"a"), "af63dc4c8601ec8c")
        self.assertEqual(state_file.content_digest(b"foobar"), "85944171f73967e8")
        self.assertEqual(state_file.content_digest(state_file.header("right")), "40f6e970f07fe90e")

    def test_a_commit_with_a_checkpoint_file_writes_it_before_the_next_condensation(self):
        path = []
        events = []

        def script(c):
            c.welcome()
            path.append(os.path.join(c.folder, "checkpoint", "1", "left.state"))
            increment_one(c, ("interface_increment", interface()),
                          ("commit", wire.Commit(r_min=1.0, next=begin(), checkpoint_file=path[0])))
            c.receive()
            c.send(2, abort=wire.Abort(reason="the test ends here"))
        coupler, client = self.start(script)
        client.connect(test_geometry(), save_state=lambda: events.append("save") or b"state",
                       restore_state=lambda data: None)
        for request in client.requests():
            if request.kind is Kind.BEGIN_INCREMENT:
                client.reply(test_condensed())
            elif request.kind is Kind.INTERFACE_INCREMENT:
                client.reply(fp.limits())
            elif request.kind is Kind.COMMIT:
                self.assertEqual(client.checkpoint(), (24 + 5, state_file.content_digest(
                    state_file.header("left") + b"state")))
                events.append("condense next")
                client.reply(fp.committed({}, next=test_condensed()))
        coupler.join()
        self.assertEqual(events, ["save", "condense next"])
        self.assertTrue(coupler.received[0].hello.saves_state)
        with open(path[0], "rb") as f:
            data = f.read()
        self.assertEqual(data, state_file.header("left") + b"state")
        self.assertFalse(os.path.exists(path[0] + ".tmp"))
        committed = coupler.received[-1].committed
        self.assertEqual(committed.checkpoint_bytes, len(data))
        self.assertEqual(committed.checkpoint_digest, state_file.content_digest(data))

    def test_a_participant_without_hooks_says_it_saves_no_state(self):
        coupler, client = self.connected(lambda c: c.send(finish=wire.Finish(reason="done")))
        client.receive()
        coupler.join()
        self.assertFalse(coupler.received[0].hello.saves_state)

    def test_a_checkpoint_asked_for_and_not_written_is_an_error(self):
        def script(c):
            c.welcome()
            increment_one(c, ("interface_increment", interface()),
                          ("commit", wire.Commit(r_min=1.0, checkpoint_file=c.folder + "/x")))
        coupler, client = self.start(script)
        client.connect(test_geometry(), save_state=bytes, restore_state=lambda data: None)
        for answer in (test_condensed(), fp.limits()):
            client.receive()
            client.reply(answer)
        client.receive()
        with self.assertRaises(fp.Error) as caught:
            client.reply(fp.committed({}))
        coupler.join()
        self.assertIn("call client.checkpoint() after committing", str(caught.exception))

    def restarted(self, write):
        """connect() on a Welcome whose restore_file `write(path)` made; returns what
        restore_state got, or the Error connect() raised."""
        restored = []

        def script(c):
            c.receive()
            path = os.path.join(c.folder, "left.state")
            write(path)
            c.send(welcome=wire.Welcome(run_id="run", output_folder=c.folder,
                                        restore_file=path))
            c.send(31, begin_increment=begin())
        coupler, client = self.start(script)
        try:
            client.connect(test_geometry(), save_state=bytes, restore_state=restored.append)
        except fp.Error as exc:
            coupler.join()
            return exc
        request = client.receive()  # the first increment is the checkpoint's k + 1
        coupler.join()
        self.assertEqual((request.kind, request.increment), (Kind.BEGIN_INCREMENT, 31))
        return restored

    def test_a_restart_restores_the_state_before_the_first_increment(self):
        self.assertEqual(self.restarted(lambda p: state_file.write(p, "left", b"\x00\x01")),
                         [b"\x00\x01"])

    def test_a_state_file_of_another_role_is_refused(self):
        error = self.restarted(lambda p: state_file.write(p, "right", b"state"))
        self.assertIn("left.state: the state of 'right', expected 'left'", str(error))

    def test_a_truncated_state_file_is_refused(self):
        def truncated(path):
            state_file.write(path, "left", b"state")
            os.truncate(path, 20)  # inside the role's name
        self.assertIn("left.state: truncated (ends at byte 20, in the header)",
                      str(self.restarted(truncated)))

    def test_a_file_that_is_no_state_file_is_refused(self):
        def other(path):
            with open(path, "wb") as f:
                f.write(b"node,x,u\n")
        self.assertIn("left.state: not a flexdie state file", str(self.restarted(other)))


class OwnMessages(ClientTest):
    """The participant's answers are checked before they leave."""

    def first_request(self):
        coupler, client = self.connected(lambda c: c.send(1, begin_increment=begin()))
        client.receive()
        coupler.join()
        return client

    def test_a_nan_in_the_condensed_g(self):
        client = self.first_request()
        bad = fp.condensed(np.eye(N), [0.0, math.nan], test_geometry())
        with self.assertRaises(fp.ProtocolError) as caught:
            client.reply(bad)
        self.assertIn("message from 'left' at increment 1: condensed.g[1] is not finite (nan)",
                      str(caught.exception))

    def test_a_negative_surface_thickness(self):
        client = self.first_request()
        geometry = fp.geometry([(3.0, 0.0), (3.5, 0.0), (4.0, 0.0)],
                               fp.sparse((2 * M, N), [0, 2, 2, 4], [0, 0, 1, 1],
                                         [1.0, 0.5, 0.5, 1.0]),
                               surfaces=[("end", range(M), +1, -0.5)])
        with self.assertRaises(fp.ProtocolError) as caught:
            client.reply(fp.condensed(np.eye(N), [0.0, 0.0], geometry))
        self.assertIn("condensed.geometry.surfaces['end'].thickness = -0.5 must be finite and >= 0",
                      str(caught.exception))

    def test_a_wrong_size_of_s(self):
        client = self.first_request()
        with self.assertRaises(fp.ProtocolError) as caught:
            client.reply(fp.condensed(np.eye(3), [0.0, 0.0], test_geometry()))
        self.assertIn("condensed.s is 3 x 3, expected 2 x 2", str(caught.exception))

    def test_the_wrong_answer(self):
        client = self.first_request()
        with self.assertRaises(fp.Error) as caught:
            client.reply(fp.limits())
        self.assertIn("begin_increment at increment 1 is answered by Condensed, not Limits",
                      str(caught.exception))

    def test_a_next_that_was_not_asked_for(self):
        coupler, client = self.connected(lambda c: increment_one(
            c, ("interface_increment", interface()), ("commit", wire.Commit(r_min=1.0))))
        client.receive(), client.reply(test_condensed())
        client.receive(), client.reply(fp.limits())
        client.receive()
        coupler.join()
        with self.assertRaises(fp.Error) as caught:
            client.reply(fp.committed({}, next=test_condensed()))
        self.assertIn("committed.next is sent, but commit at increment 1 carries no next load",
                      str(caught.exception))


class Version(unittest.TestCase):
    def test_the_client_speaks_the_version_of_the_cpp_processes(self):
        with open(os.path.join(SOURCE, "protocol", "Version.hpp")) as f:
            cpp = int(re.search(r"kProtocolVersion = (\d+);", f.read()).group(1))
        self.assertEqual(fp.PROTOCOL_VERSION, cpp,
                         "bump PROTOCOL_VERSION in python/flexdie/__init__.py with "
                         "protocol/Version.hpp")


class Builders(unittest.TestCase):
    def test_dense_is_row_major(self):
        d = fp.dense([[1.0, 2.0], [3.0, 4.0]])
        self.assertEqual((d.rows, d.cols, list(d.values)), (2, 2, [1.0, 2.0, 3.0, 4.0]))

    def test_sparse_from_triplets_and_from_an_array(self):
        s = fp.sparse((3, 2), [0, 2], [1, 0], [5.0, 6.0])
        self.assertEqual((s.rows, s.cols, list(s.row_index), list(s.col_index), list(s.values)),
                         (3, 2, [0, 2], [1, 0], [5.0, 6.0]))
        a = fp.sparse(np.array([[0.0, 5.0], [0.0, 0.0], [6.0, 0.0]]))
        self.assertEqual((a.rows, a.cols, sorted(zip(a.row_index, a.col_index, a.values))),
                         (3, 2, [(0, 1, 5.0), (2, 0, 6.0)]))

    def test_a_sparse_s_goes_as_s_sparse(self):
        c = fp.condensed(fp.sparse(np.eye(2)), [0.0, 0.0], test_geometry())
        self.assertEqual((c.s.rows, c.s_sparse.rows, len(c.s_sparse.values)), (0, 2, 2))

    def test_geometry_from_an_m_by_2_array_and_a_dense_g(self):
        g = fp.geometry(np.array([[1.0, 2.0]]), [[1.0], [0.0]], surfaces=[("end", [0], -1)])
        self.assertEqual(list(g.points), [1.0, 2.0])
        self.assertEqual((g.g.rows, g.g.cols, list(g.g.values)), (2, 1, [1.0]))
        self.assertEqual((g.surfaces[0].name, g.surfaces[0].outward_side), ("end", -1))
        self.assertEqual(g.surfaces[0].thickness, 0.0)  # a bulk body unless told
        thin = fp.geometry([(1.0, 2.0)], [[1.0], [0.0]], surfaces=[("face", [0], 1, 0.8)])
        self.assertEqual(thin.surfaces[0].thickness, 0.8)


class SceneAndCommandLine(unittest.TestCase):
    def scene_file(self, text):
        folder = tempfile.mkdtemp(prefix="flexdie_pyscene_")
        self.addCleanup(shutil.rmtree, folder, True)
        path = os.path.join(folder, "s.textproto")
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_a_mistyped_field_names_file_line_and_column(self):
        path = self.scene_file('name: "s"\nparticipant {\n  role: "a"\n  rol: "b"\n}\n')
        with self.assertRaises(fp.Error) as caught:
            fp.load_scene(path)
        self.assertIn(path + ":4:", str(caught.exception))
        self.assertIn("rol", str(caught.exception))

    def test_a_mistyped_field_inside_a_known_body_names_file_line_and_column(self):
        path = self.scene_file('name: "s"\nparticipant {\n  role: "a"\n'
                               '  [flexdie.stand_in.spring_chain] {\n    stiffnes: 1\n  }\n}\n')
        with self.assertRaises(fp.Error) as caught:
            fp.load_scene(path)
        self.assertIn(path + ":5:", str(caught.exception))
        self.assertIn("stiffnes", str(caught.exception))

    def test_the_own_body_and_its_defaults(self):
        path = self.scene_file(
            'name: "s"\n'
            'participant { role: "a" [flexdie.stand_in.spring_chain] { stiffness: 7 } }\n'
            'participant { role: "b" [flexdie.stand_in.spring_chain] { } }\n'
            'participant { role: "c" [flexdie.sheet.sheet] { thickness: 1 } }\n'
            'participant { role: "d" }\n')
        scene = fp.load_scene(path)
        block = fp.body(scene, "a", spring_chain_pb2.spring_chain, path)
        self.assertEqual(fp.value(block, "stiffness", 100.0), 7.0)
        self.assertEqual(fp.value(block, "cubic", 0.5), 0.5)
        self.assertEqual(fp.body(scene, "c", sheet_pb2.sheet).thickness, 1.0)
        with self.assertRaises(fp.Error) as caught:
            fp.body(scene, "e", spring_chain_pb2.spring_chain, path)
        self.assertIn(f"{path}: the scene has no participant with role 'e'", str(caught.exception))
        with self.assertRaises(fp.Error) as caught:
            fp.body(scene, "d", spring_chain_pb2.spring_chain, path)
        self.assertIn(f"{path}: participant 'd' has no body [flexdie.stand_in.spring_chain] "
                      "{ ... }", str(caught.exception))
        with self.assertRaises(fp.Error) as caught:
            fp.body(scene, "c", spring_chain_pb2.spring_chain, path)
        self.assertIn("(it holds [flexdie.sheet.sheet])", str(caught.exception))

    def test_a_third_partys_body_is_skipped(self):
        scene = fp.load_scene(self.scene_file(
            'name: "s"\nparticipant { role: "m" [acme.membrane.membrane] { tension: 3 '
            'layer { ply: [1, 2] } } }\n'
            'participant { role: "a" [flexdie.stand_in.spring_chain] { nodes: 4 } }\n'))
        self.assertEqual([p.role for p in scene.participant], ["m", "a"])
        self.assertEqual(fp.body(scene, "a", spring_chain_pb2.spring_chain).nodes, 4)

    def test_a_role_the_scene_lacks_is_an_error(self):
        path = self.scene_file('name: "s"\nparticipant { role: "left" }\n')
        err = io.StringIO()
        with redirect_stderr(err):
            status = fp.run(lambda client, options: None, "p.py",
                            ["--connect", "ipc:///tmp/nothing", "--scene", path, "--role", "right",
                             "--run-id", "s"])
        self.assertEqual(status, 1)
        self.assertIn(f"p.py (right): error at increment 0: {path}: the scene has no participant "
                      "with role 'right'", err.getvalue())

    def test_help_prints_the_usage_to_stdout_and_returns_0(self):
        out = io.StringIO()
        with redirect_stdout(out):
            status = fp.run(lambda client, options: None, "p.py", ["--help"])
        self.assertEqual(status, 0)
        self.assertIn("usage: p.py", out.getvalue())
        self.assertIn("--connect ENDPOINT", out.getvalue())
        run = subprocess.run([sys.executable, os.path.join(SOURCE, "tests", "fixtures",
                                                           "spring_chain.py"), "-h"],
                             capture_output=True, text=True, timeout=60)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("usage: spring_chain.py", run.stdout)

    def test_a_failure_in_the_participant_sends_abort_and_returns_1(self):
        """run(): an exception in the participant's code after the handshake reaches the
        coupler as Abort naming the role and the increment; the status is 1."""
        def script(c):
            c.welcome(run_id="s")
            c.send(1, begin_increment=begin())
            c.receive()  # the Abort

        def main(client, options):
            client.connect(test_geometry())
            client.receive()
            raise ZeroDivisionError("the stiffness is zero")

        coupler = FakeCoupler(script)
        self.addCleanup(coupler.cleanup)
        path = self.scene_file('name: "s"\nparticipant { role: "left" }\n')
        err = io.StringIO()
        with redirect_stderr(err):
            status = fp.run(main, "p.py", ["--connect", coupler.endpoint, "--scene", path,
                                           "--role", "left", "--run-id", "s"])
        coupler.join()
        self.assertEqual(status, 1)
        abort = coupler.received[-1]
        self.assertTrue(abort.HasField("abort"))
        self.assertEqual(abort.increment, 1)
        self.assertEqual(abort.abort.reason,
                         "left at increment 1: ZeroDivisionError: the stiffness is zero")
        self.assertIn("p.py (left): error at increment 1: ZeroDivisionError: the stiffness is "
                      "zero", err.getvalue())

    def test_an_abort_from_the_coupler_returns_1(self):
        def script(c):
            c.welcome(run_id="s")
            c.send(1, abort=wire.Abort(reason="'right' is gone"))

        def main(client, options):
            client.connect(test_geometry())
            for _ in client.requests():
                pass

        coupler = FakeCoupler(script)
        self.addCleanup(coupler.cleanup)
        path = self.scene_file('name: "s"\nparticipant { role: "left" }\n')
        err = io.StringIO()
        with redirect_stderr(err):
            status = fp.run(main, "p.py", ["--connect", coupler.endpoint, "--scene", path,
                                           "--role", "left", "--run-id", "s"])
        coupler.join()
        self.assertEqual(status, 1)
        self.assertEqual([e.WhichOneof("body") for e in coupler.received], ["hello"])
        self.assertIn("p.py (left): error at increment 0: the coupler aborted the run: "
                      "'right' is gone", err.getvalue())


if __name__ == "__main__":
    unittest.main()
