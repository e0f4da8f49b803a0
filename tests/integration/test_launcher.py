"""The launcher and the distributed mode (foundation issue, items 2 and 4).

- `./flexdie run SCENE` (set-up skipped: CTest has just built everything) runs the demo as
  three processes, shows the progress line and writes out/<scene>/.
- The coupler without --launch waits for participants started by hand over tcp://, as on
  other hosts; the result is the same as the launched ipc:// run, to the last digit.
- `./flexdie fuzz` refuses a SECONDS or a --runs N that is not a whole number before it builds.
"""
import csv
import json
import os
import re
import socket
import subprocess
import sys
import tempfile
import unittest

BIN = os.environ["FLEXDIE_BIN"]
SOURCE = os.environ["FLEXDIE_SOURCE"]
BUILD = os.environ["FLEXDIE_BUILD"]
DEMO = os.path.join(SOURCE, "cases", "spring_chains.textproto")


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


class FlexdieRun(unittest.TestCase):
    def test_run_writes_history_run_json_and_shows_progress(self):
        out = tempfile.mkdtemp(prefix="flexdie_run_")
        env = dict(os.environ, FLEXDIE_SKIP_SETUP="1", FLEXDIE_BUILD_DIR=BUILD)
        run = subprocess.run([os.path.join(SOURCE, "flexdie"), "run", DEMO, "--output", out],
                             capture_output=True, text=True, timeout=120, env=env)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("[spring_chains] increment 50", run.stderr)
        history = read_csv(os.path.join(out, "history.csv"))
        self.assertEqual(len(history), 50)
        self.assertEqual(list(history[0].keys()),
                         ["increment", "stroke", "pressure", "h", "piston_force",
                          "pole_thickness", "r_min", "limit", "residual_norm",
                          "residual_norm.left", "residual_norm.right", "contact_force_z",
                          "contact.max_penetration", "contact.active", "contact.chatter",
                          "sheet_volume_change", "die_volume_change", "die_mean_pressure",
                          "die_min_jacobian", "seconds.increment", "seconds.left",
                          "seconds.right", "contact.slipping", "contact.resolves",
                          "interface.unknowns", "interface.condition", "bytes.increment",
                          "seconds.interface_solve", "seconds.coupler_waiting",
                          "residual_norm.committed", "equilibrium.corrections",
                          "equilibrium.reverted", "equilibrium.diverged",
                          "seconds.equilibrium", "die_indefinite_tangent",
                          "interface_mismatch.left", "interface_mismatch.right"])
        self.assertEqual(history[0]["h"], "")  # the stand-in has no bulge height
        record = json.load(open(os.path.join(out, "run.json")))
        self.assertTrue(record["completed"])
        self.assertEqual(int(record["increments"]), 50)
        roles = {p["role"] for p in record["processes"]}
        self.assertEqual(roles, {"coupler", "left", "right"})
        coupler = next(p for p in record["processes"] if p["role"] == "coupler")
        self.assertIn("interface_solve", coupler["phases_s"])
        self.assertIn("spring_chains", record["scene_text"])

    def test_unknown_scene_is_explained(self):
        env = dict(os.environ, FLEXDIE_SKIP_SETUP="1", FLEXDIE_BUILD_DIR=BUILD)
        run = subprocess.run([os.path.join(SOURCE, "flexdie"), "run", "no/such.textproto"],
                             capture_output=True, text=True, timeout=30, env=env)
        self.assertEqual(run.returncode, 2)
        self.assertIn("no scene file 'no/such.textproto'", run.stderr)

    def test_fuzz_refuses_what_is_not_a_whole_number_before_building(self):
        env = dict(os.environ, FLEXDIE_SKIP_SETUP="1", FLEXDIE_FUZZ_BUILD_DIR="/nonexistent")
        for args in (["1e7"], ["--runs", "1e7"], ["--runs"], ["--runs", "0"], ["60", "70"]):
            run = subprocess.run([os.path.join(SOURCE, "flexdie"), "fuzz", *args],
                                 capture_output=True, text=True, timeout=30, env=env)
            self.assertEqual(run.returncode, 2, args)
            self.assertIn("usage: ./flexdie fuzz [SECONDS] [--runs N]", run.stderr, args)


class DistributedMode(unittest.TestCase):
    def test_participants_started_by_hand_over_tcp_give_the_launched_result(self):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        endpoint = f"tcp://127.0.0.1:{port}"
        out = tempfile.mkdtemp(prefix="flexdie_tcp_")
        coupler = subprocess.Popen([os.path.join(BIN, "flexdie-coupler"), "--scene", DEMO,
                                    "--endpoint", endpoint, "--output", out],
                                   stderr=subprocess.PIPE, text=True)
        announcement = coupler.stderr.readline()  # the endpoint and the run id to start with
        run_id = re.search(r"--run-id (\S+)", announcement).group(1)
        self.assertRegex(run_id, r"^[0-9a-f]{32}$", "128 random bits in hexadecimal")
        self.assertIn("--connect " + endpoint, announcement)
        left = subprocess.Popen([os.path.join(BIN, "flexdie-spring-chain"), "--connect", endpoint,
                                 "--scene", DEMO, "--role", "left", "--run-id", run_id])
        right = subprocess.Popen([sys.executable,
                                  os.path.join(SOURCE, "tests", "fixtures", "spring_chain.py"),
                                  "--connect", endpoint, "--scene", DEMO, "--role", "right",
                                  "--run-id", run_id])
        _, err = coupler.communicate(timeout=120)
        self.assertEqual(coupler.returncode, 0, err)
        self.assertEqual(left.wait(timeout=30), 0)
        self.assertEqual(right.wait(timeout=30), 0)

        launched = tempfile.mkdtemp(prefix="flexdie_ipc_")
        subprocess.run([os.path.join(BIN, "flexdie-coupler"), "--scene", DEMO, "--launch",
                        "--output", launched], check=True, timeout=120)
        for role in ("left", "right"):
            a = read_csv(os.path.join(out, f"{role}_final.csv"))
            b = read_csv(os.path.join(launched, f"{role}_final.csv"))
            self.assertEqual([r["u"] for r in a], [r["u"] for r in b], role)


if __name__ == "__main__":
    unittest.main()
