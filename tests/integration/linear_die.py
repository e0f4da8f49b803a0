#!/usr/bin/python3
"""A third-party die for the contract test: a linear elastic, small-strain die of bilinear
axisymmetric finite elements, written on the Python client (python/flexdie) from
docs/protocol.md alone. It only condenses and recovers: no residual-force correction of its
own (a linear body is in equilibrium with the interface forces it was given by construction),
no equilibrium iterations. The coupler's interface correction alone must keep its piston force
equal to the contact force (tests/integration/test_python_die.py).

Its body is its participant's `[flexdie.die.die] { }` (proto/die.proto): radius, height,
nodes_radial, nodes_axial, the small-strain moduli of `mooney_rivlin` (G = 2 (c10 + c01),
K = bulk_modulus) or `hypoelastic` (E, nu), container_wall, piston, wall_surface_depth,
strain_increment_limit. The volumetric part is
integrated at one point per element (selective reduced integration, against locking at
nu -> 0.5), the deviatoric part at 2 x 2 Gauss points; every integral is over the full ring
(2 pi r).
"""
import math
import sys

import numpy as np

import die_pb2
from flexdie import participant as fp
from flexdie.participant import Kind

GAUSS = (-1 / math.sqrt(3), 1 / math.sqrt(3))


def moduli(die):
    if die.HasField("mooney_rivlin"):
        m = die.mooney_rivlin
        return 2 * (m.c10 + m.c01), m.bulk_modulus
    e, nu = die.hypoelastic.young_modulus, die.hypoelastic.poisson_ratio
    return e / (2 * (1 + nu)), e / (3 * (1 - 2 * nu))


def b_matrix(xy, xi, eta):
    """B (4 x 8: e_r, e_z, e_theta, g_rz) of a bilinear element at (xi, eta), r there, det J."""
    s = np.array([-1, 1, 1, -1]) * 1.0
    t = np.array([-1, -1, 1, 1]) * 1.0
    n = 0.25 * (1 + s * xi) * (1 + t * eta)
    dn = 0.25 * np.array([s * (1 + t * eta), t * (1 + s * xi)])  # d/dxi, d/deta
    jac = dn @ xy
    dx = np.linalg.solve(jac, dn)  # d/dr, d/dz
    r = n @ xy[:, 0]
    b = np.zeros((4, 8))
    b[0, 0::2], b[1, 1::2], b[2, 0::2] = dx[0], dx[1], n / r
    b[3, 0::2], b[3, 1::2] = dx[1], dx[0]
    return b, r, np.linalg.det(jac)


class LinearDie:
    def __init__(self, die):
        self.nr, self.nz = die.nodes_radial, die.nodes_axial
        radius, height = die.radius, die.height
        r, z = np.meshgrid(np.linspace(0, radius, self.nr), np.linspace(0, height, self.nz))
        self.x0 = np.column_stack([r.ravel(), z.ravel()])  # node a = j nr + i
        g, k = moduli(die)
        m = np.array([1.0, 1, 1, 0])
        d_dev = g * (2 * np.diag([1.0, 1, 1, 0.5]) - 2 / 3 * np.outer(m, m))
        d_vol = k * np.outer(m, m)
        ndof = 2 * len(self.x0)
        self.K = np.zeros((ndof, ndof))
        self.elements = []
        for j in range(self.nz - 1):
            for i in range(self.nr - 1):
                a = j * self.nr + i
                nodes = [a, a + 1, a + 1 + self.nr, a + self.nr]
                dofs = np.ravel([[2 * q, 2 * q + 1] for q in nodes])
                xy = self.x0[nodes]
                ke = np.zeros((8, 8))
                for xi in GAUSS:
                    for eta in GAUSS:
                        b, rq, det = b_matrix(xy, xi, eta)
                        ke += 2 * math.pi * rq * det * b.T @ d_dev @ b
                b, rq, det = b_matrix(xy, 0.0, 0.0)
                ke += 4 * 2 * math.pi * rq * det * b.T @ d_vol @ b
                self.K[np.ix_(dofs, dofs)] += ke
                self.elements.append((dofs, b))
        top = [(self.nz - 1) * self.nr + i for i in range(self.nr)]
        wall = [j * self.nr + self.nr - 1 for j in range(self.nz - 2, -1, -1)
                if 0 < height - self.x0[j * self.nr + self.nr - 1, 1] < die.wall_surface_depth]
        self.points = top + wall
        self.surfaces = [("top", range(len(top))), ("wall", range(len(top), len(self.points)))]
        fixed = {2 * q for q in range(len(self.x0)) if self.x0[q, 0] == 0}
        if fp.value(die, "container_wall", True):
            fixed |= {2 * q for q in range(len(self.x0)) if self.x0[q, 0] == radius}
        self.piston = [2 * q + 1 for q in range(self.nr)] if fp.value(die, "piston", True) else []
        fixed |= set(self.piston)
        # Interface DOFs: the free components of the interface points, point by point.
        self.B = [2 * q + c for q in self.points for c in (0, 1) if 2 * q + c not in fixed]
        self.I = [d for d in range(ndof) if d not in fixed and d not in self.B]
        K = self.K
        kii = K[np.ix_(self.I, self.I)]
        self.X = np.linalg.solve(kii, K[np.ix_(self.I, self.B)])
        self.S = K[np.ix_(self.B, self.B)] - K[np.ix_(self.B, self.I)] @ self.X
        self.S = 0.5 * (self.S + self.S.T)
        # Per unit stroke: the piston's prescribed motion on the free DOFs.
        f = -K[:, self.piston].sum(axis=1)
        self.y = np.linalg.solve(kii, f[self.I])
        self.g_unit = f[self.B] - K[np.ix_(self.B, self.I)] @ self.y
        self.G = np.zeros((2 * len(self.points), len(self.B)))
        row = {2 * q + c: 2 * p + c for p, q in enumerate(self.points) for c in (0, 1)}
        for col, dof in enumerate(self.B):
            self.G[row[dof], col] = 1.0
        self.u = np.zeros(ndof)
        self.stroke = 0.0
        self.limit = fp.value(die, "strain_increment_limit", 0.002)
        self.contact = None  # the contact's total forces (residual norm only)

    def geometry(self):
        x = self.x0 + self.u.reshape(-1, 2)
        return fp.geometry(x[self.points], self.G, self.surfaces)

    def condensed(self, load):
        self.ds = load.stroke_increment if self.piston else 0.0
        return fp.condensed(self.S, self.g_unit * self.ds, self.geometry(), symmetric=True)

    def recover(self, dx):
        du = np.zeros_like(self.u)
        du[self.B] = dx
        du[self.I] = self.y * self.ds - self.X @ dx
        du[self.piston] = self.ds
        self.du = du
        worst, where = 0.0, 0
        for e, (dofs, b) in enumerate(self.elements):
            er, ez, et, grz = b @ du[dofs]
            principal = np.linalg.eigvalsh([[er, grz / 2], [grz / 2, ez]])
            largest = max(abs(principal).max(), abs(et))
            if largest > worst:
                worst, where = largest, e
        limit = fp.step_limit(self.limit / worst if worst > 0 else 1e30, "r2", f"element {where}")
        return fp.limits([limit], {"stroke": self.ds})

    def commit(self, r_min):
        self.u += r_min * self.du
        self.stroke += r_min * self.ds

    def summary(self):
        f_int = self.K @ self.u
        free = self.B + self.I
        f_ext = np.zeros_like(self.u)
        if self.contact is not None:
            f_ext[self.B] = self.G.T @ self.contact
        scale = max(np.linalg.norm(f_ext[free]), np.linalg.norm(f_int[free]))
        residual = np.linalg.norm((f_ext - f_int)[free]) / scale if scale > 0 else 0.0
        return {"stroke": self.stroke, "piston_force": f_int[self.piston].sum(),
                "residual_norm": residual}

    def write(self, folder, tag):
        x = self.x0 + self.u.reshape(-1, 2)
        with open(f"{folder}/die_{tag}.csv", "w") as out:
            out.write("node,r0,z0,r,z\n")
            for a, (p, q) in enumerate(zip(self.x0, x)):
                out.write(f"{a},{p[0]!r},{p[1]!r},{q[0]!r},{q[1]!r}\n")


def main(client, options):
    die = LinearDie(fp.body(options.scene, options.role, die_pb2.die, options.scene_file))
    folder = client.connect(die.geometry(), software="linear_die.py 1.0")
    for request in client.requests():
        if request.kind is Kind.BEGIN_INCREMENT:
            client.reply(die.condensed(request.load))
        elif request.kind is Kind.INTERFACE_INCREMENT:
            client.reply(die.recover(request.dx))
        elif request.kind is Kind.COMMIT:
            die.commit(request.r_min)
            die.contact = request.contact_forces
            for tag in request.output_tags:
                die.write(folder, tag)
            following = die.condensed(request.next) if request.next is not None else None
            client.reply(fp.committed(die.summary(), next=following))
        elif request.kind is Kind.ABORT and request.output_tag:
            die.write(folder, request.output_tag)


if __name__ == "__main__":
    sys.exit(fp.run(main, "linear_die.py"))
