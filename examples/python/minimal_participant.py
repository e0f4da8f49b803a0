#!/usr/bin/python3
"""A minimal flexdie participant on the Python client: one linear spring of stiffness k
[N/mm] between a fixed anchor and one interface DOF u (along x).

Its body is a spring-chain body, `[flexdie.stand_in.spring_chain] { ... }`, of which it reads
x0 (where the spring's free end sits) and stiffness. S = [k], g = [0]: the spring is loaded
only through the interface.
One interface point (x0 + u, 0) with G = [[1], [0]], surface "end". Output tag T: the file
<output folder>/<role>_<T>.csv with the header "x,u".
Run by the coupler: PROGRAM --connect ENDPOINT --scene FILE --role ROLE --run-id ID.
"""
import sys

import spring_chain_pb2
from flexdie import participant as fp
from flexdie.participant import Kind


def main(client, options):
    block = fp.body(options.scene, options.role, spring_chain_pb2.spring_chain,
                    options.scene_file)
    k = fp.value(block, "stiffness", 100.0)
    x0 = fp.value(block, "x0", 0.0)
    u = du = 0.0

    def condensed():  # at the committed state u
        geometry = fp.geometry([(x0 + u, 0.0)], [[1.0], [0.0]], surfaces=[("end", [0])])
        return fp.condensed([[k]], [0.0], geometry, symmetric=True)

    folder = client.connect(condensed().geometry, software="minimal_participant.py 1.0")
    for request in client.requests():
        if request.kind is Kind.BEGIN_INCREMENT:
            client.reply(condensed())
        elif request.kind is Kind.INTERFACE_INCREMENT:
            du = float(request.dx[0])
            client.reply(fp.limits())  # no step limit of its own
        elif request.kind is Kind.COMMIT:
            u += request.r_min * du
            for tag in request.output_tags:
                with open(f"{folder}/{options.role}_{tag}.csv", "w") as out:
                    out.write(f"x,u\n{x0!r},{u!r}\n")
            following = condensed() if request.next is not None else None
            client.reply(fp.committed({"spring_force": k * u}, next=following))


if __name__ == "__main__":
    sys.exit(fp.run(main, "minimal_participant.py"))
