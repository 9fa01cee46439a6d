"""The plate with rigid bodies attached through joints (Yoo et al. 2004, section 3).

Coordinates q = (plate unknowns, then per body its centre of mass r_j and orientation:
Euler parameters p, the default, or the paper's Cardan angles α); constraints: each
joint's rows (closure f1, orientation f2 of eq. 27, or a revolute pair) and each Euler
body's pᵀp = 1. Body terms and joint Jacobians come from the generated multibody kernels;
the joint's second-derivative term Σ λ_k ∂²Φ_k/∂x² of the Newton matrix is a central
difference of that exact Jacobian (15 or 16 variables per joint).
"""
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sps

from ancf.element import shape_functions
from ancf.generated import multibody_kernels as mk
from ancf.model import Residual

# Rows of the generated joint kernel each joint uses: plate-frame closure 0-2, orientation
# 3-5, revolute pair 6-7, body-frame closure 8-10.
JOINT_ROWS = {"fixed": (0, 1, 2, 3, 4, 5), "spherical": (8, 9, 10), "revolute": (8, 9, 10, 6, 7)}


@dataclass(frozen=True)
class Orientation:
    """A body orientation parametrisation: its coordinate count, value at the start
    (aligned with the plate), the norm constraint it needs, and its generated kernels."""
    n: int
    start: tuple
    normalised: bool
    inertia: object
    frame: object
    joint_many: object


ORIENTATIONS = {
    "euler-parameters": Orientation(4, (1.0, 0.0, 0.0, 0.0), True, mk.body_inertia, mk.body_frame, mk.joint_many),
    "cardan": Orientation(3, (0.0, 0.0, 0.0), False, mk.body_inertia_cardan, mk.body_frame_cardan,
                          mk.joint_many_cardan),
}


@dataclass
class RigidBody:
    mass: float
    inertia: tuple            # principal moments about the centre of mass (body frame)
    position: tuple           # initial centre of mass
    attach: tuple             # (p1, p2) on the plate
    joint: str = "fixed"
    offset: tuple = (0.0, 0.0, 0.0)   # r_ij: centre of mass from the attachment point (plate
                                      # frame = body frame at the start)
    axis: tuple = (0.0, 1.0, 0.0)     # revolute axis, plate frame
    orientation: str = "euler-parameters"   # or "cardan" (singular at α2 = ±90°)
    size: tuple = None                # (lx, ly, lz) of a box about the centre of mass, for output only


def _perpendicular_pair(axis):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    trial = np.eye(3)[np.argmin(np.abs(a))]
    c1 = np.cross(a, trial)
    c1 /= np.linalg.norm(c1)
    return c1, np.cross(a, c1)


class Mechanism:
    """A PlateModel plus rigid bodies, each attached to the plate by one joint."""

    def __init__(self, plate, bodies):
        self.plate, self.bodies = plate, list(bodies)
        self.np = plate.n
        for b in self.bodies:
            if b.orientation not in ORIENTATIONS:
                raise ValueError(f"orientation {b.orientation!r}: expected one of {', '.join(ORIENTATIONS)}")
        self._kind = [ORIENTATIONS[b.orientation] for b in self.bodies]
        sizes = [3 + o.n for o in self._kind]
        self._start = self.np + np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(int) if sizes else []
        self.n = plate.n + sum(sizes)
        self.symmetric = False
        self.length = plate.length
        mesh = plate.mesh
        self._joints = []
        row = 0
        for k, b in enumerate(self.bodies):
            if b.joint not in JOINT_ROWS:
                raise ValueError(f"joint {b.joint!r}: expected one of {', '.join(JOINT_ROWS)}")
            e, l1, l2 = mesh.locate(*b.attach)
            B = np.vstack([np.kron(shape_functions(l1, l2, mesh.da, mesh.db, o), np.eye(3))
                           for o in ((0, 0), (1, 0), (0, 1))])                        # (9, 48)
            c1, c2 = _perpendicular_pair(b.axis)
            c = np.concatenate([b.offset, c1, c2, np.asarray(b.axis, float) / np.linalg.norm(b.axis)])
            rows = np.array(JOINT_ROWS[b.joint])
            j = {"body": k, "element": e, "dofs": mesh.dofs[e], "red": plate.reduced[mesh.dofs[e]],
                 "B": B, "c": c, "rows": rows, "at": row + np.arange(len(rows))}
            cols, j["T"] = self._joint_columns(j)
            j["keep"] = np.flatnonzero(cols >= 0)
            j["cols"] = cols[j["keep"]]
            self._joints.append(j)
            row += len(rows)
        self._normalised = [k for k, o in enumerate(self._kind) if o.normalised]
        self._norm_rows = row + np.arange(len(self._normalised))
        self.m = row + len(self._normalised)
        self._patterns()

    def _patterns(self):
        """Row and column indices of Φ_q, of the constraint Hessian and of the body blocks,
        fixed for the run: each Newton iterate only fills values."""
        Ji, Jj, Hi, Hj = [], [], [], []
        for j in self._joints:
            Ji.append(np.repeat(j["at"], len(j["cols"])))
            Jj.append(np.tile(j["cols"], len(j["at"])))
            Hi.append(np.repeat(j["cols"], len(j["cols"])))
            Hj.append(np.tile(j["cols"], len(j["cols"])))
        for row, k in zip(self._norm_rows, self._normalised):
            pidx = np.arange(self.body_slice(k)[1].start, self.body_slice(k)[1].stop)
            Ji.append(np.repeat(row, 4))
            Jj.append(pidx)
            Hi.append(pidx)
            Hj.append(pidx)
        Ai, Aj = [], []
        for k, o in enumerate(self._kind):
            rs, ps = self.body_slice(k)
            pidx = np.arange(ps.start, ps.stop)
            Ai += [np.arange(rs.start, rs.stop), np.repeat(pidx, o.n)]
            Aj += [np.arange(rs.start, rs.stop), np.tile(pidx, o.n)]
        cat = lambda parts: np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)  # noqa: E731
        self._J_pattern = (cat(Ji), cat(Jj))
        self._H_pattern = (cat(Hi + Ai), cat(Hj + Aj))

    @classmethod
    def from_case(cls, case, plate=None):
        from ancf.model import PlateModel
        plate = plate or PlateModel.from_case(case)
        bodies = []
        for b in case.bodies:
            base = plate.point_matrix([b.attach]) @ plate.x0
            bodies.append(RigidBody(b.mass, tuple(b.inertia), tuple(base + np.asarray(b.com_offset)),
                                    tuple(b.attach), b.joint, tuple(b.com_offset), tuple(b.axis or (0, 1, 0)),
                                    b.orientation, b.size))
        return cls(plate, bodies)

    # ------------------------------------------------------------------ coordinates
    def body_slice(self, k):
        """(centre of mass, orientation) slices of body k in q."""
        s = int(self._start[k])
        return slice(s, s + 3), slice(s + 3, s + 3 + self._kind[k].n)

    def q0(self):
        q = [self.plate.u0()]
        for b, o in zip(self.bodies, self._kind):
            q += [np.asarray(b.position, float), np.array(o.start)]
        return np.concatenate(q)

    def full(self, q):
        return self.plate.full(q[:self.np])

    def body_positions(self, q):
        return np.array([q[self.body_slice(k)[0]] for k in range(len(self.bodies))])

    def body_rotations(self, q):
        """A_j (nb, 3, 3) of each body: its columns are the body axes in the global frame."""
        A = np.empty((len(self.bodies), 3, 3))
        for k, (b, o) in enumerate(zip(self.bodies, self._kind)):
            ps = self.body_slice(k)[1]
            o.frame(q[ps].copy(), np.zeros(o.n), np.asarray(b.inertia, float), A[k])
        return A

    # ------------------------------------------------------------------ the equations
    def _joint_x(self, j, q):
        x_el = self.plate.full(q[:self.np])[j["dofs"]]
        r, p = self.body_slice(j["body"])
        return np.concatenate([j["B"] @ x_el, q[r], q[p]])

    def _joint_jacobians(self, j, X):
        """Joint rows and Jacobians at the rows of X (k × nx), in one kernel call."""
        nx = X.shape[1]
        phi, Jx = np.empty((len(X), mk.JOINT_ROWS)), np.empty((len(X), mk.JOINT_ROWS, nx))
        self._kind[j["body"]].joint_many(X, j["c"], phi, Jx)
        return phi[:, j["rows"]], Jx[:, j["rows"]]

    def _joint_columns(self, j):
        """Columns of q that x depends on (−1: a coordinate fixed by a boundary condition),
        and the linear map T from (element coordinates, body coordinates) to x."""
        r, p = self.body_slice(j["body"])
        nb = p.stop - r.start
        cols = np.concatenate([j["red"], np.arange(r.start, p.stop)])
        T = np.zeros((9 + nb, 48 + nb))
        T[:9, :48] = j["B"]
        T[9:, 48:] = np.eye(nb)
        return cols, T

    def constraints(self, q, lam=None, hessian=False):
        """Φ(q), Φ_q (sparse) and, with hessian, the values of Σ λ_k ∂²Φ_k/∂q² on its pattern."""
        phi = np.empty(self.m)
        Jv, Hv = [], []
        for j in self._joints:
            x = self._joint_x(j, q)
            nx = len(x)
            if hessian:
                # Σ λ_k ∂²Φ_k/∂x² by central differences of the exact Jacobian, in one call.
                h = 1e-7 * max(1.0, float(np.abs(x).max()))
                f, Jall = self._joint_jacobians(j, x + np.vstack([np.zeros(nx), h * np.eye(nx), -h * np.eye(nx)]))
            else:
                f, Jall = self._joint_jacobians(j, x[None])
            phi[j["at"]] = f[0]
            Jv.append((Jall[0] @ j["T"])[:, j["keep"]].ravel())
            if hessian:
                dJ = Jall[1:nx + 1] - Jall[nx + 1:]                         # (k, row, a)
                Hx = np.einsum("kra,r->ak", dJ, lam[j["at"]]) / (2 * h)
                Hq = j["T"].T @ (0.5 * (Hx + Hx.T)) @ j["T"]
                Hv.append(Hq[np.ix_(j["keep"], j["keep"])].ravel())
        for row, k in zip(self._norm_rows, self._normalised):
            p = q[self.body_slice(k)[1]]
            phi[row] = p @ p - 1.0
            Jv.append(2 * p)
            if hessian:
                Hv.append(np.full(4, 2 * lam[row]))
        J = sps.csr_matrix((np.concatenate(Jv), self._J_pattern), shape=(self.m, self.n))
        return phi, J, (np.concatenate(Hv) if hessian else None)

    def _bodies(self, q, v, acc, bp, gp, tangent, load=1.0):
        """Body residual rows (Newton–Euler) and their Newton block values."""
        r = np.zeros(self.n)
        values = []
        g = load * self.plate.gravity
        for k, (b, o) in enumerate(zip(self.bodies, self._kind)):
            rs, ps = self.body_slice(k)
            r[rs] = b.mass * (acc[rs] - g)
            F, Fq, Fv, Fa = np.empty(o.n), np.empty((o.n, o.n)), np.empty((o.n, o.n)), np.empty((o.n, o.n))
            o.inertia(q[ps].copy(), v[ps].copy(), acc[ps].copy(), np.asarray(b.inertia, float), F, Fq, Fv, Fa)
            r[ps] = F
            if tangent:
                values += [np.full(3, bp * b.mass), (Fq + gp * Fv + bp * Fa).ravel()]
        return r, (np.concatenate(values) if values else np.zeros(0))

    def residual(self, q, v, acc, lam, bp, gp, tangent=True, load=1.0):
        plate = self.plate.residual(q[:self.np], v[:self.np], acc[:self.np], None, bp, gp, tangent, load)
        r, body_values = self._bodies(q, v, acc, bp, gp, tangent, load)
        phi, J, H = self.constraints(q, lam, hessian=tangent)
        r[:self.np] += plate.r
        r += J.T @ lam
        A = None
        if tangent:
            P = plate.A.tocsr()
            indptr = np.concatenate([P.indptr, np.full(self.n - self.np, P.indptr[-1])])
            A = (sps.csr_matrix((P.data, P.indices, indptr), shape=(self.n, self.n))
                 + sps.csr_matrix((np.concatenate([H, body_values]), self._H_pattern), shape=(self.n, self.n)))
        weights = [load * b.mass * np.linalg.norm(self.plate.gravity) for b in self.bodies]
        return Residual(r, phi, A, J, max(plate.scale, *weights, 1e-300), plate.power,
                        max(plate.external, *weights))

    def increment_weights(self):
        """The plate's (PlateModel.increment_weights); a body's centre of mass 1, its
        orientation coordinates the plate's size (an angle times a length)."""
        w = np.full(self.n, self.length)
        w[:self.np] = self.plate.increment_weights()
        for k in range(len(self.bodies)):
            w[self.body_slice(k)[0]] = 1.0
        return w

    def position_coordinates(self):
        """Indices in q of the plate's nodal positions and the bodies' centres of mass."""
        return np.concatenate([self.plate.position_coordinates()]
                              + [np.arange(self.body_slice(k)[0].start, self.body_slice(k)[0].stop)
                                 for k in range(len(self.bodies))])

    def step_layout(self, storage=None, threads=None):
        """The plate's layout for the compiled step, with the bodies and joints as its border."""
        L = self.plate.step_layout(storage, threads)
        L["increment_weights"] = self.increment_weights()
        kinds = list(ORIENTATIONS)
        rows = [(j["element"], j["body"]) for j in self._joints for _ in j["rows"]]
        rows += [(-1, k) for k in self._normalised]
        ints = lambda x: np.ascontiguousarray(x, dtype=np.int64).reshape(-1)  # noqa: E731
        L.update(
            nb=self.n - self.np, m=self.m, gravity=tuple(self.plate.gravity),
            kernels=[(mk.BODY_INERTIA, mk.JOINT), (mk.BODY_INERTIA_CARDAN, mk.JOINT_CARDAN)],
            bstart=ints(self._start), bsize=ints([3 + o.n for o in self._kind]),
            bkind=ints([kinds.index(b.orientation) for b in self.bodies]),
            bmass=np.array([b.mass for b in self.bodies], float),
            binertia=np.array([b.inertia for b in self.bodies], float).reshape(-1, 3),
            bnormalised=ints(self._normalised), norm_row=ints(self._norm_rows),
            jel=ints([j["element"] for j in self._joints]), jbody=ints([j["body"] for j in self._joints]),
            jat=ints([j["at"][0] for j in self._joints]), jnrows=ints([len(j["rows"]) for j in self._joints]),
            jrows=np.array([np.pad(j["rows"], (0, 6 - len(j["rows"]))) for j in self._joints],
                           dtype=np.int64).reshape(-1, 6),
            jB=np.array([j["B"] for j in self._joints], float).reshape(-1, 9, 48),
            jc=np.array([j["c"] for j in self._joints], float).reshape(-1, 12),
            rel=ints([r[0] for r in rows]), rbody=ints([r[1] for r in rows]))
        return L

    def damping_power(self, v):
        return self.plate.damping_power(v[:self.np])

    def mass_matrix(self, q, v=None):
        """∂(M q̈)/∂q̈ at (q, v): the plate's constant mass and each body's m I3 and rotational
        mass (for Euler parameters 4 Gᵀ J G, singular along p, which pᵀp = 1 takes care of)."""
        v = np.zeros(self.n) if v is None else v
        blocks = [self.plate.M]
        for k, (b, o) in enumerate(zip(self.bodies, self._kind)):
            _, ps = self.body_slice(k)
            F, Fq, Fv, Fa = np.empty(o.n), np.empty((o.n, o.n)), np.empty((o.n, o.n)), np.empty((o.n, o.n))
            o.inertia(q[ps].copy(), v[ps].copy(), np.zeros(o.n), np.asarray(b.inertia, float), F, Fq, Fv, Fa)
            blocks += [sps.identity(3) * b.mass, sps.csr_matrix(Fa)]
        return sps.block_diag(blocks, format="csr")

    def initial_acceleration(self, q, v):
        """q̈ and λ from [M Φ_qᵀ; Φ_q 0] [q̈; λ] = [−f(q, v); −(Φ_q q̇)_q q̇]."""
        from ancf.solvers import DirectSolver
        res = self.residual(q, v, np.zeros(self.n), np.zeros(self.m), 0.0, 0.0, tangent=False)
        _, J, _ = self.constraints(q)
        gamma = np.zeros(self.m)
        if np.any(v):
            h = 1e-7 * max(1.0, float(np.abs(q).max())) / max(float(np.abs(v).max()), 1e-300)
            gamma = ((self.constraints(q + h * v)[1] - self.constraints(q - h * v)[1]) @ v) / (2 * h)
        K = sps.bmat([[self.mass_matrix(q, v), J.T], [J, None]], format="csr")
        sol = DirectSolver(symmetric=False).factorize(K)(np.concatenate([-res.r, -gamma]))
        return sol[:self.n], sol[self.n:], res.power

    def energies(self, q, v, stepper=None):
        e = self.plate.energies(q[:self.np], v[:self.np], stepper)
        A = np.empty((3, 3))
        g = self.plate.gravity
        for k, (b, o) in enumerate(zip(self.bodies, self._kind)):
            rs, ps = self.body_slice(k)
            rot = o.frame(q[ps].copy(), v[ps].copy(), np.asarray(b.inertia, float), A)
            e["kinetic"] += 0.5 * b.mass * float(v[rs] @ v[rs]) + rot
            e["external"] -= b.mass * float(g @ (q[rs] - np.asarray(b.position)))
        return e

    # ------------------------------------------------------------------ output helpers
    @property
    def x0(self):
        return self.plate.x0

    def point_matrix(self, points, order=(0, 0)):
        return self.plate.point_matrix(points, order)

    def surface_grid(self, per_element=4):
        return self.plate.surface_grid(per_element)

    def strain_energy(self, q):
        return self.plate.strain_energy(q[:self.np])
