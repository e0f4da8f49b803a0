"""flexdie: Python side of the flexdie co-simulation.

`flexdie.participant` is the participant client of the wire protocol (docs/protocol.md, "A
participant in Python"). It needs the generated bindings `coupling_pb2`, `scene_pb2` and
`participant_pb2` (and a participant its body's, e.g. `spring_chain_pb2`), which the build writes
next to this package in `<build>/python` (set PYTHONPATH=<build>/python).
"""

PROTOCOL_VERSION = 7  # the wire protocol spoken; equal to kProtocolVersion of protocol/Version.hpp
