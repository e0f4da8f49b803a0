"""The minimal Python participant (examples/python/minimal_participant.py) coupled with the C++
spring chain, against the closed form of springs in series.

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
import subprocess
import tempfile
import unittest

BIN = os.environ["FLEXDIE_BIN"]
SOURCE = os.environ["FLEXDIE_SOURCE"]
EXAMPLE = os.path.join(SOURCE, "examples", "python", "minimal_participant.py")
SCENE = os.path.join(SOURCE, "examples", "python", "minimal_participant.textproto")
K1, CHAIN_SPRINGS, KT, K2 = 100.0, 4, 50.0, 40.0  # the scene's
TOLERANCE = 1e-12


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
        run = subprocess.run(["/usr/bin/python3", EXAMPLE, "--help"], capture_output=True,
                             text=True, timeout=60)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("usage: minimal_participant.py", run.stdout)


if __name__ == "__main__":
    unittest.main()
