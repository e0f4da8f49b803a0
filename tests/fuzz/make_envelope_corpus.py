#!/usr/bin/python3
"""Writes the seed corpus of the envelope fuzz harness (tests/fuzz/corpus/envelope/): one valid
message of each body type, sized for the harness's peer shape (n = 2 interface DOFs, m = 3
points) as the tests send them (tests/protocol/ChannelTest.cpp, tests/integration/
test_failures.py), so that the fuzzer starts from messages that pass every check.

Usage: PYTHONPATH=build/python /usr/bin/python3 tests/fuzz/make_envelope_corpus.py [FOLDER]
"""
import os
import sys

import coupling_pb2 as wire

from flexdie import PROTOCOL_VERSION


def geometry(g):
    g.points.extend([3.0, 0.0, 3.5, 0.0, 4.0, 0.0])
    g.g.rows, g.g.cols = 6, 2
    g.g.row_index.extend([0, 2, 2, 4])
    g.g.col_index.extend([0, 0, 1, 1])
    g.g.values.extend([1.0, 0.5, 0.5, 1.0])
    s = g.surfaces.add()
    s.name, s.outward_side, s.thickness = "end", 1, 0.5
    s.points.extend([0, 1, 2])
    g.dof_names.extend(["u1", "u2"])


def condensed(c, sparse=False):
    if sparse:
        c.s_sparse.rows = c.s_sparse.cols = 2
        c.s_sparse.row_index.extend([0, 1])
        c.s_sparse.col_index.extend([0, 1])
        c.s_sparse.values.extend([4.0, 2.0])
    else:
        c.s.rows = c.s.cols = 2
        c.s.values.extend([4.0, -1.0, -1.0, 2.0])
    c.g.extend([0.25, -0.5])
    geometry(c.geometry)
    c.symmetric = True


def begin(b):
    b.stroke_increment, b.residual_step_fraction = 0.01, 0.5


def envelopes():
    e = {}
    x = e["hello"] = wire.Envelope(sender="left")
    x.hello.role, x.hello.run_id, x.hello.software = "left", "0123456789abcdef", "seed 1.0"
    x.hello.interface_dofs = 2
    geometry(x.hello.geometry)
    x = e["welcome"] = wire.Envelope(sender="coupler")
    x.welcome.run_id, x.welcome.output_folder = "0123456789abcdef", "/tmp/out"
    x = e["begin_increment"] = wire.Envelope(sender="coupler", increment=1)
    begin(x.begin_increment)
    x = e["condensed"] = wire.Envelope(sender="left", increment=1)
    condensed(x.condensed)
    x = e["condensed_sparse"] = wire.Envelope(sender="left", increment=1)
    condensed(x.condensed, sparse=True)
    x = e["interface_increment"] = wire.Envelope(sender="coupler", increment=1)
    x.interface_increment.dx.extend([0.1, 0.2])
    x.interface_increment.point_forces.extend([1.0, 0.0, 2.0, 0.0, 3.0, 0.0])
    x = e["limits"] = wire.Envelope(sender="left", increment=1)
    limit = x.limits.limits.add()
    limit.value, limit.kind, limit.where, limit.r, limit.z = 0.5, "r2", "spring 1", 3.5, 0.0
    x.limits.quantity_increments["stroke"] = 0.01
    x = e["commit"] = wire.Envelope(sender="coupler", increment=1)
    x.commit.r_min, x.commit.controlling_limit = 0.5, "r2 (left: spring 1)"
    x.commit.output_tags.append("h1")
    x.commit.contact_forces.extend([0.0] * 6)
    begin(x.commit.next)
    x = e["committed"] = wire.Envelope(sender="left", increment=1)
    x.committed.summary["stroke"] = 0.005
    condensed(x.committed.next)
    x = e["correction"] = wire.Envelope(sender="left", increment=2)
    x.correction.residual_norm = 1e-3
    x.correction.g.extend([0.1, 0.2])
    geometry(x.correction.geometry)
    x.correction.committed.summary["h"] = 1.0
    condensed(x.correction.committed.next, sparse=True)
    x = e["correction_increment"] = wire.Envelope(sender="coupler", increment=2)
    x.correction_increment.dx.extend([0.0, 0.1])
    x.correction_increment.last = True
    begin(x.correction_increment.next)
    x = e["settle"] = wire.Envelope(sender="coupler", increment=2)
    x.settle.revert = True
    x.settle.output_tags.append("final")
    x = e["finish"] = wire.Envelope(sender="coupler", increment=3)
    x.finish.reason = "end condition reached"
    x = e["abort"] = wire.Envelope(sender="left", increment=3)
    x.abort.reason, x.abort.output_tag = "left at increment 3: diverged", "stop"
    for envelope in e.values():
        envelope.protocol_version = PROTOCOL_VERSION
    return e


def main(folder):
    os.makedirs(folder, exist_ok=True)
    for name, envelope in envelopes().items():
        with open(os.path.join(folder, name + ".bin"), "wb") as f:
            f.write(envelope.SerializeToString())
    return 0


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "corpus", "envelope")))
