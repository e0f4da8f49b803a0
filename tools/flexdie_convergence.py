#!/usr/bin/env python3
"""Convergence under refinement (`./flexdie convergence`): runs a scene at the resolution
factors k (default 0.5, 1, 2, 4) to its end, one run at a time, and tabulates, at each check
height h, the piston force, the pole thickness and the thickness profile against k, with the
observed order and the Richardson estimate from the three finest runs, the default
resolution's error against that estimate, and the cost (coupler wall time against DOFs).

Resolution factor k: k times the die's nodes and the sheet's elements, i.e. the die's node
intervals per direction times sqrt(k) (rounded) and the sheet's element count times k. Between
two factors of ratio 2 the die's spacing shrinks by sqrt(2) and the sheet's by 2, so an
observed order p "per factor 2" is 2p in the die's spacing if the die's error dominates and p
in the sheet's if the sheet's does.

  observed order  p = log2((f_k - f_2k) / (f_2k - f_4k))   (the three finest runs)
  Richardson      f_est = f_4k + (f_4k - f_2k) / (2^p - 1)   (only for 0 < p; else none)
  profile         RMS over r0 <= 45 of t(r0) - t_ref(r0) on a 0.5 mm grid, t_ref the finest
                  run's; its order from RMS(t_k - t_2k) / RMS(t_2k - t_4k), and the default's
                  RMS against the pointwise Richardson profile

Writes <output>/convergence.csv (one row per run and height) and prints the markdown tables
that docs/validation-coupled.md ("Convergence under refinement") holds. Timings are wall times
of whole three-process runs on this machine (run.json's coupler wall time), one run at a time.

  flexdie_convergence.py --scene A|B|PATH [--heights H ...] [--factors K ...]
                         [--output DIR] [--reuse] [--build DIR]
"""
import argparse
import csv
import json
import math
import os
import re
import sys

import scene_pb2
from flexdie_bench import dofs, fit_exponent, profile_at, read, run_once
from flexdie_reference import bodies, load_scene

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = {"A": ("cases/al1060_elastic_die.textproto", [19.5, 30.0]),
          "B": ("cases/ss321_polyurethane.textproto", [35.0])}
PROFILE_R0_MAX = 45.0


def refine(base, k):
    """A copy of `base` at resolution factor k, output off, reporting only what the table reads."""
    s = scene_pb2.Scene()
    s.CopyFrom(base)
    die, sheet = bodies(s)
    f = math.sqrt(k)
    die.nodes_radial = int(round((die.nodes_radial - 1) * f)) + 1
    die.nodes_axial = int(round((die.nodes_axial - 1) * f)) + 1
    sheet.elements = max(1, int(round(sheet.elements * k)))
    s.output.vtk = s.output.plots = False
    s.name = re.sub(r"[^a-z0-9_]", "_", "%s_k%g" % (base.name, k))
    return s


def run(args, scene, folder):
    """flexdie_bench's run of the scene in `folder`, with the coupler's own wall time (run.json)."""
    done = os.path.join(folder, "convergence.json")
    if args.reuse and os.path.exists(done):
        with open(done) as f:
            return json.load(f)
    result = run_once(args, scene, folder, float("inf"))
    with open(os.path.join(folder, "run.json")) as f:
        record = json.load(f)
    coupler = [p for p in record["processes"] if p["role"] == "coupler"]
    result["coupler_seconds"] = float(coupler[0]["wall_time_s"]) if coupler else result["wall_s"]
    with open(done, "w") as f:
        json.dump(result, f)
    return result


def at_height(folder, h):
    """(history row landed on h, the profile rows there, in r0 order) or None if the run did not
    reach h."""
    hit = [r for r in read(os.path.join(folder, "history.csv"))
           if abs(float(r["h"]) - h) <= 1e-6 * max(1.0, h)]
    profile = read(os.path.join(folder, "profile_h%g.csv" % h))
    if not hit or not profile:
        return None
    return hit[0], profile


def rms(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)) / len(a))


def richardson(f1, f2, f4):
    """(observed order per factor 2, estimate) from three values at k, 2k, 4k."""
    if f2 == f4 or f1 == f2 or (f1 - f2) / (f2 - f4) <= 0:
        return float("nan"), float("nan")
    p = math.log((f1 - f2) / (f2 - f4), 2)
    if p <= 0:
        return p, float("nan")
    return p, f4 + (f4 - f2) / (2 ** p - 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", default="A", help="A, B or a scene file")
    ap.add_argument("--heights", type=float, nargs="*", help="check heights (default: A 19.5 30, B 35)")
    ap.add_argument("--factors", type=float, nargs="*", default=[0.5, 1, 2, 4])
    ap.add_argument("--output", help="runs folder (default bench/convergence_<scene>)")
    ap.add_argument("--reuse", action="store_true", help="keep the runs already in the folder")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    args = ap.parse_args()
    path, heights = SCENES.get(args.scene, (args.scene, None))
    heights = args.heights or heights
    if not heights:
        sys.exit("flexdie_convergence: give --heights for a scene file of your own")
    base = load_scene(path if os.path.isabs(path) else os.path.join(ROOT, path))
    base.end.bulge_height = max(heights)
    del base.report.bulge_heights[:]
    base.report.bulge_heights.extend(heights)
    output = args.output or os.path.join(ROOT, "bench", "convergence_%s" % args.scene)
    factors = sorted(args.factors)
    grid = [0.5 * i for i in range(int(PROFILE_R0_MAX / 0.5) + 1)]

    runs = []
    for k in factors:
        scene = refine(base, k)
        folder = os.path.join(output, "k%g" % k)
        print("flexdie_convergence: k = %g (%d DOFs) in %s" % (k, dofs(scene), folder), flush=True)
        runs.append((k, scene, folder, run(args, scene, folder)))

    rows = []
    for h in heights:
        values = {}
        for k, scene, folder, result in runs:
            got = at_height(folder, h)
            if got is None:
                continue
            row, profile = got
            values[k] = {"force": float(row["piston_force"]), "pole": float(row["pole_thickness"]),
                         "profile": [profile_at(profile, r) for r in grid],
                         "increment": int(row["increment"]), "dofs": dofs(scene),
                         "seconds": result["coupler_seconds"]}
        finest = values[max(values)]["profile"] if values else None
        for k, v in sorted(values.items()):
            rows.append({"h": h, "k": k, "dofs": v["dofs"], "increment": v["increment"],
                         "seconds": v["seconds"], "piston_force": v["force"],
                         "pole_thickness": v["pole"], "profile_rms_vs_finest": rms(v["profile"], finest)})
        print_table(h, values, runs, factors)
    with open(os.path.join(output, "convergence.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["h"])
        w.writeheader()
        w.writerows(rows)
    print_cost(runs)


def print_table(h, values, runs, factors):
    print("\nh = %g\n" % h)
    print("| k | DOFs | increment at h | piston force N | pole t mm | profile RMS vs finest, % t0 |")
    print("|---|---|---|---|---|---|")
    finest = values[max(values)]["profile"] if values else None
    t0 = bodies(runs[0][1])[1].thickness
    for k in factors:
        if k not in values:
            print("| %g | | did not reach h | | | |" % k)
            continue
        v = values[k]
        print("| %g | %d | %d | %.1f | %.6f | %.3f |" % (k, v["dofs"], v["increment"], v["force"],
                                                     v["pole"], 100 * rms(v["profile"], finest) / t0))
    three = sorted(values)[-3:]
    if len(three) < 3 or three[1] != 2 * three[0] or three[2] != 2 * three[1]:
        print("\n(no Richardson estimate: the three finest runs are not k, 2k, 4k)")
        return
    k1 = three[0]
    default = values.get(1.0)
    print()
    for key, label in (("force", "piston force"), ("pole", "pole thickness")):
        p, est = richardson(*(values[k][key] for k in three))
        err = "%.2f %%" % (100 * (default[key] - est) / est) if default and est == est else "none"
        print("- %s: observed order %.2f per factor 2 (k = %g, %g, %g), Richardson estimate %s, "
              "k = 1 against it: %s" % (label, p, *three, "%.6g" % est if est == est else "none", err))
    a, b, c = (values[k]["profile"] for k in three)
    e12, e24 = rms(a, b), rms(b, c)
    p = math.log(e12 / e24, 2) if e24 > 0 and e12 > 0 else float("nan")
    if p == p and p > 0 and default:
        est = [z + (z - y) / (2 ** p - 1) for y, z in zip(b, c)]
        t0 = bodies(runs[0][1])[1].thickness
        print("- thickness profile: RMS(k%g - k%g) / RMS(k%g - k%g) gives order %.2f; k = 1 against "
              "the Richardson profile: RMS %.3f %% t0" % (k1, 2 * k1, 2 * k1, 4 * k1, p,
                                                           100 * rms(default["profile"], est) / t0))
    else:
        print("- thickness profile: RMS(k%g - k%g) = %.2e, RMS(k%g - k%g) = %.2e: not in the "
              "asymptotic range (no estimate)" % (k1, 2 * k1, e12, 2 * k1, 4 * k1, e24))


def print_cost(runs):
    slope = fit_exponent([(dofs(s), r["coupler_seconds"]) for k, s, f, r in runs if r["rc"] == 0])
    if slope is None:
        return
    print("\nCost: coupler wall time ~ DOFs^%.2f (least squares over k = %s)"
          % (slope, ", ".join("%g" % k for k, s, f, r in runs if r["rc"] == 0)))
    for k, s, f, r in runs:
        print("  k = %g: %d DOFs, %.1f s, rc %d" % (k, dofs(s), r["coupler_seconds"], r["rc"]))


if __name__ == "__main__":
    main()
