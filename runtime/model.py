"""A plate model: mesh, material, boundary conditions by elimination, dead loads, damping.

Solvers see only the unknowns u (the coordinates no boundary condition fixes): the mass
matrix, the external force, and the internal and damping forces with their Jacobians, all
assembled into sparse matrices over one pattern.
"""
import numpy as np
import scipy.sparse as sps

from ancf import damping as damping_model
from ancf.assembly import Assembler
from ancf.element import PlateElement, beam_table, gauss_rule, rigidities, shape_functions
from ancf.mesh import NODAL, PlateMesh
from ancf.system import Residual

NEWTON_GAUSS = 4        # Gauss points per direction of modified Newton's matrix (at most)
# Nodal types fixed by each condition, in [r, r_,1, r_,2, r_,12]: a clamped edge fixes
# everything; a simply supported one fixes r and the slope along the edge.
FIXED_TYPES = {"clamped": {"p1": (0, 1, 2, 3), "p2": (0, 1, 2, 3)},
               "simply-supported": {"p1": (0, 2), "p2": (0, 1)}}
BOUNDARY_TYPES = tuple(FIXED_TYPES)


class PlateModel:
    """An a × b × h plate on an n1 × n2 mesh; `boundaries` is [(edge, type)], `loads` the
    case's records (ancf.case.EdgeLoad, PointLoad, PressureLoad), `damping` its
    ancf.case.Damping (default: none)."""

    def __init__(self, a, b, h, n1, n2, density, E11, E22=None, G12=None, nu12=0.3, *,
                 boundaries=(), gravity=(0.0, 0.0, -9.81), loads=(), damping=None, gauss=5):
        E22 = E11 if E22 is None else E22
        G12 = E11 / (2 * (1 + nu12)) if G12 is None else G12
        self.mesh = PlateMesh(a, b, n1, n2)
        self.h, self.density = float(h), float(density)
        self.mu = self.density * self.h
        self.material = (float(E11), float(E22), float(G12), float(nu12))
        self.rigidities = rigidities(E11, E22, G12, nu12, h)
        self.element = PlateElement(self.mesh.da, self.mesh.db, h, self.rigidities, gauss)
        self.x0 = self.mesh.reference()
        self.boundaries = tuple(boundaries)
        fixed = np.zeros(self.mesh.n_dof, dtype=bool)
        for edge, kind in self.boundaries:
            if kind not in BOUNDARY_TYPES:
                raise ValueError(f"boundary type {kind!r}: expected one of {', '.join(BOUNDARY_TYPES)}")
            for node in self.mesh.edge_nodes(edge):
                for t in FIXED_TYPES[kind][edge[:2]]:
                    fixed[NODAL * node + 3 * t:NODAL * node + 3 * t + 3] = True
        self.free = np.flatnonzero(~fixed)
        self.reduced = np.full(self.mesh.n_dof, -1, dtype=np.int64)
        self.reduced[self.free] = np.arange(len(self.free))
        self.assembler = Assembler(self.mesh.dofs, self.reduced)
        ne = self.mesh.n_elements
        self.element_mass = self.element.mass(self.mu)
        self.M = self.assembler.matrix(np.broadcast_to(self.element_mass, (ne, 48, 48)))
        self.gravity = np.asarray(gravity, dtype=float)
        self.loads = tuple(loads)
        self.F = self._external_force()
        if damping is None:
            from ancf.case import Damping
            damping = Damping()
        self.damping = damping
        self.damping_force = damping_model.DampingForces(damping, self)
        self._buffers = (np.empty((ne, 48)), np.empty((ne, 48, 48)))

    @classmethod
    def from_case(cls, case):
        """The model of a validated case (ancf.case.Case)."""
        p, m = case.plate, case.material
        return cls(p.length, p.width, p.thickness, case.mesh.n1, case.mesh.n2, m.density,
                   m.E11, m.E22, m.G12, m.nu12,
                   boundaries=[(bc.edge, bc.type) for bc in case.boundaries],
                   gravity=case.gravity, loads=case.loads, gauss=case.solver.gauss, damping=case.damping)

    # ------------------------------------------------------------------ coordinates
    @property
    def n(self):
        return len(self.free)

    def full(self, u):
        """Global coordinates: the unknowns u, and the reference values where fixed."""
        x = self.x0.copy()
        x[self.free] = u
        return x

    def u0(self):
        return self.x0[self.free].copy()

    def _elements(self, u):
        return self.full(u)[self.mesh.dofs]

    # ------------------------------------------------------------------ forces
    def _external_force(self):
        """Dead loads: gravity μg, pressure, edge line loads and point forces (global)."""
        mesh, ne = self.mesh, self.mesh.n_elements
        F = np.zeros(mesh.n_dof)
        area = self.mu * self.gravity
        for load in self.loads:
            if load.kind == "pressure":
                area = area + np.array([0.0, 0.0, -float(load.pressure)])
        np.add.at(F, mesh.dofs, np.broadcast_to(self.element.gravity(1.0, area), (ne, 48)))
        for load in self.loads:
            if load.kind == "edge":
                F += self._edge_load(load.edge, np.asarray(load.force_per_length, float))
            elif load.kind == "point":
                e, l1, l2 = mesh.locate(*load.point)
                S = shape_functions(l1, l2, mesh.da, mesh.db)
                np.add.at(F, mesh.dofs[e], np.kron(S, np.asarray(load.force, float)))
        return F[self.free]

    def _edge_load(self, edge, f):
        """∫ Sᵀ f ds along an edge, by a Gauss rule exact for the cubic shape functions."""
        mesh = self.mesh
        F = np.zeros(mesh.n_dof)
        along_p2 = edge.startswith("p1")
        length = mesh.db if along_p2 else mesh.da
        s, w = gauss_rule(3, length)
        at = 0.0 if edge.endswith("0") else (mesh.da if along_p2 else mesh.db)
        for e in mesh.edge_elements(edge):
            for si, wi in zip(s, w):
                S = shape_functions(at, si, mesh.da, mesh.db) if along_p2 else shape_functions(si, at,
                                                                                               mesh.da,
                                                                                               mesh.db)
                np.add.at(F, mesh.dofs[e], wi * np.kron(S, f))
        return F

    def internal_force(self, u):
        Q = self.element.force(self._elements(u), out=self._buffers[0])
        return self.assembler.vector(Q)

    def internal_force_tangent(self, u):
        Q, K = self.element.force_tangent(self._elements(u), out=self._buffers)
        return self.assembler.vector(Q), self.assembler.matrix(K)

    def strain_energy(self, u):
        return float(self.element.energy(self._elements(u)).sum())

    # ------------------------------------------------------------------ as a dynamic system
    m = 0                     # no constraints: boundary conditions are eliminated
    bodies = ()               # no rigid bodies

    @property
    def plate(self):
        """The system's plate: itself (ancf.system.System)."""
        return self

    def body_positions(self, q):
        return np.zeros((0, 3))

    def body_rotations(self, q):
        return np.zeros((0, 3, 3))

    @property
    def length(self):
        return max(self.mesh.a, self.mesh.b)

    @property
    def symmetric(self):
        return damping_model.symmetric(self.damping)

    def q0(self):
        return self.u0()

    def residual(self, u, v, acc, lam, beta_prime, gamma_prime, tangent=True, load=1.0):
        """M q̈ + Q_e(u) + Q_d(v) − load·F and its Newton matrix β′M + γ′C + K (ancf.system)."""
        if tangent:
            Q, K = self.internal_force_tangent(u)
        else:
            Q, K = self.internal_force(u), None
        Qd, C = self.damping_force(v, jacobian=tangent)
        Macc = self.M @ acc
        A = None
        if tangent:
            # M, C and K come from one assembler, so they share one CSR pattern: add values.
            data = K.data + beta_prime * self.M.data
            if C is not None:
                data += gamma_prime * C.data
            A = sps.csr_matrix((data, K.indices, K.indptr), shape=K.shape)
        F = load * self.F
        external = float(np.linalg.norm(F))
        scale = max(external, float(np.linalg.norm(Q)), float(np.linalg.norm(Macc)), 1e-300)
        return Residual(Macc + Q + Qd - F, np.zeros(0), A, None, scale, float(Qd @ v), external)

    def mass_matrix(self, q=None):
        return self.M

    def increment_weights(self):
        """Per unknown, the length that turns it into a displacement (the Newton increment's
        norm is in metres): 1 for positions, the element's sides for the slopes r_,1 and r_,2,
        their product for r_,12."""
        kind = (self.free % NODAL) // 3
        return np.array([1.0, self.mesh.da, self.mesh.db, self.mesh.da * self.mesh.db])[kind]

    def position_coordinates(self):
        """Indices among the unknowns of the nodal positions r (not the slopes)."""
        return np.flatnonzero((self.free % NODAL) < 3)

    def step_layout(self, storage=None, threads=None):
        """What the compiled step (ancf.stepper.Stepper) needs of this plate: the element
        kernel, the element-to-unknown map, tables, loads, damping and the Newton matrix's
        storage (`storage`: dense | banded | sparse, default chosen by size)."""
        import os

        from ancf import kernels
        from ancf.assembly import StorageMap
        from ancf.generated import plate_kernels
        from ancf.solvers import DirectSolver
        dofs, el, d = self.mesh.dofs, self.element, self.damping
        red = np.ascontiguousarray(self.reduced[dofs])
        return {"element": plate_kernels.ELEMENT_KERNEL, "n": self.n, "red": red,
                "xfix": np.where(red < 0, self.x0[dofs], 0.0),
                "ta": el.ta, "wa": el.wa, "tb": el.tb, "wb": el.wb, "params": el.params,
                "Me": np.ascontiguousarray(self.element_mass), "F": np.ascontiguousarray(self.F),
                "u0": self.u0(), "increment_weights": self.increment_weights(),
                "sbar": el.load(), "area": self.mesh.da * self.mesh.db,
                "damping": damping_model.code(d), "damping_coefficients": damping_model.coefficients(d),
                "storage": StorageMap(self.assembler, dofs, self.reduced, storage,
                                      DirectSolver(symmetric=self.symmetric).factorize, self.symmetric),
                "tangent_rule": self.newton_rule(),
                # per node, where its r, r_,1, r_,2 and r_,12 start among the unknowns (−1: fixed),
                # and their reference values: the nodes' frames, to turn a reused matrix with them
                "node_vectors": np.ascontiguousarray(self.reduced.reshape(-1, 4, 3)[:, :, 0]),
                "node_x0": np.ascontiguousarray(self.x0.reshape(-1, NODAL)),
                "threads": int(threads or os.environ.get("OMP_NUM_THREADS") or os.cpu_count() or 1),
                "parallel_min": kernels.PARALLEL_FORCES, "parallel_tangents": kernels.PARALLEL_TANGENTS}

    def newton_rule(self):
        """Gauss tables of modified Newton's matrix: 4 × 4 points where the residual has more.
        The converged answer is the residual's; a 4 × 4 tangent contracts as fast as the 5 × 5
        one (measured on the strip and the loaded plate) at 16/25 of the cost."""
        el = self.element
        if el.gauss <= NEWTON_GAUSS:
            return el.ta, el.wa, el.tb, el.wb
        low = PlateElement(el.a, el.b, el.h, el.params[:4], NEWTON_GAUSS)
        return low.ta, low.wa, low.tb, low.wb

    def damping_power(self, v):
        return float(self.damping_force(v, jacobian=False)[0] @ v)

    def initial_acceleration(self, u, v):
        from ancf.solvers import factorize
        Qd, _ = self.damping_force(v, jacobian=False)
        acc = factorize(self.M)(self.F - self.internal_force(u) - Qd)
        return acc, np.zeros(0), float(Qd @ v)

    def energies(self, u, v, stepper=None):
        """Kinetic, strain and external (dead-load potential) energy; from the compiled
        `stepper` of this plate when given (the same sums, without the Python)."""
        if stepper is not None:
            return dict(zip(("kinetic", "strain", "external"), stepper.energies(u, v)))
        return {"kinetic": 0.5 * float(v @ (self.M @ v)), "strain": self.strain_energy(u),
                "external": -float(self.F @ (u - self.u0()))}

    # ------------------------------------------------------------------ output helpers
    def point_matrix(self, points, order=(0, 0)):
        """Sparse (3·npts, n_dof) map of global coordinates to positions at material points
        (or, with order = (o1, o2), to the derivatives ∂^(o1+o2) r / ∂p1^o1 ∂p2^o2 there)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        n = len(p)
        elements, l1, l2 = self.mesh.locate_many(p[:, 0], p[:, 1])
        # S[i, 4k + l] = s_k^(o1)(l1_i) s_l^(o2)(l2_i), as shape_functions gives it, for all points at once
        ta = beam_table(l1, self.mesh.da)[order[0]]
        tb = beam_table(l2, self.mesh.db)[order[1]]
        S = (ta[:, :, None] * tb[:, None, :]).reshape(n, 16)
        # Row 3i + c takes the 16 shape-function values on the c-components of point i's element.
        cols = self.mesh.dofs[elements].reshape(n, 16, 3).transpose(0, 2, 1)
        rows = np.broadcast_to(np.arange(3 * n).reshape(n, 3, 1), cols.shape)
        vals = np.broadcast_to(S.reshape(n, 1, 16), cols.shape)
        return sps.csr_matrix((vals.ravel(), (rows.ravel(), cols.ravel())), shape=(3 * n, self.mesh.n_dof))

    def surface_grid(self, per_element=4):
        """Points sampling the mid-surface, and quads over them, for VTK output."""
        n1, n2 = self.mesh.n1 * per_element, self.mesh.n2 * per_element
        p1 = np.linspace(0, self.mesh.a, n1 + 1)
        p2 = np.linspace(0, self.mesh.b, n2 + 1)
        points = [(x, y) for x in p1 for y in p2]
        ids = np.arange(len(points)).reshape(n1 + 1, n2 + 1)
        quads = np.stack([ids[:-1, :-1], ids[1:, :-1], ids[1:, 1:], ids[:-1, 1:]], axis=-1).reshape(-1, 4)
        return points, quads
