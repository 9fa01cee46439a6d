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

from ancf import kernels
from ancf.element import shape_functions
from ancf.generated import multibody_kernels as mk
from ancf.system import Residual

JOINTS = mk.JOINTS      # the joints the derivation provides (mk.JOINT_ROW_GROUPS: their rows)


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


def _orientation(kind, start, normalised):
    n = mk.ORIENTATION_SIZES[kind]
    assert len(start) == n
    k = kernels.BODIES[kind]
    return Orientation(n, start, normalised, k.body_inertia, k.body_frame, k.joint_many)


ORIENTATIONS = {"euler-parameters": _orientation("euler-parameters", (1.0, 0.0, 0.0, 0.0), True),
                "cardan": _orientation("cardan", (0.0, 0.0, 0.0), False)}


@dataclass(frozen=True, eq=False)
class Joint:
    """One body's joint, fixed for the run: where it sits on the plate and which rows,
    columns and maps it has. x = (B x_element, body coordinates) is its kernel's input."""
    body: int                 # index of the body
    element: int              # plate element the attachment point lies in
    dofs: np.ndarray          # the element's global coordinates (48)
    red: np.ndarray           # their indices among the unknowns (−1: fixed)
    B: np.ndarray             # (9, 48): element coordinates to r, r_,1, r_,2 at the point
    c: np.ndarray             # (12,) kernel constants (r_ij, c1, c2, axis)
    rows: np.ndarray          # rows of the joint kernel this joint uses
    at: np.ndarray            # its rows among the constraints
    T: np.ndarray             # (element coordinates, body coordinates) to x
    keep: np.ndarray          # entries of x that depend on unknowns
    cols: np.ndarray          # their columns in q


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
        self.n_plate = plate.n
        for b in self.bodies:
            if b.orientation not in ORIENTATIONS:
                raise ValueError(f"orientation {b.orientation!r}: expected one of {', '.join(ORIENTATIONS)}")
        self._kind = [ORIENTATIONS[b.orientation] for b in self.bodies]
        sizes = [3 + o.n for o in self._kind]
        self._start = self.n_plate + np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(int) if sizes else []
        self.n = plate.n + sum(sizes)
        self.symmetric = False
        self.length = plate.length
        mesh = plate.mesh
        self._joints = []
        row = 0
        for k, b in enumerate(self.bodies):
            if b.joint not in JOINTS:
                raise ValueError(f"joint {b.joint!r}: expected one of {', '.join(JOINTS)}")
            e, l1, l2 = mesh.locate(*b.attach)
            B = np.vstack([np.kron(shape_functions(l1, l2, mesh.da, mesh.db, o), np.eye(3))
                           for o in ((0, 0), (1, 0), (0, 1))])                        # (9, 48)
            c1, c2 = _perpendicular_pair(b.axis)
            c = np.concatenate([b.offset, c1, c2, np.asarray(b.axis, float) / np.linalg.norm(b.axis)])
            rows = np.array(mk.JOINT_ROW_GROUPS[b.joint])
            red = plate.reduced[mesh.dofs[e]]
            cols, T = self._joint_columns(k, red, B)
            keep = np.flatnonzero(cols >= 0)
            self._joints.append(Joint(k, e, mesh.dofs[e], red, B, c, rows, row + np.arange(len(rows)), T,
                                      keep, cols[keep]))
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
            Ji.append(np.repeat(j.at, len(j.cols)))
            Jj.append(np.tile(j.cols, len(j.at)))
            Hi.append(np.repeat(j.cols, len(j.cols)))
            Hj.append(np.tile(j.cols, len(j.cols)))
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
        return self.plate.full(q[:self.n_plate])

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
    def joint_coordinates(self, k, q):
        """x = (r_i, τ1, τ2 at the attachment point, body coordinates) of joint k at q: the
        input of the generated joint kernel."""
        return self._joint_x(self._joints[k], q)

    def _joint_x(self, j, q):
        x_el = self.plate.full(q[:self.n_plate])[j.dofs]
        r, p = self.body_slice(j.body)
        return np.concatenate([j.B @ x_el, q[r], q[p]])

    def _joint_jacobians(self, j, X):
        """Joint rows and Jacobians at the rows of X (k × nx), in one kernel call."""
        nx = X.shape[1]
        phi, Jx = np.empty((len(X), mk.JOINT_ROWS)), np.empty((len(X), mk.JOINT_ROWS, nx))
        self._kind[j.body].joint_many(X, j.c, phi, Jx)
        return phi[:, j.rows], Jx[:, j.rows]

    def _joint_columns(self, k, red, B):
        """Columns of q that x depends on (−1: a coordinate fixed by a boundary condition),
        and the linear map T from (element coordinates, body coordinates) to x."""
        r, p = self.body_slice(k)
        nb = p.stop - r.start
        cols = np.concatenate([red, np.arange(r.start, p.stop)])
        T = np.zeros((9 + nb, 48 + nb))
        T[:9, :48] = B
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
                f, Jall = self._joint_jacobians(j,
                                                x + np.vstack([np.zeros(nx), h * np.eye(nx),
                                                               -h * np.eye(nx)]))
            else:
                f, Jall = self._joint_jacobians(j, x[None])
            phi[j.at] = f[0]
            Jv.append((Jall[0] @ j.T)[:, j.keep].ravel())
            if hessian:
                dJ = Jall[1:nx + 1] - Jall[nx + 1:]                         # (k, row, a)
                Hx = np.einsum("kra,r->ak", dJ, lam[j.at]) / (2 * h)
                Hq = j.T.T @ (0.5 * (Hx + Hx.T)) @ j.T
                Hv.append(Hq[np.ix_(j.keep, j.keep)].ravel())
        for row, k in zip(self._norm_rows, self._normalised):
            p = q[self.body_slice(k)[1]]
            phi[row] = p @ p - 1.0
            Jv.append(2 * p)
            if hessian:
                Hv.append(np.full(4, 2 * lam[row]))
        J = sps.csr_matrix((np.concatenate(Jv), self._J_pattern), shape=(self.m, self.n))
        return phi, J, (np.concatenate(Hv) if hessian else None)

    def _inertia(self, k, q, v, acc):
        """Body k's rotational inertia force F and ∂F/∂q, ∂F/∂q̇, ∂F/∂q̈ (generated kernel)."""
        b, o = self.bodies[k], self._kind[k]
        ps = self.body_slice(k)[1]
        F, Fq, Fv, Fa = np.empty(o.n), np.empty((o.n, o.n)), np.empty((o.n, o.n)), np.empty((o.n, o.n))
        o.inertia(q[ps].copy(), v[ps].copy(), acc[ps].copy(), np.asarray(b.inertia, float), F, Fq, Fv, Fa)
        return F, Fq, Fv, Fa

    def _bodies(self, q, v, acc, beta_prime, gamma_prime, tangent, load=1.0):
        """Body residual rows (Newton–Euler) and their Newton block values."""
        r = np.zeros(self.n)
        values = []
        g = load * self.plate.gravity
        for k, b in enumerate(self.bodies):
            rs, ps = self.body_slice(k)
            r[rs] = b.mass * (acc[rs] - g)
            F, Fq, Fv, Fa = self._inertia(k, q, v, acc)
            r[ps] = F
            if tangent:
                values += [np.full(3, beta_prime * b.mass), (Fq + gamma_prime * Fv + beta_prime * Fa).ravel()]
        return r, (np.concatenate(values) if values else np.zeros(0))

    def residual(self, q, v, acc, lam, beta_prime, gamma_prime, tangent=True, load=1.0):
        """The plate's rows, the bodies' Newton–Euler rows and Φ_qᵀ λ (ancf.system)."""
        plate = self.plate.residual(q[:self.n_plate], v[:self.n_plate], acc[:self.n_plate], None, beta_prime,
                                    gamma_prime,
                                    tangent, load)
        r, body_values = self._bodies(q, v, acc, beta_prime, gamma_prime, tangent, load)
        phi, J, H = self.constraints(q, lam, hessian=tangent)
        r[:self.n_plate] += plate.r
        r += J.T @ lam
        A = None
        if tangent:
            P = plate.A.tocsr()
            indptr = np.concatenate([P.indptr, np.full(self.n - self.n_plate, P.indptr[-1])])
            A = (sps.csr_matrix((P.data, P.indices, indptr), shape=(self.n, self.n))
                 + sps.csr_matrix((np.concatenate([H, body_values]), self._H_pattern),
                                  shape=(self.n, self.n)))
        weights = [load * b.mass * np.linalg.norm(self.plate.gravity) for b in self.bodies]
        return Residual(r, phi, A, J, max(plate.scale, *weights, 1e-300), plate.power,
                        max(plate.external, *weights))

    def increment_weights(self):
        """The plate's (PlateModel.increment_weights); a body's centre of mass 1, its
        orientation coordinates the plate's size (an angle times a length)."""
        w = np.full(self.n, self.length)
        w[:self.n_plate] = self.plate.increment_weights()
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
        rows = [(j.element, j.body) for j in self._joints for _ in j.rows]
        rows += [(-1, k) for k in self._normalised]
        ints = lambda x: np.ascontiguousarray(x, dtype=np.int64).reshape(-1)  # noqa: E731
        L.update(
            nb=self.n - self.n_plate, m=self.m, gravity=tuple(self.plate.gravity),
            kernels=[tuple(getattr(mk, name + mk.ORIENTATION_SUFFIXES[k].upper())
                           for name in ("BODY_INERTIA", "JOINT", "BODY_FRAME")) for k in kinds],
            joint_rows=mk.JOINT_ROWS, orientation_size=max(mk.ORIENTATION_SIZES.values()),
            bstart=ints(self._start), bsize=ints([3 + o.n for o in self._kind]),
            bkind=ints([kinds.index(b.orientation) for b in self.bodies]),
            bmass=np.array([b.mass for b in self.bodies], float),
            binertia=np.array([b.inertia for b in self.bodies], float).reshape(-1, 3),
            bposition=np.array([b.position for b in self.bodies], float).reshape(-1, 3),
            bnormalised=ints(self._normalised), norm_row=ints(self._norm_rows),
            jel=ints([j.element for j in self._joints]), jbody=ints([j.body for j in self._joints]),
            jat=ints([j.at[0] for j in self._joints]), jnrows=ints([len(j.rows) for j in self._joints]),
            jrows=np.array([np.pad(j.rows, (0, 6 - len(j.rows))) for j in self._joints],
                           dtype=np.int64).reshape(-1, 6),
            jB=np.array([j.B for j in self._joints], float).reshape(-1, 9, 48),
            jc=np.array([j.c for j in self._joints], float).reshape(-1, 12),
            rel=ints([r[0] for r in rows]), rbody=ints([r[1] for r in rows]))
        return L

    def damping_power(self, v):
        return self.plate.damping_power(v[:self.n_plate])

    def mass_matrix(self, q, v=None):
        """∂(M q̈)/∂q̈ at (q, v): the plate's constant mass and each body's m I3 and rotational
        mass (for Euler parameters 4 Gᵀ J G, singular along p, which pᵀp = 1 takes care of)."""
        v = np.zeros(self.n) if v is None else v
        blocks = [self.plate.M]
        for k, b in enumerate(self.bodies):
            Fa = self._inertia(k, q, v, np.zeros(self.n))[3]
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
        """Kinetic, strain and external (dead-load potential) energy of the plate and the
        bodies; from the compiled `stepper` of this system when given (the same sums)."""
        if stepper is not None:
            return dict(zip(("kinetic", "strain", "external"), stepper.energies(q, v)))
        e = self.plate.energies(q[:self.n_plate], v[:self.n_plate])
        A = np.empty((3, 3))
        g = self.plate.gravity
        for k, (b, o) in enumerate(zip(self.bodies, self._kind)):
            rs, ps = self.body_slice(k)
            rot = o.frame(q[ps].copy(), v[ps].copy(), np.asarray(b.inertia, float), A)
            e["kinetic"] += 0.5 * b.mass * float(v[rs] @ v[rs]) + rot
            e["external"] -= b.mass * float(g @ (q[rs] - np.asarray(b.position)))
        return e
