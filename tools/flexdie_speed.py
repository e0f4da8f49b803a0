#!/usr/bin/env python3
"""Speed of two or more builds on the same scene, in alternated rounds, at the same answer.

  tools/flexdie_speed.py --build OLD=path/to/old/build --build NEW=build --scene S [--rounds 5]
  tools/flexdie_speed.py --build OLD=old/build,old/cases/a.textproto --build NEW=build,cases/a.textproto

A build may bring its own scene file (NAME=DIR,SCENE: a scene as that version reads it); the
others run --scene, and the reported heights are those of the first build's scene.

Each round runs every build once, in turn (OLD, NEW, OLD, NEW, ...), so that the machine's drift
from minute to minute falls on all of them alike. Per run it takes the coupler's own wall time
(run.json, processes[coupler].wall_time_s) and the whole command's (the process tree, start to
exit); per build it prints the median and range over the rounds, the median of the per-round
ratios to the first build, and the answers at the scene's reported heights (piston force and pole
thickness from history.csv) against the first build's. Writes --csv if given. The runs use the
scene as given; give it `output { vtk: false plots: false }` to time the coupling alone.
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time


def run(build, scene, folder):
    exe = os.path.join(build, "bin", "flexdie-coupler")
    start = time.monotonic()
    proc = subprocess.run([exe, "--scene", scene, "--launch", "--output", folder],
                          capture_output=True, text=True,
                          env=dict(os.environ, OMP_THREAD_LIMIT="1"))
    whole = time.monotonic() - start
    if proc.returncode != 0:
        sys.exit("flexdie_speed: %s failed on %s:\n%s" % (exe, scene, proc.stderr[-2000:]))
    with open(os.path.join(folder, "run.json")) as f:
        record = json.load(f)
    coupler = next(p for p in record["processes"] if p["role"] == "coupler")
    with open(os.path.join(folder, "history.csv")) as f:
        rows = list(csv.DictReader(f))
    return {"whole": whole, "coupler": float(coupler["wall_time_s"]), "rows": rows}


def answers(rows, heights):
    out = {}
    for h in heights:
        at = [r for r in rows if r.get("h") and abs(float(r["h"]) - h) < 1e-9]
        if at:
            out[h] = (float(at[0]["piston_force"]), float(at[0]["pole_thickness"]))
    return out


def reported_heights(scene):
    heights = []
    with open(scene) as f:
        for line in f:
            line = line.split("#")[0]
            if "bulge_heights" in line and "[" in line:
                inner = line[line.index("[") + 1:line.index("]")]
                heights += [float(v) for v in inner.split(",") if v.strip()]
    return heights


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", action="append", required=True, metavar="NAME=DIR",
                    help="a build folder to time (twice or more; the first is the reference)")
    ap.add_argument("--scene", help="the scene of every build that names none")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--csv", help="write the per-build summary here")
    args = ap.parse_args()
    builds = []
    for spec in args.build:
        name, sep, rest = spec.partition("=")
        folder, _, scene = rest.partition(",")
        scene = scene or args.scene
        if not sep or not os.path.isfile(os.path.join(folder, "bin", "flexdie-coupler")):
            sys.exit("flexdie_speed: --build %s: give NAME=DIR with DIR/bin/flexdie-coupler" % spec)
        if not scene or not os.path.isfile(scene):
            sys.exit("flexdie_speed: --build %s: no scene file (give NAME=DIR,SCENE or --scene)" % spec)
        builds.append((name, folder, scene))
    if len(builds) < 2:
        sys.exit("flexdie_speed: give at least two --build NAME=DIR")
    heights = reported_heights(builds[0][2])
    times = {name: {"whole": [], "coupler": []} for name, _, _ in builds}
    last = {}
    with tempfile.TemporaryDirectory(prefix="flexdie_speed.") as tmp:
        for k in range(args.rounds):
            for name, folder, scene in builds:
                result = run(folder, scene, os.path.join(tmp, "%s_%d" % (name, k)))
                times[name]["whole"].append(result["whole"])
                times[name]["coupler"].append(result["coupler"])
                last[name] = result
                print("round %d %-10s coupler %.2f s, whole %.2f s, %d increments" %
                      (k + 1, name, result["coupler"], result["whole"], len(result["rows"])), flush=True)
    ref = builds[0][0]
    ref_answers = answers(last[ref]["rows"], heights)
    summary = []
    print("\n| build | increments | coupler wall [s] median (range) | ratio to %s | whole command [s] median (range) | ratio | answers against %s |" % (ref, ref))
    print("|---|---|---|---|---|---|---|")
    for name, _, _ in builds:
        row = {"build": name, "increments": len(last[name]["rows"]), "rounds": args.rounds}
        cells = []
        for key in ("coupler", "whole"):
            t = times[name][key]
            ratios = [a / b for a, b in zip(t, times[ref][key])]
            row[key + "_median_s"] = statistics.median(t)
            row[key + "_min_s"], row[key + "_max_s"] = min(t), max(t)
            row[key + "_ratio_median"] = statistics.median(ratios)
            cells += ["%.2f (%.2f-%.2f)" % (statistics.median(t), min(t), max(t)),
                      "%.3f" % statistics.median(ratios)]
        mine = answers(last[name]["rows"], heights)
        diffs = []
        for h, (force, thickness) in sorted(ref_answers.items()):
            if h in mine:
                df = 100 * (mine[h][0] / force - 1)
                dt = 100 * (mine[h][1] / thickness - 1)
                row["force_%g_pct" % h], row["thickness_%g_pct" % h] = df, dt
                diffs.append("h %g: F %+.3f %%, t %+.3f %%" % (h, df, dt))
        summary.append(row)
        print("| %s | %d | %s | %s |" % (name, row["increments"], " | ".join(cells), "; ".join(diffs)))
    if args.csv:
        keys = sorted({k for r in summary for k in r})
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            w.writerows(summary)


if __name__ == "__main__":
    main()
