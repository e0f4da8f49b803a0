#!/usr/bin/python3
"""The coupled deformation at one reported height: the deformed sheet (mid-surface with its
thickness) over the deformed die cloud coloured by equivalent strain, with the rigid parts
(container wall, piston, and the rigid tools of the scene), from one run folder.

    /usr/bin/python3 tools/flexdie_figure.py RUN_FOLDER [--height 19.5] [--output FILE.png] [--dpi 110]

Reads profile_h<H>.csv (sheet: r0, r, z, t, ...), die_h<H>.csv (die: node, r0, z0, r, z, ...,
equivalent_strain) and, for the rigid tools, the scene text in run.json. Writes
RUN_FOLDER/figure_h<H>.png unless --output is given. Needs only python3 and matplotlib.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def column(rows, name):
    return [float(r[name]) for r in rows]


def tag(height):
    return "h%g" % height


def sheet_faces(r, z, t):
    """Bottom and top faces of the sheet: the mid-surface offset by -/+ t/2 along its normal,
    the normal of the polyline pole -> clamp turned +90 degrees (upwards on a flat sheet)."""
    n = len(r)
    bottom, top = [], []
    for i in range(n):
        a, b = max(i - 1, 0), min(i + 1, n - 1)
        dr, dz = r[b] - r[a], z[b] - z[a]
        length = math.hypot(dr, dz) or 1.0
        nr, nz = -dz / length, dr / length
        bottom.append((r[i] - 0.5 * t[i] * nr, z[i] - 0.5 * t[i] * nz))
        top.append((r[i] + 0.5 * t[i] * nr, z[i] + 0.5 * t[i] * nz))
    return bottom, top


def number(text, name):
    m = re.search(r"\b" + name + r"\s*:\s*([-+0-9.eE]+)", text)
    return float(m.group(1)) if m else None


def rigid_tools(scene_text):
    """Polylines of the scene's rigid tools (segment and arc pieces), parsed from the scene text."""
    tools = []
    for block in re.finditer(r"rigid_tool\s*\{(.*?)outward_side", scene_text, re.S):
        line = []
        for piece in re.finditer(r"(segment|arc)\s*\{([^}]*)\}", block.group(1)):
            body = piece.group(2)
            if piece.group(1) == "segment":
                line += [(number(body, "r0"), number(body, "z0")), (number(body, "r1"), number(body, "z1"))]
            else:
                cr, cz, rad = number(body, "centre_r"), number(body, "centre_z"), number(body, "radius")
                a0, a1 = number(body, "start_deg"), number(body, "end_deg")
                for k in range(25):
                    a = math.radians(a0 + (a1 - a0) * k / 24)
                    line.append((cr + rad * math.cos(a), cz + rad * math.sin(a)))
        if line:
            tools.append(line)
    return tools


def draw(folder, height, output, dpi):
    sheet = read(os.path.join(folder, "profile_%s.csv" % tag(height)))
    die = read(os.path.join(folder, "die_%s.csv" % tag(height)))
    scene_text = ""
    if os.path.exists(os.path.join(folder, "run.json")):
        with open(os.path.join(folder, "run.json")) as f:
            scene_text = json.load(f).get("scene_text", "")

    fig, ax = plt.subplots(figsize=(6.4, 5.4))
    r0, z0 = column(die, "r0"), column(die, "z0")
    radius, height0 = max(r0), max(z0)
    # Undeformed die outline, then the deformed cloud.
    ax.plot([0, radius, radius, 0], [0, 0, height0, height0], color="0.75", lw=0.8, ls="--",
            label="die, undeformed")
    sc = ax.scatter(column(die, "r"), column(die, "z"), s=7, c=column(die, "equivalent_strain"),
                    cmap="viridis", zorder=2)
    fig.colorbar(sc, ax=ax, label="die equivalent strain", shrink=0.85)

    # Rigid parts: the container wall at the die's radius, the piston under the die's bottom row.
    piston_z = sum(z for z, zz0 in zip(column(die, "z"), z0) if zz0 == 0.0) / max(1, z0.count(0.0))
    r, z, t = column(sheet, "r"), column(sheet, "z"), column(sheet, "t")
    top_z = max(z) + max(t)
    ax.plot([radius, radius], [0, top_z + 2], color="k", lw=2.5, label="container, piston")
    ax.plot([0, radius], [piston_z, piston_z], color="k", lw=2.5)
    ax.fill_between([0, radius], [piston_z - 2.5] * 2, [piston_z] * 2, color="0.55", lw=0)
    for line in rigid_tools(scene_text):
        ax.plot([p[0] for p in line], [p[1] for p in line], color="0.2", lw=2.0, label="rigid tool")

    # The sheet: its thickness as a band between the faces, the mid-surface as a line.
    bottom, top = sheet_faces(r, z, t)
    ax.add_patch(Polygon(bottom + top[::-1], closed=True, facecolor="tab:orange", edgecolor="tab:red",
                         lw=0.6, zorder=3, label="sheet (with its thickness)"))
    ax.plot(r, z, color="tab:red", lw=0.6, ls=":", zorder=4)

    ax.set_aspect("equal")
    ax.set_xlim(-1, radius + 4)
    ax.set_ylim(min(0.0, piston_z - 3), top_z + 4)
    ax.set_xlabel("r [mm]")
    ax.set_ylabel("z [mm]")
    m = re.search(r'^name:\s*"([^"]*)"', scene_text, re.M)
    name = m.group(1) if m else os.path.basename(os.path.normpath(folder))
    ax.set_title("%s at h = %g" % (name, height), fontsize=10)
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    ax.legend(unique.values(), unique.keys(), fontsize=7, loc="lower left")
    fig.subplots_adjust(left=0.1, right=0.97, bottom=0.1, top=0.94)
    fig.savefig(output, dpi=dpi)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder", help="run folder with profile_h<H>.csv and die_h<H>.csv")
    ap.add_argument("--height", type=float, default=19.5, help="reported bulge height [19.5]")
    ap.add_argument("--output", help="PNG to write [RUN_FOLDER/figure_h<H>.png]")
    ap.add_argument("--dpi", type=float, default=110)
    args = ap.parse_args()
    output = args.output or os.path.join(args.folder, "figure_%s.png" % tag(args.height))
    for kind in ("profile", "die"):
        path = os.path.join(args.folder, "%s_%s.csv" % (kind, tag(args.height)))
        if not os.path.exists(path):
            sys.stderr.write("flexdie-figure: %s is missing (is h = %g a reported height?)\n" % (path, args.height))
            return 1
    draw(args.folder, args.height, output, args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(main())
