"""The participant's side of the flexdie wire protocol (version 7), in Python.

docs/protocol.md is the contract; this module is one implementation of it, as small as
CoSimIO's call set:

    client = Client(endpoint, role, run_id, timeout=0)   # DEALER socket, routing id = role
    output_folder = client.connect(geometry, software)   # Hello -> Welcome (checked)
    request = client.receive()                           # the next coupler message, checked
    client.checkpoint()                                  # the state file a request asks for
    client.reply(message)                                # the answer to that request
    client.close()                                       # linger, so the last message leaves

`receive()` returns a `Request` whose `kind` (a `Kind`) says which message came:
BEGIN_INCREMENT, INTERFACE_INCREMENT, COMMIT, CORRECTION_INCREMENT, SETTLE, FINISH or ABORT.
Every received message passes the checks of protocol/MessageCheck.cpp (protocol_version,
sender, sizes against the n and m declared in the Hello, finiteness of every double, ranges,
`next` only where allowed) and the order of the sequence; a failure raises `ProtocolError`
naming the field and the increment, e.g.
"message from 'coupler' at increment 7: commit.r_min = 0 lies outside (0, 1]".
The participant's own messages pass the same checks before they leave.

The builders (`dense`, `sparse`, `surface`, `geometry`, `condensed`, `step_limit`, `limits`,
`committed`, `correction`) make the protobuf messages from numpy arrays, and `run()` wraps a
participant's main function with the standard command line (`--connect ENDPOINT --scene FILE
--role ROLE --run-id ID [--timeout S]`), the scene file and the error handling: any
exception sends Abort with a reason naming the role and the increment, and the process exits 1.

Checkpoint and restart: a participant that gives `connect()` both `save_state() -> bytes` and
`restore_state(data)` says `saves_state = true` in its Hello; it calls `checkpoint()` after
committing (or settling) and before condensing `next`, and the client writes the state file
the request names (flexdie.state_file) and reports it in the answer; a Welcome with
`restore_file` makes connect() call `restore_state` with that file's bytes.

A participant reads its own body from the scene with `body(scene, role, extension)`, e.g.
`body(options.scene, options.role, spring_chain_pb2.spring_chain)`.

Needs pyzmq, protobuf, numpy and the generated `coupling_pb2`, `scene_pb2`, `participant_pb2`
(and the bodies' modules, e.g. `spring_chain_pb2`) on PYTHONPATH (`<build>/python`, where the
build also copies this package).
"""

import argparse
import enum
import math
import sys
import time
import traceback

import numpy as np
import zmq
import zmq.utils.monitor
from google.protobuf import text_format

try:
    import coupling_pb2
    import scene_pb2
except ImportError as _missing:  # pragma: no cover - a set-up error, explained
    raise ImportError(
        f"flexdie.participant needs the generated bindings coupling_pb2 and scene_pb2 "
        f"({_missing}): put the build's python/ folder on PYTHONPATH "
        f"(PYTHONPATH=<build>/python)") from None

from . import PROTOCOL_VERSION  # protocol/Version.hpp, docs/protocol.md
from . import state_file

COUPLER = "coupler"
POLL_SLICE_MS = 50          # as the C++ client: poll in slices, look at the monitor in between
LINGER_MS = 2000
DEFAULT_HANDSHAKE_TIMEOUT_S = 30.0  # the scene's numerics.handshake_timeout_s default

# docs/protocol.md, "Message size": the largest message the coupler may send, checked before it
# is parsed; the same rule as the C++ receiver (protocol/MessageSizeLimit).
HANDSHAKE_MESSAGE_LIMIT = 8 << 20  # before the Welcome: 8 MiB


def message_size_limit(n, m):
    """1 MiB + 64 (n^2 + 2 m n + n + 2 m) bytes for a participant of n interface DOFs and m
    points (the shape its Hello declared)."""
    return 1048576 + 64 * (n * n + 2 * m * n + n + 2 * m)


# --------------------------------------------------------------------------------------
# Errors
# --------------------------------------------------------------------------------------

class Error(Exception):
    """A failure with a message meant for the user (reported as it is in the Abort)."""


class ProtocolError(Error):
    """A message failed a check, or came out of order."""


class CouplerLost(Error):
    """The connection to the coupler dropped, or no message came within the timeout."""


class CouplerAborted(Error):
    """The coupler sent Abort (`reason`, `output_tag`)."""

    def __init__(self, reason, output_tag="", increment=0):
        super().__init__(f"the coupler aborted the run: {reason}")
        self.reason, self.output_tag, self.increment = reason, output_tag, increment


def _num(value):
    """A double as in the messages: shortest repr, "0" rather than "0.0"."""
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


# --------------------------------------------------------------------------------------
# Checks (protocol/MessageCheck.cpp, docs/protocol.md "Invariants")
# --------------------------------------------------------------------------------------

class _Check:
    def __init__(self, sender, increment, n, m):
        self.sender, self.increment, self.n, self.m = sender, increment, n, m

    def fail(self, what):
        raise ProtocolError(f"message from '{self.sender}' at increment {self.increment}: {what}")

    def finite(self, values, field):
        a = np.asarray(values, dtype=np.float64)
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            self.fail(f"{field}[{bad[0]}] is not finite ({_num(a[bad[0]])})")

    def scalar(self, value, field):
        if not math.isfinite(value):
            self.fail(f"{field} is not finite ({_num(value)})")

    def size(self, actual, expected, field):
        if actual != expected:
            self.fail(f"{field} has {actual} entries, expected {expected}")

    def triplets(self, s, field):
        self.size(len(s.row_index), len(s.values), field + ".row_index")
        self.size(len(s.col_index), len(s.values), field + ".col_index")
        if len(s.values):
            rows = np.asarray(s.row_index, dtype=np.int64)
            cols = np.asarray(s.col_index, dtype=np.int64)
            outside = np.flatnonzero((rows >= s.rows) | (cols >= s.cols))
            if outside.size:
                self.fail(f"{field} entry {outside[0]} lies outside the matrix")
        self.finite(s.values, field + ".values")

    def geometry(self, g, field, n, m):
        self.size(len(g.points), 2 * m, field + ".points")
        self.finite(g.points, field + ".points")
        if g.g.rows != 2 * m or g.g.cols != n:
            self.fail(f"{field}.g is {g.g.rows} x {g.g.cols}, expected {2 * m} x {n}")
        self.triplets(g.g, field + ".g")
        for s in g.surfaces:
            if s.outward_side not in (1, -1):
                self.fail(f"{field}.surfaces['{s.name}'].outward_side must be +1 or -1")
            if not (math.isfinite(s.thickness) and s.thickness >= 0.0):
                self.fail(f"{field}.surfaces['{s.name}'].thickness = {s.thickness} must be "
                          f"finite and >= 0")
            for p in s.points:
                if p >= m:
                    self.fail(f"{field}.surfaces['{s.name}'] names point {p} of {m}")
        if len(g.dof_names):
            self.size(len(g.dof_names), n, field + ".dof_names")

    def matrix(self, dense, sparse, message):
        """S as `s` or `s_sparse`, not both; returns whether one was sent."""
        has_dense = dense.rows != 0 or dense.cols != 0
        has_sparse = sparse.rows != 0 or sparse.cols != 0
        if has_dense and has_sparse:
            self.fail(f"{message}.s and {message}.s_sparse are both sent")
        if not has_dense and len(dense.values):
            self.fail(f"{message}.s is 0 x 0 but has values")
        if not has_sparse and (len(sparse.values) or len(sparse.row_index) or
                               len(sparse.col_index)):
            self.fail(f"{message}.s_sparse is 0 x 0 but has entries")
        for has, s, name in ((has_dense, dense, ".s"), (has_sparse, sparse, ".s_sparse")):
            if has and (s.rows != self.n or s.cols != self.n):
                self.fail(f"{message}{name} is {s.rows} x {s.cols}, expected {self.n} x {self.n}")
        if has_dense:
            self.size(len(dense.values), self.n * self.n, message + ".s.values")
            self.finite(dense.values, message + ".s.values")
        if has_sparse:
            self.triplets(sparse, message + ".s_sparse")
        return has_dense or has_sparse

    def load(self, b, field):
        for name in ("stroke_increment", "pressure_increment", "control_increment"):
            self.scalar(getattr(b, name), f"{field}.{name}")
        if not 0.02 <= b.residual_step_fraction <= 1.0:
            self.fail(f"{field}.residual_step_fraction = {_num(b.residual_step_fraction)} "
                      f"outside [0.02, 1]")

    def forces(self, values, field):
        if len(values):
            self.size(len(values), 2 * self.m, field)
        self.finite(values, field)

    def condensed(self, c, field):
        if not self.matrix(c.s, c.s_sparse, field) and self.n > 0:
            self.fail(f"{field}.s is 0 x 0 and {field}.s_sparse is empty: S is missing")
        self.size(len(c.g), self.n, field + ".g")
        self.finite(c.g, field + ".g")
        self.geometry(c.geometry, field + ".geometry", self.n, self.m)

    def committed(self, c, field):
        for name, value in c.summary.items():
            if not math.isfinite(value):
                self.fail(f"{field}.summary['{name}'] is not finite ({_num(value)})")
        if c.HasField("next"):
            self.condensed(c.next, field + ".next")

    def body(self, name, b):
        if name == "hello":
            if not b.role:
                self.fail("hello.role is empty")
            if len(b.geometry.points) % 2:
                self.fail("hello.geometry.points has an odd count")
            self.geometry(b.geometry, "hello.geometry", b.interface_dofs,
                          len(b.geometry.points) // 2)
        elif name == "begin_increment":
            self.load(b, "begin_increment")
        elif name == "interface_increment":
            self.size(len(b.dx), self.n, "interface_increment.dx")
            self.finite(b.dx, "interface_increment.dx")
            self.forces(b.point_forces, "interface_increment.point_forces")
        elif name == "commit":
            if not (b.r_min > 0.0 and b.r_min <= 1.0):
                self.fail(f"commit.r_min = {_num(b.r_min)} lies outside (0, 1]")
            self.forces(b.contact_forces, "commit.contact_forces")
            if b.HasField("next"):
                if b.equilibrium_iteration:
                    self.fail("commit.next is sent with equilibrium_iteration (the next load "
                              "comes with the last CorrectionIncrement or the Settle)")
                self.load(b.next, "commit.next")
        elif name == "correction_increment":
            self.size(len(b.dx), self.n, "correction_increment.dx")
            self.finite(b.dx, "correction_increment.dx")
            self.forces(b.contact_forces, "correction_increment.contact_forces")
            if b.HasField("next"):
                if not b.last:
                    self.fail("correction_increment.next is sent without last")
                self.load(b.next, "correction_increment.next")
        elif name == "settle":
            self.forces(b.contact_forces, "settle.contact_forces")
            if b.HasField("next"):
                self.load(b.next, "settle.next")
        elif name == "condensed":
            self.condensed(b, "condensed")
        elif name == "limits":
            for limit in b.limits:
                if not (math.isfinite(limit.value) and limit.value > 0.0):
                    self.fail(f"limits: {limit.kind} at {limit.where} has value "
                              f"{_num(limit.value)}, must be finite and > 0")
                if not (math.isfinite(limit.r) and math.isfinite(limit.z)):
                    self.fail(f"limits: {limit.kind} has a non-finite location")
            for key, value in b.quantity_increments.items():
                if not math.isfinite(value):
                    self.fail(f"limits.quantity_increments['{key}'] is not finite")
        elif name == "committed":
            self.committed(b, "committed")
        elif name == "correction":
            if len(b.g) or len(b.geometry.points):  # both empty: the residual only
                self.size(len(b.g), self.n, "correction.g")
                self.finite(b.g, "correction.g")
                self.geometry(b.geometry, "correction.geometry", self.n, self.m)
            self.scalar(b.residual_norm, "correction.residual_norm")
            self.matrix(b.s, b.s_sparse, "correction")  # neither: the increment's S holds
            if b.HasField("committed"):
                self.committed(b.committed, "correction.committed")
        elif name is None:
            self.fail("the envelope has no body")


def check_envelope(envelope, expected_sender, n, m):
    """Raises ProtocolError when `envelope` breaks an invariant of docs/protocol.md; n, m are
    the interface DOFs and points declared in the Hello."""
    check = _Check(envelope.sender, envelope.increment, n, m)
    if envelope.protocol_version != PROTOCOL_VERSION:
        check.fail(f"protocol_version is {envelope.protocol_version}, this client speaks "
                   f"version {PROTOCOL_VERSION} (use a coupler of the same flexdie version)")
    if expected_sender and envelope.sender != expected_sender:
        check.fail(f"sender is '{envelope.sender}', expected '{expected_sender}'")
    name = envelope.WhichOneof("body")
    check.body(name, getattr(envelope, name) if name else None)


# --------------------------------------------------------------------------------------
# Requests
# --------------------------------------------------------------------------------------

class Kind(enum.Enum):
    """Which coupler message a Request is (the Envelope's body field)."""
    BEGIN_INCREMENT = "begin_increment"
    INTERFACE_INCREMENT = "interface_increment"
    COMMIT = "commit"
    CORRECTION_INCREMENT = "correction_increment"
    SETTLE = "settle"
    FINISH = "finish"
    ABORT = "abort"


class Load:
    """A trial load (BeginIncrement, or the `next` of a Commit, CorrectionIncrement, Settle)."""
    __slots__ = ("stroke_increment", "pressure_increment", "control_increment",
                 "residual_step_fraction")

    def __init__(self, b):
        self.stroke_increment = b.stroke_increment
        self.pressure_increment = b.pressure_increment
        self.control_increment = b.control_increment
        # A participant that corrects its own out-of-balance force R adds R / this to its trial
        # right-hand side (docs/protocol.md, "The residual-force correction").
        self.residual_step_fraction = b.residual_step_fraction

    def __repr__(self):
        return (f"Load(stroke_increment={self.stroke_increment}, pressure_increment="
                f"{self.pressure_increment}, control_increment={self.control_increment})")


def _array(values):
    return np.asarray(values, dtype=np.float64) if len(values) else None


class Request:
    """One coupler message: `kind`, `increment` (the Envelope's k), `message` (the protobuf
    body) and its fields as Python values; a field the message does not have is None/False/[].

    load                  BEGIN_INCREMENT: the trial load (a Load)
    next                  COMMIT, CORRECTION_INCREMENT (last), SETTLE: the next increment's
                          load, whose Condensed goes with the answer; None when absent
    dx                    INTERFACE_INCREMENT, CORRECTION_INCREMENT: numpy array of n values
    point_forces          INTERFACE_INCREMENT: 2 m values, or None
    contact_forces        COMMIT, CORRECTION_INCREMENT, SETTLE: 2 m values, or None
    r_min, controlling_limit, equilibrium_iteration   COMMIT
    output_tags           COMMIT, SETTLE: outputs to write now
    last                  CORRECTION_INCREMENT
    revert                SETTLE
    reason                FINISH, ABORT
    output_tag            ABORT: write the last committed state under this tag first
    """

    def __init__(self, kind, increment, message):
        self.kind, self.increment, self.message = kind, increment, message
        self.load = self.next = self.dx = self.point_forces = self.contact_forces = None
        self.r_min = None
        self.controlling_limit = self.reason = self.output_tag = ""
        self.output_tags = []
        self.equilibrium_iteration = self.last = self.revert = False
        b = message
        if kind is Kind.BEGIN_INCREMENT:
            self.load = Load(b)
        elif kind is Kind.INTERFACE_INCREMENT:
            self.dx, self.point_forces = _array(b.dx), _array(b.point_forces)
        elif kind is Kind.COMMIT:
            self.r_min, self.controlling_limit = b.r_min, b.controlling_limit
            self.output_tags = list(b.output_tags)
            self.equilibrium_iteration = b.equilibrium_iteration
        elif kind is Kind.CORRECTION_INCREMENT:
            self.dx, self.last = _array(b.dx), b.last
        elif kind is Kind.SETTLE:
            self.revert, self.output_tags = b.revert, list(b.output_tags)
        elif kind in (Kind.FINISH, Kind.ABORT):
            self.reason = b.reason
            self.output_tag = b.output_tag if kind is Kind.ABORT else ""
        if kind in (Kind.COMMIT, Kind.CORRECTION_INCREMENT, Kind.SETTLE):
            self.contact_forces = _array(b.contact_forces)
            self.next = Load(b.next) if b.HasField("next") else None

    def __repr__(self):
        name = self.kind.name if self.kind is not None else "WELCOME"
        return f"Request({name}, increment {self.increment})"


# The answers a request takes (an Abort is always possible).
_ANSWERS = {Kind.BEGIN_INCREMENT: "condensed", Kind.INTERFACE_INCREMENT: "limits",
            Kind.COMMIT: "committed", Kind.CORRECTION_INCREMENT: "correction",
            Kind.SETTLE: "committed"}


# --------------------------------------------------------------------------------------
# The client
# --------------------------------------------------------------------------------------

class Client:
    """The DEALER connection to the coupler and the participant's place in the sequence."""

    def __init__(self, endpoint, role, run_id, timeout=0.0, handshake_timeout=None):
        """Creates the socket (routing id = role) and connects it; nothing is sent yet.
        timeout: longest wait [s] for each coupler message; 0 or None: as long as the
        coupler's connection stands. handshake_timeout: longest wait for the Welcome (None or
        0: as timeout; else the smaller of the two)."""
        if not role:
            raise Error("the role is empty")
        self.endpoint, self.role, self.run_id = endpoint, role, run_id
        self.timeout = float(timeout or 0.0)
        self.handshake_timeout = handshake_timeout
        self.increment = 0          # the increment being served (0 in the handshake)
        self.output_folder = None
        self.n = self.m = None      # declared in the Hello
        self.transport_s = 0.0      # cumulative seconds spent waiting for the coupler
        self.finished = False
        self.aborted = None         # the coupler's Abort (a Request), once it came
        self.hello_sent = False
        self._iterates = False
        self._save_state = self._restore_state = None
        self._checkpoint = None     # (bytes, digest) of the state file written for _request
        self._request = None        # the request awaiting its answer
        self._expect = {}           # body name -> expected increment (None: any)
        self._connected = False     # the monitor saw the connection
        self._lost = None
        self._context = zmq.Context()
        self._socket = self._context.socket(zmq.DEALER)
        self._socket.setsockopt(zmq.ROUTING_ID, role.encode("utf-8"))
        self._socket.setsockopt(zmq.LINGER, LINGER_MS)
        self._socket.setsockopt(zmq.MAXMSGSIZE, 2**31 - 1)  # the most protobuf parses
        self._socket.setsockopt(zmq.HEARTBEAT_IVL, 1000)      # tcp: a silent host drops
        self._socket.setsockopt(zmq.HEARTBEAT_TIMEOUT, 5000)
        self._monitor = self._socket.get_monitor_socket(
            zmq.EVENT_CONNECTED | zmq.EVENT_DISCONNECTED)
        try:
            self._socket.connect(endpoint)
        except zmq.ZMQError as exc:
            self._close_sockets(0)
            raise Error(f"cannot connect to '{endpoint}': {exc} (expected tcp://HOST:PORT, "
                        f"ipc://PATH or inproc://NAME)") from None

    # -- the calls ---------------------------------------------------------------------

    def connect(self, geometry, software="flexdie.participant", iterates=False,
                save_state=None, restore_state=None):
        """Hello (role, run id, software, n = G's columns, geometry) -> Welcome, whose run id
        must equal ours; returns the output folder. Raises CouplerAborted on Abort.
        iterates=False: a Commit that asks for an equilibrium iteration raises an Error that
        names numerics.equilibrium_iterations (this participant does not iterate).
        save_state() -> bytes and restore_state(data): the participant's whole state, exactly;
        with both, the Hello says saves_state (checkpoint()), and a Welcome with restore_file
        (a restart) restores that file's state before the first increment."""
        if self.hello_sent:
            raise Error("connect() was called twice")
        if (save_state is None) != (restore_state is None):
            raise Error("connect() takes both save_state and restore_state, or neither")
        self._save_state, self._restore_state = save_state, restore_state
        hello = coupling_pb2.Hello(role=self.role, run_id=self.run_id, software=software,
                                   interface_dofs=geometry.g.cols,
                                   saves_state=save_state is not None)
        hello.geometry.CopyFrom(geometry)
        self._send("hello", hello, check_shape=False)
        self.hello_sent = True
        self.n, self.m = geometry.g.cols, len(geometry.points) // 2
        self._iterates = iterates
        self._expect = {"welcome": 0}
        bounds = [t for t in (self.timeout, self.handshake_timeout) if t]
        request = self._receive(min(bounds) if bounds else 0.0, "welcome")
        if request.kind is Kind.ABORT:
            raise CouplerAborted(request.reason, request.output_tag, request.increment)
        welcome = request.message
        if welcome.run_id != self.run_id:
            raise Error(f"the coupler runs '{welcome.run_id}', this participant was started "
                        f"for run '{self.run_id}'")
        if not welcome.output_folder:
            raise ProtocolError("message from 'coupler' at increment 0: "
                                "welcome.output_folder is empty")
        self.output_folder = welcome.output_folder
        self._expect = {"begin_increment": 1, "finish": None}
        if welcome.restore_file:
            self._restore(welcome.restore_file)
            self._expect = {"begin_increment": None, "finish": None}  # k + 1 of the checkpoint
        return self.output_folder

    def checkpoint(self):
        """Writes the state file the current request asks for (`checkpoint_file` of a Commit,
        of a last CorrectionIncrement with `next`, of a Settle) from save_state(); call it
        after committing (or settling) and before condensing `next`. reply() then reports the
        file in the Committed. Returns (bytes, digest), or None when the request asks for
        none."""
        request = self._request
        if request is None:
            raise Error("checkpoint() with no request awaiting an answer")
        path = _checkpoint_file(request)
        if not path:
            return None
        if self._save_state is None:
            raise Error(f"the coupler asks for the checkpoint file {path}, but this "
                        f"participant has no checkpoints (connect(save_state=, restore_state=))")
        try:
            self._checkpoint = state_file.write(path, self.role, self._save_state())
        except state_file.StateFileError as exc:
            raise Error(str(exc)) from None
        return self._checkpoint

    def receive(self, timeout=None):
        """The next coupler message as a Request, checked (sizes, finiteness, ranges, order).
        Raises ProtocolError on a malformed or unexpected message, CouplerLost when the
        connection drops or nothing comes within the timeout (None: the client's)."""
        if not self.hello_sent:
            raise Error("receive() before connect()")
        if self.finished:
            raise Error("receive() after Finish: the run is over")
        if self.aborted is not None:
            raise CouplerAborted(self.aborted.reason, self.aborted.output_tag,
                                 self.aborted.increment)
        if self._request is not None:
            raise Error(f"the answer to {self._request.kind.value} at increment "
                        f"{self._request.increment} was not sent (reply() first)")
        request = self._receive(self.timeout if timeout is None else timeout,
                                " or ".join(sorted(self._expect)))
        if request.kind is Kind.FINISH:
            self.finished = True
        elif request.kind is Kind.ABORT:
            self.aborted = request
        else:
            self.increment = request.increment
            if request.kind is Kind.COMMIT and request.equilibrium_iteration and \
                    not self._iterates:
                self._request = request  # answered by the Abort run() sends
                raise Error("the scene asks for equilibrium iterations "
                            "(numerics.equilibrium_iterations), which this participant does "
                            "not take part in; set it to 0")
            self._request = request
            self._checkpoint = None
        return request

    def requests(self):
        """receive() in a loop: yields every request; ends after FINISH or ABORT."""
        while True:
            request = self.receive()
            yield request
            if request.kind in (Kind.FINISH, Kind.ABORT):
                return

    def reply(self, message):
        """Sends the answer to the current request: a Condensed (to BEGIN_INCREMENT), Limits
        (INTERFACE_INCREMENT), Committed (COMMIT, SETTLE; with `next` where the request has
        one), Correction (COMMIT with equilibrium_iteration, CORRECTION_INCREMENT), or Abort.
        The message is checked as the coupler will check it."""
        name = _body_name(message)
        if name == "abort":
            return self.abort(message.reason, prefix=False)
        request = self._request
        if request is None:
            raise Error(f"reply({type(message).__name__}) with no request awaiting an answer")
        expected = _ANSWERS[request.kind]
        if request.kind is Kind.COMMIT and request.equilibrium_iteration:
            expected = "correction"
        if name != expected:
            raise Error(f"{request.kind.value} at increment {request.increment} is answered "
                        f"by {_message_name(expected)}, not {type(message).__name__}")
        k = request.increment
        ahead = False  # the answer carries the next increment's Condensed
        if name == "committed":
            ahead = message.HasField("next")
            if ahead and request.next is None:
                raise Error(f"committed.next is sent, but {request.kind.value} at increment "
                            f"{k} carries no next load")
        if name == "correction" and message.HasField("committed"):
            if not (request.kind is Kind.CORRECTION_INCREMENT and request.next is not None):
                raise Error("correction.committed is sent, but only the answer to a last "
                            "CorrectionIncrement with a next load carries it")
            ahead = message.committed.HasField("next")
        summary = message.summary if name == "committed" else \
            message.committed.summary if name == "correction" and ahead else None
        self._report_checkpoint(request, message, name)
        if summary is not None and "time.transport_s" not in summary:
            summary["time.transport_s"] = self.transport_s  # for run.json
        self._send(name, message)
        self._request = None
        if name == "condensed":
            self._expect = {"interface_increment": k}
        elif name == "limits":
            self._expect = {"commit": k}
        elif name == "committed":
            if ahead:
                self._expect = {"interface_increment": k + 1}
            else:
                self._expect = {"begin_increment": k + 1, "finish": None}
                if request.next is not None:
                    self.increment = k + 1  # it could not be condensed: the Abort follows
        elif request.kind is Kind.CORRECTION_INCREMENT and request.last:
            self._expect = {"settle": k}
            if ahead:
                self._expect["interface_increment"] = k + 1
        else:
            self._expect = {"correction_increment": k, "settle": k}

    def abort(self, reason, prefix=True):
        """Sends Abort (at any time; best effort: a lost coupler is not an error here), with
        the reason prefixed by "ROLE at increment K: " unless prefix is False."""
        if prefix:
            reason = f"{self.role} at increment {self.increment}: {reason}"
        self._request = None
        self._expect = {}
        try:
            self._send("abort", coupling_pb2.Abort(reason=reason), check_shape=False)
        except Error:
            pass

    def close(self):
        """Closes the socket; a message still queued gets up to 2 s to leave (none when the
        coupler was never reached or is lost)."""
        if self._socket is None:
            return
        self._drain_monitor()
        self._close_sockets(LINGER_MS if self._connected and self._lost is None else 0)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- internals ---------------------------------------------------------------------

    def _restore(self, path):
        if self._restore_state is None:
            raise Error(f"the coupler restarts from {path}, but this participant has no "
                        f"checkpoints (connect(save_state=, restore_state=))")
        try:
            payload = state_file.read(path, self.role)
        except state_file.StateFileError as exc:
            raise Error(str(exc)) from None
        try:
            self._restore_state(payload)
        except Exception as exc:  # the participant's own check of its state
            raise Error(f"{path}: {exc}") from None

    def _report_checkpoint(self, request, message, name):
        """The state file written for `request` into the Committed of `message`."""
        written, self._checkpoint = self._checkpoint, None
        out = message if name == "committed" else \
            message.committed if name == "correction" and message.HasField("committed") else None
        if out is None or not _checkpoint_file(request):
            return
        if written is None:
            raise Error(f"{request.kind.value} at increment {request.increment} asks for the "
                        f"checkpoint file {_checkpoint_file(request)}: call client.checkpoint() "
                        f"after committing, before condensing next")
        out.checkpoint_bytes, out.checkpoint_digest = written

    def _close_sockets(self, linger_ms):
        try:
            self._socket.disable_monitor()
        except zmq.ZMQError:
            pass
        self._monitor.close(0)
        self._socket.close(linger_ms)
        self._context.term()
        self._socket = None

    def _send(self, name, body, check_shape=True):
        if self._socket is None:
            raise Error("the client is closed")
        env = coupling_pb2.Envelope(protocol_version=PROTOCOL_VERSION, sender=self.role,
                                    increment=self.increment)
        getattr(env, name).CopyFrom(body)
        if check_shape:
            check_envelope(env, self.role, self.n, self.m)
        elif name == "hello":
            check_envelope(env, self.role, 0, 0)
        try:
            self._socket.send(env.SerializeToString(), zmq.NOBLOCK)
        except zmq.Again:
            raise CouplerLost(f"cannot send {name} to the coupler at {self.endpoint} "
                              "(no connection, send queue full)") from None

    def _drain_monitor(self):
        while True:
            try:
                event = zmq.utils.monitor.recv_monitor_message(self._monitor, zmq.NOBLOCK)
            except zmq.Again:
                return
            if event["event"] == zmq.EVENT_CONNECTED:
                self._connected = True
            elif event["event"] == zmq.EVENT_DISCONNECTED:
                self._lost = f"the connection to the coupler at {self.endpoint} was dropped"

    def _receive(self, timeout, waiting_for):
        start = time.monotonic()
        while True:
            if self._socket.poll(POLL_SLICE_MS, zmq.POLLIN):
                frames = self._socket.recv_multipart()
                break
            # Nothing came in this slice: is the coupler still there?
            self._drain_monitor()
            if self._lost:
                raise CouplerLost(f"{self._lost} (waiting for {waiting_for})")
            waited = time.monotonic() - start
            if timeout and waited > timeout:
                self._lost = f"no message from the coupler within {timeout:g} s"
                raise CouplerLost(f"{self._lost} (waiting for {waiting_for})")
        self.transport_s += time.monotonic() - start
        if len(frames) != 1:
            raise ProtocolError(f"a message from the coupler has {len(frames)} frames, "
                                "expected 1")
        welcomed = self.output_folder is not None
        limit = message_size_limit(self.n, self.m) if welcomed else HANDSHAKE_MESSAGE_LIMIT
        if len(frames[0]) > limit:
            shape = f"for this interface (n = {self.n}, m = {self.m})" if welcomed else \
                "before the handshake"
            raise ProtocolError(f"message from '{COUPLER}' of {len(frames[0])} bytes exceeds the "
                                f"limit of {limit} bytes {shape} (docs/protocol.md, \"Message "
                                f"size\")")
        env = coupling_pb2.Envelope()
        try:
            env.ParseFromString(frames[0])
        except Exception:  # google.protobuf.message.DecodeError
            raise ProtocolError(f"a message from the coupler is not a valid flexdie Envelope "
                                f"({len(frames[0])} bytes): is the peer a flexdie coupler of "
                                f"the same protocol version?") from None
        check_envelope(env, COUPLER, self.n, self.m)
        name = env.WhichOneof("body")
        if name != "abort":
            if name not in self._expect:
                raise ProtocolError(f"message from '{COUPLER}' at increment {env.increment}: "
                                    f"got {name}, expected {waiting_for}")
            k = self._expect[name]
            if k is not None and env.increment != k:
                raise ProtocolError(f"message from '{COUPLER}' at increment {env.increment}: "
                                    f"{name} for increment {env.increment}, expected increment "
                                    f"{k}")
        if name == "welcome":
            return Request(None, env.increment, env.welcome)
        return Request(Kind(name), env.increment, getattr(env, name))


def _checkpoint_file(request):
    """The state file `request` asks for ("": none)."""
    if request.kind is Kind.COMMIT and not request.equilibrium_iteration or \
            request.kind is Kind.SETTLE or \
            request.kind is Kind.CORRECTION_INCREMENT and request.next is not None:
        return request.message.checkpoint_file
    return ""


def _body_name(message):
    names = {"Condensed": "condensed", "Limits": "limits", "Committed": "committed",
             "Correction": "correction", "Abort": "abort"}
    name = names.get(type(message).DESCRIPTOR.name if hasattr(type(message), "DESCRIPTOR")
                     else None)
    if name is None:
        raise Error(f"a participant answers with Condensed, Limits, Committed, Correction or "
                    f"Abort, not {type(message).__name__}")
    return name


def _message_name(body):
    return {"condensed": "Condensed", "limits": "Limits", "committed": "Committed",
            "correction": "Correction"}[body]


# --------------------------------------------------------------------------------------
# Builders: numpy arrays -> protobuf messages
# --------------------------------------------------------------------------------------

def _floats(values):
    return np.asarray(values, dtype=np.float64).ravel().tolist()


def dense(S):
    """A DenseMatrix from a 2-D array, row-major."""
    S = np.atleast_2d(np.asarray(S, dtype=np.float64))
    return coupling_pb2.DenseMatrix(rows=S.shape[0], cols=S.shape[1],
                                    values=S.ravel(order="C").tolist())


def sparse(shape, rows=None, cols=None, values=None):
    """A SparseMatrix of `shape` (rows, cols) from triplets (duplicates are summed by the
    coupler), or, when only a 2-D array is given as `shape`, from its non-zero entries."""
    if rows is None and np.ndim(shape) == 2:
        A = np.asarray(shape, dtype=np.float64)
        rows, cols = np.nonzero(A)
        return sparse(A.shape, rows, cols, A[rows, cols])
    rows, cols, values = (np.asarray(a).ravel() for a in (rows, cols, values))
    if not len(rows) == len(cols) == len(values):
        raise Error(f"sparse(): {len(rows)} rows, {len(cols)} cols, {len(values)} values")
    return coupling_pb2.SparseMatrix(rows=int(shape[0]), cols=int(shape[1]),
                                     row_index=rows.astype(np.int64).tolist(),
                                     col_index=cols.astype(np.int64).tolist(),
                                     values=_floats(values))


def surface(name, points, outward_side=1, thickness=0.0):
    """A Surface: point indices in walking order; outward_side +1 or -1; thickness: the body's
    reference thickness there [mm] for the coupler's penetration guard, 0 for a bulk body
    (docs/protocol.md)."""
    return coupling_pb2.Surface(name=name, points=[int(p) for p in points],
                                outward_side=int(outward_side), thickness=float(thickness))


def geometry(points, G, surfaces=(), dof_names=()):
    """An InterfaceGeometry. points: m (r, z) pairs (an m x 2 array or 2 m values); G:
    (2 m) x n, a SparseMatrix (sparse()) or a dense 2-D array; surfaces: Surface messages or
    (name, points[, outward_side[, thickness]]) tuples."""
    g = coupling_pb2.InterfaceGeometry(points=_floats(points), dof_names=list(dof_names))
    g.g.CopyFrom(G if isinstance(G, coupling_pb2.SparseMatrix) else sparse(G))
    for s in surfaces:
        g.surfaces.append(s if isinstance(s, coupling_pb2.Surface) else surface(*s))
    return g


def _set_matrix(S, dense_field, sparse_field):
    if isinstance(S, coupling_pb2.SparseMatrix):
        sparse_field.CopyFrom(S)
    else:
        dense_field.CopyFrom(dense(S))


def condensed(S, g, geometry, symmetric=False):
    """A Condensed: S (n x n: a 2-D array, sent dense, or a SparseMatrix), g (n values), the
    geometry at the start of the increment, and whether S is symmetric."""
    c = coupling_pb2.Condensed(g=_floats(g), symmetric=bool(symmetric))
    _set_matrix(S, c.s, c.s_sparse)
    c.geometry.CopyFrom(geometry)
    return c


def step_limit(value, kind, where="", r=0.0, z=0.0):
    """A StepLimit: the fraction `value` > 0 of the trial increment at which `kind` happens."""
    return coupling_pb2.StepLimit(value=float(value), kind=kind, where=where, r=float(r),
                                  z=float(z))


def limits(step_limits=(), quantity_increments=None):
    """A Limits: StepLimit messages (step_limit()) and a dict of trial quantity increments."""
    out = coupling_pb2.Limits(limits=list(step_limits))
    for key, value in (quantity_increments or {}).items():
        out.quantity_increments[key] = float(value)
    return out


def committed(summary=None, next=None):
    """A Committed: the summary (dict) and, answering a request with `next`, the next
    increment's Condensed."""
    out = coupling_pb2.Committed()
    for key, value in (summary or {}).items():
        out.summary[key] = float(value)
    if next is not None:
        out.next.CopyFrom(next)
    return out


def correction(residual_norm, g=None, geometry=None, S=None, symmetric=False, diverged="",
               committed=None):
    """A Correction: the residual norm; g and geometry (omitted answering a last
    CorrectionIncrement); S re-condensed (None: the increment's S holds); diverged (why);
    committed (answering a last CorrectionIncrement with next)."""
    out = coupling_pb2.Correction(residual_norm=float(residual_norm), diverged=diverged)
    if g is not None:
        out.g.extend(_floats(g))
    if geometry is not None:
        out.geometry.CopyFrom(geometry)
    if S is not None:
        _set_matrix(S, out.s, out.s_sparse)
        out.symmetric = bool(symmetric)
    if committed is not None:
        out.committed.CopyFrom(committed)
    return out


# --------------------------------------------------------------------------------------
# Scene file and command line
# --------------------------------------------------------------------------------------

def load_scene(path):
    """The scene file (text format of flexdie.scene.Scene) as a scene_pb2.Scene. A participant's
    body of a type whose bindings are not imported (an unknown extension of
    flexdie.scene.Participant) is skipped; a body whose module is imported (e.g. `import
    spring_chain_pb2` before run()) is parsed, strictly. A mistyped field raises Error
    "FILE:LINE:COLUMN: ..."."""
    try:
        with open(path, encoding="utf-8") as handle:
            text = handle.read()
    except OSError as exc:
        raise Error(f"cannot read the scene file {path}: {exc.strerror}") from None
    scene = scene_pb2.Scene()
    try:
        text_format.Parse(text, scene, allow_unknown_extension=True)
    except text_format.ParseError as exc:
        where = f"{path}:{exc.GetLine()}:{exc.GetColumn()}" if exc.GetLine() else path
        message = str(exc).split(" : ", 1)[-1]
        raise Error(f"{where}: {message}") from None
    return scene


def body(scene, role, extension, source="the scene"):
    """The body of the participant `role`: its extension `extension` of
    flexdie.scene.Participant (e.g. spring_chain_pb2.spring_chain), a message of the body's own
    type; fields not set read as their defaults (value() tells them apart). An Error naming the
    role, the block to write (`[flexdie.stand_in.spring_chain] { ... }`) and `source` (the scene
    file's name) when the scene has no such participant or it has no such body."""
    found = [p for p in scene.participant if p.role == role]
    if not found:
        raise Error(f"{source}: the scene has no participant with role '{role}' "
                    f"(participant {{ role: \"{role}\" ... }})")
    if len(found) > 1:
        raise Error(f"{source}: the scene has {len(found)} participants with role '{role}'")
    participant = found[0]
    if not participant.HasExtension(extension):
        held = [f"[{f.full_name}]" for f, _ in participant.ListFields() if f.is_extension]
        raise Error(f"{source}: participant '{role}' has no body [{extension.full_name}] "
                    f"{{ ... }}; write it in the participant's block"
                    + (f" (it holds {', '.join(held)})" if held else ""))
    return participant.Extensions[extension]


def value(block, field, default):
    """block.field when set in the scene file, else default."""
    return getattr(block, field) if block.HasField(field) else default


def _seconds(text):
    try:
        seconds = float(text)
    except ValueError:
        seconds = float("nan")
    if not seconds >= 0.0 or math.isinf(seconds):
        raise argparse.ArgumentTypeError(f"takes a number of seconds >= 0, got '{text}'")
    return seconds


def parse_command_line(argv=None, program=None, description=None):
    """The standard participant command line: --connect ENDPOINT --scene FILE --role ROLE
    --run-id ID [--timeout S]. --help/-h prints the usage to stdout and exits 0 (argparse's
    SystemExit). Returns an argparse.Namespace with connect, scene_file, role, run_id (the run
    token the coupler printed or passed), timeout (0: none)."""
    parser = argparse.ArgumentParser(
        prog=program, description=description or "a flexdie participant (docs/protocol.md)",
        epilog="flexdie-coupler --launch passes --connect, --scene, --role and --run-id itself.")
    parser.add_argument("--connect", required=True, metavar="ENDPOINT",
                        help="the coupler's ZeroMQ endpoint (ipc://PATH, tcp://HOST:PORT)")
    parser.add_argument("--scene", required=True, metavar="FILE", dest="scene_file",
                        help="the scene (text format of flexdie.scene.Scene, proto/scene.proto)")
    parser.add_argument("--role", required=True, metavar="ROLE",
                        help="this participant's role, one of the scene's participant blocks")
    parser.add_argument("--run-id", required=True, metavar="ID",
                        help="the run token sent in Hello, which the coupler prints when it "
                             "starts (--launch passes it)")
    parser.add_argument("--timeout", type=_seconds, default=0.0, metavar="SECONDS",
                        help="longest wait for each message from the coupler; 0 (default): "
                             "wait as long as the coupler's connection stands")
    return parser.parse_args(argv)


def run(main, program=None, argv=None, description=None):
    """Runs a participant: parses the command line, reads the scene (the role must be one of its
    participants), makes the Client and calls main(client, options), where options has connect,
    scene_file, scene (the parsed scene_pb2.Scene; body() gives the participant's own block),
    role, run_id and timeout; the client waits
    for the Welcome up to the scene's numerics.handshake_timeout_s (default 30). Returns the exit
    status: 0 once main returns after Finish; 1 on any exception (after sending Abort with a
    reason naming the role and the increment, when the coupler was greeted), on an Abort from
    the coupler or when the coupler is lost. Errors go to stderr as
    "PROGRAM (ROLE): error at increment K: ..."."""
    program = program or sys.argv[0]
    try:
        options = parse_command_line(argv, program, description)
    except SystemExit as exit_:  # --help (0) or a usage error (2), already printed
        return exit_.code if isinstance(exit_.code, int) else 2
    client = None

    def fail(message):
        k = client.increment if client is not None else 0
        print(f"{program} ({options.role}): error at increment {k}: {message}",
              file=sys.stderr, flush=True)
        return 1

    try:
        options.scene = load_scene(options.scene_file)
        if options.role not in [p.role for p in options.scene.participant]:
            raise Error(f"{options.scene_file}: the scene has no participant with role "
                        f"'{options.role}'")
        handshake_timeout = value(options.scene.numerics, "handshake_timeout_s",
                                  DEFAULT_HANDSHAKE_TIMEOUT_S)
        client = Client(options.connect, options.role, options.run_id, options.timeout,
                        handshake_timeout or None)
        main(client, options)
        if client.aborted is not None:
            raise CouplerAborted(client.aborted.reason)
        if not client.finished:
            raise Error("the participant stopped before the coupler's Finish")
        return 0
    except (CouplerAborted, CouplerLost) as exc:
        return fail(str(exc))
    except BaseException as exc:  # the participant's own failure: tell the coupler
        if isinstance(exc, SystemExit) and exc.code in (0, None):
            raise
        if isinstance(exc, KeyboardInterrupt):
            reason = "interrupted"
        elif isinstance(exc, Error):
            reason = str(exc)
        else:
            traceback.print_exc(file=sys.stderr)
            reason = f"{type(exc).__name__}: {exc}"
        if client is not None and client.hello_sent and not client.finished and \
                client.aborted is None:
            client.abort(reason)
        return fail(reason)
    finally:
        if client is not None:
            client.close()
