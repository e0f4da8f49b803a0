"""The minimal Python participant (examples/python/minimal_participant.py) coupled with the C++
spring chain, against the closed form of springs in series; and the same participant with a body
type of its own, as a third party writes one: a .proto file outside flexdie declaring
`[acme.spring.spring]` (extension number 50000, the private range), its bindings made by protoc
at test time, the program given by a path relative to the scene's folder. The coupler and the
C++ chain skip that body; the answer is the same closed form.

Scene examples/python/minimal_participant.textproto: the C++ chain "left" (4 linear springs,
k1 = 100 N/mm, node 0 driven by the stroke s), a tie kt = 50 N/mm, the Python spring k2 = 40 N/mm
with its far end fixed. Equilibrium: F = s / (4/k1 + 1/kt + 1/k2); the Python spring's
displacement u = F / k2; the chain's node i moves s - i F / k1.
Tolerance 1e-12 relative: the problem is linear, each of the 10 increments is one exact linear
solve (condition ~10) and the CSV files print 17 digits, so round-off is ~1e-15; 1e-12 catches
any modelling slip (a wrong sign, a lost factor, a missed increment) by many orders.
Environment (set by CTest): FLEXDIE_BIN, FLEXDIE_SOURCE, PYTHONPATH.
"""
import csv
import os
import re
import shutil
import stat
import subprocess
import sys
import tempfile
import unittest

BIN = os.environ["FLEXDIE_BIN"]
SOURCE = os.environ["FLEXDIE_SOURCE"]
EXAMPLE = os.path.join(SOURCE, "examples", "python", "minimal_participant.py")
SCENE = os.path.join(SOURCE, "examples", "python", "minimal_participant.textproto")
K1, CHAIN_SPRINGS, KT, K2 = 100.0, 4, 50.0, 40.0  # the scene's
TOLERANCE = 1e-12

# A third party's body type: its own package and extension number, flexdie's files untouched.
ACME_PROTO = """\
syntax = "proto2";
package acme.spring;
import "participant.proto";
message Spring {
  optional double x0 = 1;
  optional double stiffness = 2;
}
extend flexdie.scene.Participant {
  optional Spring spring = 50000;
}
"""

# examples/python/minimal_participant.textproto with the Python spring's own body.
ACME_SCENE = """\
name: "third_party_body"
participant {
  role: "left"
  command: ["{bin}/flexdie-spring-chain"]
  [flexdie.stand_in.spring_chain] {
    nodes: 5 x0: 0.0 spacing: 1.0 stiffness: 100.0 cubic: 0.0 interface_nodes: 1
    driven: true elongation_increment_limit: 1.0
  }
}
participant {
  role: "spring"
  command: ["bin/spring.py"]
  [acme.spring.spring] { x0: 4.0 stiffness: 40.0 }
}
tie { first: "left.end" second: "spring.end" stiffness: 50.0 }
loading { control: STROKE trial_increment: 0.1 }
end { increments: 10 }
"""


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


class MinimalParticipant(unittest.TestCase):
    def test_coupled_with_the_cpp_chain_it_gives_the_series_spring_result(self):
        out = tempfile.mkdtemp(prefix="flexdie_pyexample_")
        run = subprocess.run([os.path.join(BIN, "flexdie-coupler"), "--scene", SCENE, "--launch",
                              "--output", out], capture_output=True, text=True, timeout=120)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertEqual(len(read_csv(os.path.join(out, "history.csv"))), 10)
        chain = read_csv(os.path.join(out, "left_final.csv"))
        spring = read_csv(os.path.join(out, "spring_final.csv"))
        s = float(chain[0]["u"])  # the committed stroke
        self.assertAlmostEqual(s, 1.0, delta=1e-12)  # 10 increments of 0.1 mm
        force = s / (CHAIN_SPRINGS / K1 + 1 / KT + 1 / K2)
        u = float(spring[0]["u"])
        print(f"stroke {s!r} mm: spring u = {u!r} mm, closed form {force / K2!r} mm; "
              f"chain tip {float(chain[-1]['u'])!r} mm")
        self.assertLess(abs(u - force / K2), TOLERANCE * force / K2)
        for i, row in enumerate(chain):
            expected = s - i * force / K1
            self.assertLess(abs(float(row["u"]) - expected), TOLERANCE * s, f"node {i}")
        # The tie carries the same force: its stretch is F / kt.
        stretch = float(chain[-1]["u"]) - u
        self.assertLess(abs(stretch - force / KT), TOLERANCE * s)

    def test_a_body_type_of_its_own_needs_no_change_to_flexdie(self):
        folder = tempfile.mkdtemp(prefix="flexdie_third_party_")
        with open(os.path.join(folder, "acme_spring.proto"), "w") as f:
            f.write(ACME_PROTO)
        protoc = shutil.which("protoc")
        self.assertIsNotNone(protoc, "protoc (Debian's protobuf-compiler) builds the bindings")
        subprocess.run([protoc, "-I", os.path.join(SOURCE, "proto"), "-I", folder,
                        "--python_out=" + folder, os.path.join(folder, "acme_spring.proto")],
                       check=True, timeout=60)
        with open(EXAMPLE) as f:
            program = (f.read().replace("import spring_chain_pb2", "import acme_spring_pb2")
                       .replace("spring_chain_pb2.spring_chain", "acme_spring_pb2.spring"))
        os.makedirs(os.path.join(folder, "bin"))
        path = os.path.join(folder, "bin", "spring.py")
        with open(path, "w") as f:
            f.write(program)
        os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR)
        shutil.copy(os.path.join(folder, "acme_spring_pb2.py"), os.path.join(folder, "bin"))
        scene = os.path.join(folder, "third_party.textproto")
        with open(scene, "w") as f:
            f.write(ACME_SCENE)
        out = os.path.join(folder, "out")
        run = subprocess.run([os.path.join(BIN, "flexdie-coupler"), "--scene", scene, "--launch",
                              "--output", out], capture_output=True, text=True, timeout=120,
                             cwd=tempfile.gettempdir())
        self.assertEqual(run.returncode, 0, run.stderr)
        spring = read_csv(os.path.join(out, "spring_final.csv"))
        chain = read_csv(os.path.join(out, "left_final.csv"))
        s = float(chain[0]["u"])
        force = s / (CHAIN_SPRINGS / K1 + 1 / KT + 1 / K2)
        self.assertLess(abs(float(spring[0]["u"]) - force / K2), TOLERANCE * force / K2)
        self.assertEqual(float(spring[0]["x"]), 4.0)  # x0 of its own body

    def test_the_example_is_short_and_the_docs_show_it_verbatim(self):
        with open(EXAMPLE) as f:
            text = f.read()
        self.assertLess(len(text.splitlines()), 80)
        with open(os.path.join(SOURCE, "docs", "protocol.md")) as f:
            docs = f.read()
        section = docs[docs.index("## A participant in Python"):]
        blocks = re.findall(r"```python\n(.*?)```", section, re.S)
        self.assertIn(text, blocks, "docs/protocol.md shows examples/python/minimal_participant.py "
                                    "verbatim")

    def test_help(self):
        run = subprocess.run([sys.executable, EXAMPLE, "--help"], capture_output=True,
                             text=True, timeout=60)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("usage: minimal_participant.py", run.stdout)


if __name__ == "__main__":
    unittest.main()
