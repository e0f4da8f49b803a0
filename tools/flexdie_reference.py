#!/usr/bin/env python3
"""Independent FEM reference of a flexdie scene with CalculiX (the role DEFORM-2D plays in
the paper): writes an equivalent ccx deck from the scene, runs it and extracts the same
history.csv and profile_h<H>.csv as flexdie writes.

  flexdie_reference.py SCENE [--output DIR] [--die-elements NR NZ] [--sheet-elements N]
                             [--through 4] [--stroke S] [--no-run]

Model (all axisymmetric, x = r, y = z, CAX8R: 8-node quadratic, reduced integration):
  die    the cylinder r in [0, R], z in [0, H]; neo-Hookean / Mooney-Rivlin with the scene's
         constants (D1 = 2/K); a hypoelastic die becomes neo-Hookean of the same small-strain
         moduli (C10 = E/(4(1+nu)), K = E/(3(1-2nu))). CalculiX's volumetric energy is
         (J - 1)^2 / D1: a scene's volumetric: SIMO_TAYLOR differs from it only at second order
         in the volumetric strain (about 1 % at the reference's strokes, so ~1e-4 of the
         pressure); the die's wall face within wall_surface_depth is a contact surface too;
  sheet  a solid of --through elements through t0 (default 4), elastic + von Mises with the
         Swift curve tabulated (*PLASTIC), finite-strain plasticity (NLGEOM);
  tools  every rigid tool of the scene as a skin of fixed elements behind its surface;
  contact surface-to-surface penalty pairs as in the scene (die top -> sheet bottom,
         sheet top -> tool), Coulomb friction with the scene's mu;
  supports container u_r = 0 at r = R; piston u_z = stroke at z = 0 (ramped); clamp u = 0 on
         the sheet's edge face; axis u_r = 0.
The piston force is the reaction on the piston nodes. CalculiX expands axisymmetric elements
into a 2-degree wedge with plane faces and reports the reactions of that wedge, so they are
multiplied by 2 pi / sin(2 deg) = 180.04 here (checked against a confined-compression closed
form by tests/tools/test_reference.py: 180 alone is 2e-4 off).
"""
import argparse
import csv
import math
import os
import re
import shutil
import subprocess
import sys
import time

from google.protobuf import text_format

import die_pb2
import scene_pb2
import sheet_pb2


def fail(msg):
    sys.stderr.write("flexdie-reference: error: %s\n" % msg)
    sys.exit(2)


def load_scene(path):
    """The scene file as a scene_pb2.Scene; a body of a type not imported here is skipped."""
    scene = scene_pb2.Scene()
    with open(path) as f:
        text_format.Parse(f.read(), scene, allow_unknown_extension=True)
    return scene


def body(scene, role, extension):
    """The body `extension` (e.g. die_pb2.die) of the participant `role`, or None."""
    for p in scene.participant:
        if p.role == role and p.HasExtension(extension):
            return p.Extensions[extension]
    return None


def bodies(scene):
    """The die and the sheet of a scene: the participants "die" with [flexdie.die.die] and
    "sheet" with [flexdie.sheet.sheet]."""
    return body(scene, "die", die_pb2.die), body(scene, "sheet", sheet_pb2.sheet)


class Mesh:
    """Nodes and CAX8R elements; structured blocks from a map (u, v) -> (r, z)."""

    def __init__(self):
        self.nodes = []  # (r, z)
        self.elements = []  # (8 node ids, 1-based)
        self.elsets = {}
        self.nsets = {}
        self.surfaces = {}  # name -> [(element, face)]

    def block(self, name, nu, nv, mapping):
        """nu x nv elements; node grid (2nu+1) x (2nv+1) without the element centres.
        Returns the grid of node ids (None at the centres) indexed [i][j]."""
        grid = [[None] * (2 * nv + 1) for _ in range(2 * nu + 1)]
        for i in range(2 * nu + 1):
            for j in range(2 * nv + 1):
                if i % 2 == 1 and j % 2 == 1:
                    continue
                self.nodes.append(mapping(i / (2.0 * nu), j / (2.0 * nv)))
                grid[i][j] = len(self.nodes)
        ids = []
        flip = None
        for a in range(nu):
            for b in range(nv):
                i, j = 2 * a, 2 * b
                corner = [grid[i][j], grid[i + 2][j], grid[i + 2][j + 2], grid[i][j + 2]]
                mid = [grid[i + 1][j], grid[i + 2][j + 1], grid[i + 1][j + 2], grid[i][j + 1]]
                if flip is None:
                    flip = self.signed_area(corner) < 0
                if flip:  # keep every element counter-clockwise in (r, z)
                    corner = [corner[0], corner[3], corner[2], corner[1]]
                    mid = [mid[3], mid[2], mid[1], mid[0]]
                self.elements.append(corner + mid)
                ids.append(len(self.elements))
        self.elsets[name] = ids
        return grid, flip

    def signed_area(self, corner):
        p = [self.nodes[n - 1] for n in corner]
        return 0.5 * sum(p[k][0] * p[(k + 1) % 4][1] - p[(k + 1) % 4][0] * p[k][1] for k in range(4))

    def edge_surface(self, name, block, nu, nv, side, flip):
        """Element faces along v = 0 ('low') or v = 1 ('high') of a block (CAX face numbers:
        S1 = nodes 1-2, S3 = 3-4; a flipped block swaps them)."""
        first = self.elsets[block][0]
        faces = []
        for a in range(nu):
            b = 0 if side == "low" else nv - 1
            e = first + a * nv + b
            face = "S1" if side == "low" else "S3"
            if flip:
                face = {"S1": "S4", "S3": "S2"}[face]
            faces.append((e, face))
        self.surfaces[name] = faces


    def outer_surface(self, name, block, nu, nv, rows, flip):
        """Element faces along u = 1 of a block in its top `rows` element rows (CAX face S2 =
        nodes 2-3; S3 in a flipped block)."""
        first = self.elsets[block][0]
        self.surfaces[name] = [(first + (nu - 1) * nv + b, "S3" if flip else "S2")
                               for b in range(nv - rows, nv)]


def tool_polyline(tool, samples_per_mm=2.0):
    pts = []
    for piece in tool.piece:
        if piece.HasField("segment"):
            s = piece.segment
            n = max(2, int(math.hypot(s.r1 - s.r0, s.z1 - s.z0) * samples_per_mm))
            seg = [(s.r0 + (s.r1 - s.r0) * k / n, s.z0 + (s.z1 - s.z0) * k / n) for k in range(n + 1)]
        else:
            a = piece.arc
            span = math.radians(a.end_deg - a.start_deg)
            n = max(8, int(abs(span) * a.radius * samples_per_mm * 4))
            seg = [(a.centre_r + a.radius * math.cos(math.radians(a.start_deg) + span * k / n),
                    a.centre_z + a.radius * math.sin(math.radians(a.start_deg) + span * k / n))
                   for k in range(n + 1)]
        if pts and math.hypot(pts[-1][0] - seg[0][0], pts[-1][1] - seg[0][1]) < 1e-9:
            seg = seg[1:]
        pts.extend(seg)
    return pts


def polyline_map(pts, outward_side, depth):
    """(u, v) -> point on the polyline at arc length u, moved by v * depth into the tool."""
    lengths = [0.0]
    for k in range(1, len(pts)):
        lengths.append(lengths[-1] + math.hypot(pts[k][0] - pts[k - 1][0], pts[k][1] - pts[k - 1][1]))
    total = lengths[-1]

    def normal_at(k):
        a, b = pts[max(k - 1, 0)], pts[min(k + 1, len(pts) - 1)]
        tr, tz = b[0] - a[0], b[1] - a[1]
        n = math.hypot(tr, tz)
        return (-tz / n * outward_side, tr / n * outward_side)

    def mapping(u, v):
        s = u * total
        k = max(1, min(len(pts) - 1, next((i for i, l in enumerate(lengths) if l >= s), len(pts) - 1)))
        w = (s - lengths[k - 1]) / max(lengths[k] - lengths[k - 1], 1e-30)
        r = pts[k - 1][0] + w * (pts[k][0] - pts[k - 1][0])
        z = pts[k - 1][1] + w * (pts[k][1] - pts[k - 1][1])
        n0, n1 = normal_at(k - 1), normal_at(k)
        nr, nz = n0[0] + w * (n1[0] - n0[0]), n0[1] + w * (n1[1] - n0[1])
        return (r - v * depth * nr, z - v * depth * nz)

    return mapping, total


def die_material(die):
    if die.HasField("mooney_rivlin"):
        m = die.mooney_rivlin
        return m.c10, m.c01, m.bulk_modulus
    e, nu = die.hypoelastic.young_modulus, die.hypoelastic.poisson_ratio
    return e / (4 * (1 + nu)), 0.0, e / (3 * (1 - 2 * nu))


def default_stroke(scene):
    """Piston stroke that displaces the dome's volume (spherical cap over the free span)
    times 1.3; the run is cut at the scene's final h afterwards."""
    die, sheet = bodies(scene)
    a = sheet.blank_radius
    for tool in scene.rigid_tool:
        a = min(a, min(p[0] for p in tool_polyline(tool)))
    h = scene.end.bulge_height or 30.0
    cap = math.pi * h * (3 * a * a + h * h) / 6.0
    return 1.3 * cap / (math.pi * die.radius ** 2)


def write_deck(scene, args, path):
    m = Mesh()
    die, sheet = bodies(scene)
    R, H = die.radius, die.height
    nr, nz = args.die_elements or (2 * (die.nodes_radial - 1), 2 * (die.nodes_axial - 1))
    die_grid, die_flip = m.block("DIE", nr, nz, lambda u, v: (R * u, H * v))
    m.edge_surface("SDIETOP", "DIE", nr, nz, "high", die_flip)
    if die.wall_surface_depth > 0:  # the wall face's elements within that depth of the top
        rows = max(1, min(nz, int(math.ceil(die.wall_surface_depth / (H / nz) - 1e-9))))
        m.outer_surface("SDIEWALL", "DIE", nr, nz, rows, die_flip)
    Rb, t0, zm = sheet.blank_radius, sheet.thickness, sheet.mid_surface_z
    ns = args.sheet_elements or 3 * sheet.elements
    nt = args.through
    sheet_grid, sheet_flip = m.block("SHEET", ns, nt,
                                     lambda u, v: (Rb * u, zm - 0.5 * t0 + t0 * v))
    m.edge_surface("SSHEETBOT", "SHEET", ns, nt, "low", sheet_flip)
    m.edge_surface("SSHEETTOP", "SHEET", ns, nt, "high", sheet_flip)
    tools = []
    for k, tool in enumerate(scene.rigid_tool):
        pts = tool_polyline(tool)
        mapping, length = polyline_map(pts, tool.outward_side or 1, 1.0)
        nu = max(4, int(length / (Rb / ns)))
        name = "TOOL%d" % (k + 1)
        grid, flip = m.block(name, nu, 1, mapping)
        m.edge_surface("S" + name, name, nu, 1, "low", flip)
        tools.append((tool.name, name, grid))

    def column(grid, i):
        return [n for n in grid[i] if n is not None]

    def row(grid, j):
        return [grid[i][j] for i in range(len(grid)) if grid[i][j] is not None]

    m.nsets["NPISTON"] = row(die_grid, 0)
    m.nsets["NWALL"] = column(die_grid, 2 * nr)
    m.nsets["NDIEAXIS"] = column(die_grid, 0)
    m.nsets["NSHEETAXIS"] = column(sheet_grid, 0)
    m.nsets["NCLAMP"] = column(sheet_grid, 2 * ns)
    m.nsets["NSHEET"] = [n for col in sheet_grid for n in col if n is not None]
    m.nsets["NTOOLS"] = [n for _, name, grid in tools for col in grid for n in col if n is not None]

    c10, c01, K = die_material(die)
    mat = sheet.material
    sw = mat.swift
    stroke = args.stroke or default_stroke(scene)
    with open(path, "w") as f:
        w = f.write
        w("** flexdie reference deck for scene '%s' (tools/flexdie_reference.py)\n" % scene.name)
        w("*NODE\n")
        for k, (r, z) in enumerate(m.nodes):
            w("%d, %.10g, %.10g\n" % (k + 1, r, z))
        for name, ids in m.elsets.items():
            w("*ELEMENT, TYPE=CAX8R, ELSET=%s\n" % name)
            for e in ids:
                w("%d, %s\n" % (e, ", ".join(str(n) for n in m.elements[e - 1])))
        for name, ids in m.nsets.items():
            if not ids:
                continue
            w("*NSET, NSET=%s\n" % name)
            for k in range(0, len(ids), 12):
                w(", ".join(str(n) for n in ids[k:k + 12]) + "\n")
        for name, faces in m.surfaces.items():
            w("*SURFACE, NAME=%s, TYPE=ELEMENT\n" % name)
            for e, face in faces:
                w("%d, %s\n" % (e, face))
        w("*MATERIAL, NAME=RUBBER\n")
        if c01 > 0:
            w("*HYPERELASTIC, MOONEY-RIVLIN\n%.10g, %.10g, %.10g\n" % (c10, c01, 2.0 / K))
        else:
            w("*HYPERELASTIC, NEO HOOKE\n%.10g, %.10g\n" % (c10, 2.0 / K))
        w("*SOLID SECTION, ELSET=DIE, MATERIAL=RUBBER\n")
        w("*MATERIAL, NAME=METAL\n*ELASTIC\n%.10g, %.10g\n*PLASTIC\n" % (mat.young_modulus, mat.poisson_ratio))
        for ep in [0.0] + [10 ** (-4 + 4.5 * k / 59.0) for k in range(60)]:
            w("%.10g, %.10g\n" % (sw.k * (sw.eps0 + ep) ** sw.n, ep))
        w("*SOLID SECTION, ELSET=SHEET, MATERIAL=METAL\n")
        if tools:
            w("*MATERIAL, NAME=TOOL\n*ELASTIC\n%.10g, 0.3\n" % (10 * mat.young_modulus))
            for _, name, _ in tools:
                w("*SOLID SECTION, ELSET=%s, MATERIAL=TOOL\n" % name)
        # Penalty slopes, pressure per overclosure [MPa/mm]: on the die 1e3 x its shear modulus
        # (A: 6.7e3, B: 1e4; 50 MPa then sinks 0.005 mm, 0.5 % t0); on a tool half the sheet's
        # E / t0 (B: 1e5; 300 MPa at the fillet sinks 0.003 mm).
        g_die = 2 * (c10 + c01)
        pairs = []
        for pair in scene.contact:
            slave_role, _, slave_surf = pair.slave.partition(".")
            if pair.master == "sheet.bottom" and pair.slave == "die.top":
                pairs.append(("SDIETOP", "SSHEETBOT", pair.friction, 1e3 * g_die))
            elif pair.master == "sheet.bottom" and pair.slave == "die.wall":
                if "SDIEWALL" not in m.surfaces:
                    fail("contact pair die.wall needs die.wall_surface_depth > 0")
                pairs.append(("SDIEWALL", "SSHEETBOT", pair.friction, 1e3 * g_die))
            elif slave_role == "sheet" and slave_surf == "top":
                tool = next((t for t in tools if t[0] == pair.master), None)
                if tool is None:
                    fail("contact pair master '%s' is not a rigid tool of the scene" % pair.master)
                pairs.append(("SSHEETTOP", "S" + tool[1], pair.friction, 0.5 * mat.young_modulus / t0))
            else:
                fail("contact pair %s -> %s has no CalculiX equivalent here" % (pair.slave, pair.master))
        for k, (slave, master, mu, slope) in enumerate(pairs):
            w("*SURFACE INTERACTION, NAME=SI%d\n" % k)
            w("*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR\n%.6g, %.6g\n" % (slope, 0.01 * slope * 1e-3))
            if mu > 0:
                w("*FRICTION\n%.6g, %.6g\n" % (mu, args.stick_slope * slope))
            w("*CONTACT PAIR, INTERACTION=SI%d, TYPE=%s\n%s, %s\n" %
              (k, "SURFACE TO SURFACE" if args.contact == "surface" else "NODE TO SURFACE", slave, master))
        w("*BOUNDARY\nNDIEAXIS, 1, 1\nNSHEETAXIS, 1, 1\n")
        if die.container_wall or not die.HasField("container_wall"):
            w("NWALL, 1, 1\n")
        if sheet.clamped_edge or not sheet.HasField("clamped_edge"):
            w("NCLAMP, 1, 2\n")
        if tools:
            w("NTOOLS, 1, 2\n")
        w("*STEP, NLGEOM, INC=100000\n*STATIC\n%.6g, 1.0, %.6g, %.6g\n" %
          (args.initial_increment, 1e-7, args.max_increment))
        w("*BOUNDARY\nNPISTON, 2, 2, %.10g\n" % stroke)
        w("*NODE PRINT, NSET=NPISTON, TOTALS=ONLY\nRF\n")
        w("*NODE PRINT, NSET=NSHEET\nU\n")
        w("*END STEP\n")
    return m, sheet_grid, stroke


# CAX elements are expanded into a 2-degree wedge with plane faces: its cross-section is
# R^2 sin(2 deg) / 2 against pi R^2 for the full ring.
WEDGE_TO_FULL = 2.0 * math.pi / math.sin(math.radians(2.0))
BLOCK = re.compile(r"^\s*(displacements|total force)\s.*for set (\S+) and time\s+(\S+)")


def parse_dat(path):
    """{time: {'U': {node: (ux, uy)}, 'RF': (fx, fy)}} for every converged increment."""
    out = {}
    cur, kind = None, None
    with open(path) as f:
        for line in f:
            mt = BLOCK.match(line)
            if mt:
                t = float(mt.group(3))
                cur = out.setdefault(t, {"U": {}, "RF": None})
                kind = "U" if mt.group(1) == "displacements" else "RF"
                continue
            parts = line.split()
            if cur is None or not parts:
                continue
            try:
                vals = [float(p) for p in parts]
            except ValueError:
                cur = None
                continue
            if kind == "U" and len(vals) >= 3:
                cur["U"][int(vals[0])] = (vals[1], vals[2])
            elif kind == "RF" and len(vals) >= 2:
                cur["RF"] = (vals[0], vals[1])
    return {t: v for t, v in sorted(out.items()) if v["RF"] is not None and v["U"]}


def sheet_state(mesh, grid, disp, t0):
    """Mid-surface columns of the sheet: (r0, r, z, t, eps_r, eps_theta, eps_t)."""
    cols = [i for i in range(len(grid)) if grid[i][0] is not None and grid[i][-1] is not None]
    mid = (len(grid[0]) - 1) // 2
    rows = []
    for i in cols:
        def pos(n):
            r0, z0 = mesh.nodes[n - 1]
            u = disp.get(n, (0.0, 0.0))
            return r0 + u[0], z0 + u[1]
        bot, top = pos(grid[i][0]), pos(grid[i][-1])
        nm = grid[i][mid] if grid[i][mid] is not None else None
        r0 = mesh.nodes[grid[i][0] - 1][0]
        mr, mz = pos(nm) if nm else (0.5 * (bot[0] + top[0]), 0.5 * (bot[1] + top[1]))
        t = math.hypot(top[0] - bot[0], top[1] - bot[1])
        rows.append([r0, mr, mz, t])
    out = []
    for k, (r0, r, z, t) in enumerate(rows):
        a, b = max(k - 1, 0), min(k + 1, len(rows) - 1)
        ds = math.hypot(rows[b][1] - rows[a][1], rows[b][2] - rows[a][2])
        ds0 = rows[b][0] - rows[a][0]
        eps_r = math.log(ds / ds0)
        eps_th = math.log(r / r0) if r0 > 1e-12 else eps_r
        out.append([r0, r, z, t, eps_r, eps_th, math.log(t / t0)])
    return out


def extract(scene, mesh, grid, results):
    sheet = bodies(scene)[1]
    t0 = sheet.thickness
    z_mid0 = sheet.mid_surface_z
    history = []
    states = []
    for time_, res in results.items():
        st = sheet_state(mesh, grid, res["U"], t0)
        h = st[0][2] - z_mid0
        history.append((time_, h, WEDGE_TO_FULL * res["RF"][1], st[0][3]))
        states.append(st)
    return history, states


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("--output", help="folder (default out/<scene>/reference)")
    ap.add_argument("--die-elements", type=int, nargs=2, metavar=("NR", "NZ"))
    ap.add_argument("--sheet-elements", type=int)
    ap.add_argument("--through", type=int, default=4, help="sheet elements through t0 (>= 4)")
    ap.add_argument("--stroke", type=float, help="final piston stroke (default: dome volume x 1.3)")
    ap.add_argument("--initial-increment", type=float, default=0.002)
    ap.add_argument("--max-increment", type=float, default=0.01)
    ap.add_argument("--contact", choices=["surface", "node"], default="surface",
                    help="CalculiX contact: surface-to-surface (default) or node-to-surface penalty")
    ap.add_argument("--stick-slope", type=float, default=0.005,
                    help="CalculiX stick slope (shear stress per slip) as a fraction of the normal slope [0.005]")
    ap.add_argument("--heights", type=float, nargs="*", default=[],
                    help="profiles at these h too (besides the scene's reported heights)")
    ap.add_argument("--no-run", action="store_true", help="write the deck only")
    ap.add_argument("--extract-only", action="store_true",
                    help="do not run CalculiX: extract from the folder's ref.dat of an earlier run")
    ap.add_argument("--ccx", default=shutil.which("ccx") or "ccx")
    args = ap.parse_args()
    if args.through < 4:
        fail("--through must be >= 4 (at least 4 elements through the thickness)")
    try:
        scene = load_scene(args.scene)
    except (OSError, text_format.ParseError) as e:
        fail("%s: %s" % (args.scene, e))
    if None in bodies(scene):
        fail("%s: a reference needs a scene with a sheet and a die (participants \"sheet\" with "
             "[flexdie.sheet.sheet] and \"die\" with [flexdie.die.die])" % args.scene)
    outdir = args.output or os.path.join("out", scene.name, "reference")
    os.makedirs(outdir, exist_ok=True)
    deck = os.path.join(outdir, "ref.inp")
    mesh, grid, stroke = write_deck(scene, args, deck)
    print("flexdie-reference: deck %s (%d nodes, %d elements, stroke %.4g)" %
          (deck, len(mesh.nodes), len(mesh.elements), stroke))
    if args.no_run:
        return 0
    if args.extract_only:
        rc, wall = earlier_run(outdir)
    else:
        rc, wall = run_ccx(args, outdir)
    results = parse_dat(os.path.join(outdir, "ref.dat"))
    if not results:
        fail("CalculiX produced no converged increment (rc %d, see %s/ccx.log)" % (rc, outdir))
    history, states = extract(scene, mesh, grid, results)
    heights = sorted(set(list(scene.report.bulge_heights) + args.heights))
    write_outputs(scene, history, states, stroke, outdir, rc, wall, heights)
    return 0


def run_ccx(args, outdir):
    started = time.time()
    with open(os.path.join(outdir, "ccx.log"), "w") as log:
        rc = subprocess.call([args.ccx, "-i", "ref"], cwd=outdir, stdout=log, stderr=subprocess.STDOUT,
                             env=dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "2")))
    wall = time.time() - started
    with open(os.path.join(outdir, "ccx.run"), "w") as f:
        f.write("%d %.3f\n" % (rc, wall))
    return rc, wall


def earlier_run(outdir):
    """(rc, wall) of the earlier run in outdir (ccx.run; from reference.txt or the log if older)."""
    try:
        rc, wall = open(os.path.join(outdir, "ccx.run")).read().split()
        return int(rc), float(wall)
    except (OSError, ValueError):
        log = open(os.path.join(outdir, "ccx.log")).read() if os.path.exists(os.path.join(outdir, "ccx.log")) else ""
        m = re.search(r"^rc (\d+)", log, re.M)
        return (int(m.group(1)) if m else (0 if "Job finished" in log else 1)), float("nan")


def write_outputs(scene, history, states, stroke, outdir, rc, wall, heights):
    target = scene.end.bulge_height or float("inf")
    with open(os.path.join(outdir, "history.csv"), "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(["increment", "stroke", "h", "piston_force", "pole_thickness"])
        for k, (tm, h, force, t) in enumerate(history):
            wr.writerow([k + 1, "%.10g" % (tm * stroke), "%.10g" % h, "%.10g" % force, "%.10g" % t])
            if h >= target:
                break
    written = []
    for H in heights:
        k = next((k for k in range(1, len(history)) if history[k - 1][1] < H <= history[k][1]), None)
        if k is None:
            continue
        w = (H - history[k - 1][1]) / (history[k][1] - history[k - 1][1])
        name = os.path.join(outdir, "profile_h%g.csv" % H)
        with open(name, "w", newline="") as f:
            wr = csv.writer(f)
            wr.writerow(["r0", "r", "z", "t", "eps_r", "eps_theta", "eps_t"])
            for a, b in zip(states[k - 1], states[k]):
                wr.writerow(["%.10g" % (x + w * (y - x)) for x, y in zip(a, b)])
        written.append(H)
    last = history[-1]
    if last[1] >= target:
        status = "reached h = %g" % target
    elif rc == 0 and abs(last[0] - 1.0) < 1e-9:
        status = "completed the stroke %.4g at h = %.4g" % (stroke, last[1])
    else:
        status = "stopped at h = %.4g, stroke %.4g (ccx rc %d: %s)" % (last[1], last[0] * stroke, rc,
                                                                     ccx_reason(outdir))
    with open(os.path.join(outdir, "reference.txt"), "w") as f:
        f.write("status: %s\nincrements: %d\nwall_s: %.1f\nprofiles: %s\ncommand: %s\n" %
                (status, len(history), wall, " ".join("%g" % H for H in written), reference_command()))
    print("flexdie-reference: %s; %d increments, %.1f s; profiles at %s" %
          (status, len(history), wall, written))


def arguments_without(argv, options, flags=()):
    """argv without each of `options` and the value after it, and without `flags`: the part of
    a command line that says what was computed, not where it went (also used by the bench)."""
    out, skip = [], False
    for a in argv:
        if skip:
            skip = False
        elif a in options:
            skip = True
        elif a not in flags:
            out.append(a)
    return out


def reference_command():
    """The command that made this reference, without --output / --extract-only."""
    return "./flexdie reference " + " ".join(arguments_without(sys.argv[1:], ("--output",),
                                                                 ("--extract-only",)))


def ccx_reason(outdir):
    try:
        with open(os.path.join(outdir, "ccx.log")) as f:
            lines = [l.strip() for l in f if "*ERROR" in l or "*WARNING" in l and "increment" in l]
        return lines[-1] if lines else "ended"
    except OSError:
        return "no log"


if __name__ == "__main__":
    sys.exit(main())
