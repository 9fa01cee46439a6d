# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=True, initializedcheck=False
"""The Python face of the generated kernels: shape-checked wrappers over the C functions that
ancf.generated.plate_kernels and multibody_kernels export as capsules (named by their
signatures, ancf.abi), and the generated constants the runtime reads.

Calling convention: inputs, then caller-allocated C-contiguous float64 outputs. The module
functions wrap ancf.generated's kernels; `PlateKernels(module)` and `BodyKernels(...)` wrap
any build of them (the tests build one with other derivation options).
"""
from cpython.pycapsule cimport PyCapsule_GetPointer
from cython.parallel cimport prange

from ancf import abi
from ancf.generated import multibody_kernels, plate_kernels

ctypedef void (*element_fn)(const double*, const double*, const double*, int, const double*, const double*,
                            int, const double*, int, double*, double*, double*) noexcept nogil
ctypedef void (*point_fn)(const double*, const double*, double*) noexcept nogil
ctypedef void (*hessian_fn)(const double*, const double*, double*, double*) noexcept nogil
ctypedef void (*strain_fn)(const double*, double*) noexcept nogil
ctypedef void (*hermite_fn)(double, double, double*) noexcept nogil
ctypedef void (*rigidities_fn)(double, double, double, double, double, double*) noexcept nogil
ctypedef void (*mass_fn)(double, double, double, double*) noexcept nogil
ctypedef void (*inertia_fn)(const double*, const double*, const double*, const double*, double*, double*,
                            double*, double*) noexcept nogil
ctypedef void (*frame_fn)(const double*, const double*, const double*, double*, double*) noexcept nogil
ctypedef void (*joint_fn)(const double*, const double*, double*, double*) noexcept nogil

# The generated constants the runtime reads.
CURVATURE_NORMALIZATION = plate_kernels.CURVATURE_NORMALIZATION
NODE_MAP, ORDERS, MAX_GAUSS = plate_kernels.NODE_MAP, plate_kernels.ORDERS, plate_kernels.MAX_GAUSS
JOINT_ROWS, JOINT_ROW_GROUPS, JOINTS = (multibody_kernels.JOINT_ROWS, multibody_kernels.JOINT_ROW_GROUPS,
                                        multibody_kernels.JOINTS)
ORIENTATION_SIZES = multibody_kernels.ORIENTATION_SIZES
OPERATIONS = {**plate_kernels.OPERATIONS, **multibody_kernels.OPERATIONS}

# Elements from which a batch's loop runs on threads (forces or energies, and tangents; the
# compiled step takes the same through its layout): a parallel region that waits for a thread
# the system has not scheduled costs more than a small batch's whole loop (the loaded plate's
# 12 element forces: 0.03 ms, but 8-16 ms a call while another process had the second core).
PARALLEL_FORCES, PARALLEL_TANGENTS = 128, 16


cdef inline void _element_at(element_fn element, const double* e, const double* A, const double* wA, int n1,
                             const double* B, const double* wB, int n2, const double* P, int mode,
                             double* U, double* Q, double* K, Py_ssize_t m) noexcept nogil:
    """Element m of a batch: e, U, Q and K are the batch's (mode 0: energies, 1: forces, 2: both
    and tangents)."""
    element(e + 48 * m, A, wA, n1, B, wB, n2, P, mode, U + m if mode == 0 else NULL,
            Q + 48 * m if mode != 0 else NULL, K + 2304 * m if mode == 2 else NULL)


cdef void* _kernel(module, str name, str signature) except NULL:
    return PyCapsule_GetPointer(getattr(module, name), signature.encode())


def _expect(name, shape, expected):
    if tuple(shape) != tuple(expected):
        raise ValueError(f"{name}: expected shape {tuple(expected)}, got {tuple(shape)}")


cdef int _check_rule(const double[:, :, ::1] tab, const double[::1] w, str name, int max_gauss) except -1:
    if tab.shape[0] != 3 or tab.shape[2] != 4 or not 1 <= tab.shape[1] <= max_gauss:
        raise ValueError(f"{name}: expected shape (3, n, 4) with 1 <= n <= {max_gauss}, got {tuple(tab.shape)[:3]}")
    _expect(f"{name} weights", (w.shape[0],), (tab.shape[1],))
    return 0


cdef class PlateKernels:
    """The plate kernels of one build of plate_kernels: the element loop over a batch, and
    the pointwise functions."""
    cdef element_fn element
    cdef point_fn density, gradient
    cdef hessian_fn hessian
    cdef strain_fn strain
    cdef hermite_fn hermite_
    cdef rigidities_fn rigidities_
    cdef mass_fn mass
    cdef hermite_fn load     # (a, b, out): the same C type as hermite
    cdef readonly int max_gauss, n_params

    def __init__(self, module):
        self.element = <element_fn>_kernel(module, "ELEMENT_KERNEL", abi.ELEMENT)
        self.density = <point_fn>_kernel(module, "ENERGY_DENSITY", abi.ENERGY_DENSITY)
        self.gradient = <point_fn>_kernel(module, "ENERGY_GRADIENT", abi.ENERGY_GRADIENT)
        self.hessian = <hessian_fn>_kernel(module, "ENERGY_HESSIAN", abi.ENERGY_HESSIAN)
        self.strain = <strain_fn>_kernel(module, "STRAIN_CURVATURE", abi.STRAIN_CURVATURE)
        self.hermite_ = <hermite_fn>_kernel(module, "HERMITE", abi.HERMITE)
        self.rigidities_ = <rigidities_fn>_kernel(module, "RIGIDITIES", abi.RIGIDITIES)
        self.mass = <mass_fn>_kernel(module, "MASS16", abi.MASS16)
        self.load = <hermite_fn>_kernel(module, "LOAD16", abi.LOAD16)
        self.max_gauss, self.n_params = module.MAX_GAUSS, module.N_PARAMS

    cdef int _run(self, const double[:, ::1] e, const double[:, :, ::1] A, const double[::1] wA,
                  const double[:, :, ::1] B, const double[::1] wB, const double[::1] P, int mode,
                  double* U, double* Q, double* K) except -1:
        _expect("e", (e.shape[1],), (48,))
        _expect("P", (P.shape[0],), (self.n_params,))
        _check_rule(A, wA, "p1 table", self.max_gauss)
        _check_rule(B, wB, "p2 table", self.max_gauss)
        cdef Py_ssize_t ne = e.shape[0], m
        cdef int n1 = A.shape[1], n2 = B.shape[1]
        cdef element_fn element = self.element
        if ne == 0:
            return 0
        cdef const double* ep = &e[0, 0]
        cdef const double* Ap = &A[0, 0, 0]
        cdef const double* Bp = &B[0, 0, 0]
        # (two loops: a parallel region of one thread still cost a batch of one element 1.5 µs)
        if ne >= (PARALLEL_TANGENTS if mode == 2 else PARALLEL_FORCES):
            for m in prange(ne, nogil=True, schedule="static"):
                _element_at(element, ep, Ap, &wA[0], n1, Bp, &wB[0], n2, &P[0], mode, U, Q, K, m)
        else:
            with nogil:
                for m in range(ne):
                    _element_at(element, ep, Ap, &wA[0], n1, Bp, &wB[0], n2, &P[0], mode, U, Q, K, m)
        return 0

    def element_energy(self, const double[:, ::1] e, const double[:, :, ::1] A, const double[::1] wA,
                       const double[:, :, ::1] B, const double[::1] wB, const double[::1] P,
                       double[::1] U):
        """U[m] = ∫∫ W dP of each element m of the batch e (ne, 48)."""
        _expect("U", (U.shape[0],), (e.shape[0],))
        if e.shape[0]:
            self._run(e, A, wA, B, wB, P, 0, &U[0], NULL, NULL)

    def element_force(self, const double[:, ::1] e, const double[:, :, ::1] A, const double[::1] wA,
                      const double[:, :, ::1] B, const double[::1] wB, const double[::1] P,
                      double[:, ::1] Q):
        """Q[m] = ∂U/∂e of each element of the batch (ne, 48)."""
        _expect("Q", (Q.shape[0], Q.shape[1]), (e.shape[0], 48))
        if e.shape[0]:
            self._run(e, A, wA, B, wB, P, 1, NULL, &Q[0, 0], NULL)

    def element_force_tangent(self, const double[:, ::1] e, const double[:, :, ::1] A,
                              const double[::1] wA, const double[:, :, ::1] B,
                              const double[::1] wB, const double[::1] P, double[:, ::1] Q,
                              double[:, :, ::1] K):
        """Q (ne, 48) and K = ∂Q/∂e (ne, 48, 48) of each element of the batch."""
        _expect("Q", (Q.shape[0], Q.shape[1]), (e.shape[0], 48))
        _expect("K", (K.shape[0], K.shape[1], K.shape[2]), (e.shape[0], 48, 48))
        if e.shape[0]:
            self._run(e, A, wA, B, wB, P, 2, NULL, &Q[0, 0], &K[0, 0, 0])

    def energy_density(self, const double[::1] q, const double[::1] P):
        """W(q; P) at one point, q = (r_,1, r_,2, r_,11, r_,12, r_,22), P = (D11, D22, D12, D1122, h)."""
        _expect("q", (q.shape[0],), (15,))
        _expect("P", (P.shape[0],), (self.n_params,))
        cdef double W
        self.density(&q[0], &P[0], &W)
        return W

    def energy_gradient(self, const double[::1] q, const double[::1] P, double[::1] g):
        _expect("q", (q.shape[0],), (15,))
        _expect("P", (P.shape[0],), (self.n_params,))
        _expect("g", (g.shape[0],), (15,))
        self.gradient(&q[0], &P[0], &g[0])

    def energy_hessian(self, const double[::1] q, const double[::1] P, double[::1] g, double[:, ::1] H):
        _expect("q", (q.shape[0],), (15,))
        _expect("P", (P.shape[0],), (self.n_params,))
        _expect("g", (g.shape[0],), (15,))
        _expect("H", (H.shape[0], H.shape[1]), (15, 15))
        self.hessian(&q[0], &P[0], &g[0], &H[0, 0])

    def strain_curvature(self, const double[::1] q, double[::1] out):
        """(ε11, ε22, ε12, κ11, κ22, κ12) at one point."""
        _expect("q", (q.shape[0],), (15,))
        _expect("out", (out.shape[0],), (6,))
        self.strain(&q[0], &out[0])

    def strain_curvature_many(self, const double[:, ::1] q, double[:, ::1] out):
        """strain_curvature() at each row of q (n, 15), into out (n, 6), in one call."""
        _expect("q", (q.shape[1],), (15,))
        _expect("out", (out.shape[0], out.shape[1]), (q.shape[0], 6))
        cdef Py_ssize_t i
        for i in range(q.shape[0]):
            self.strain(&q[i, 0], &out[i, 0])

    def hermite(self, double p, double l, double[:, ::1] out):
        """out[o, k] = d^o s_k / dp^o at p of a beam of length l, o = 0, 1, 2."""
        _expect("out", (out.shape[0], out.shape[1]), (3, 4))
        self.hermite_(p, l, &out[0, 0])

    def hermite_many(self, const double[::1] p, double l, double[:, :, ::1] out):
        """hermite() at each p[i], into out[i] (n, 3, 4), in one call."""
        _expect("out", (out.shape[0], out.shape[1], out.shape[2]), (p.shape[0], 3, 4))
        cdef Py_ssize_t i
        for i in range(p.shape[0]):
            self.hermite_(p[i], l, &out[i, 0, 0])

    def mass16(self, double a, double b, double mu, double[:, ::1] M):
        """μ M̂_a ⊗ M̂_b (16 × 16); the element mass matrix is this ⊗ I3."""
        _expect("M", (M.shape[0], M.shape[1]), (16, 16))
        self.mass(a, b, mu, &M[0, 0])

    def load16(self, double a, double b, double[::1] out):
        """S̄ = ∫∫ S dP (16); the gravity force is μ S̄ ⊗ g."""
        _expect("out", (out.shape[0],), (16,))
        self.load(a, b, &out[0])

    def rigidities(self, double E11, double E22, double G12, double nu12, double h, double[::1] out):
        """(D11, D22, D12, D1122) of an orthotropic plate (isotropic: E11 = E22, G12 = E/(2(1+ν)))."""
        _expect("out", (out.shape[0],), (4,))
        self.rigidities_(E11, E22, G12, nu12, h, &out[0])


cdef class BodyKernels:
    """The rigid-body and joint kernels of one orientation (Euler parameters p or Cardan
    angles α, n coordinates) of one build of multibody_kernels."""
    cdef inertia_fn inertia
    cdef frame_fn frame
    cdef joint_fn joint_
    cdef readonly str kind
    cdef readonly int n, rows

    def __init__(self, module, str kind):
        suffix = module.ORIENTATION_SUFFIXES[kind].upper()
        self.inertia = <inertia_fn>_kernel(module, "BODY_INERTIA" + suffix, abi.BODY_INERTIA)
        self.frame = <frame_fn>_kernel(module, "BODY_FRAME" + suffix, abi.BODY_FRAME)
        self.joint_ = <joint_fn>_kernel(module, "JOINT" + suffix, abi.JOINT)
        self.kind, self.n, self.rows = kind, module.ORIENTATION_SIZES[kind], module.JOINT_ROWS

    def body_inertia(self, const double[::1] p, const double[::1] pd, const double[::1] pdd,
                     const double[::1] J, double[::1] F, double[:, ::1] Fq, double[:, ::1] Fv,
                     double[:, ::1] Fa):
        """Rotational inertia force F(q, q̇, q̈) (n) and its Jacobians (n × n each)."""
        for name, x in (("p", p), ("pd", pd), ("pdd", pdd), ("F", F)):
            _expect(name, (x.shape[0],), (self.n,))
        _expect("J", (J.shape[0],), (3,))
        for name, x in (("Fq", Fq), ("Fv", Fv), ("Fa", Fa)):
            _expect(name, (x.shape[0], x.shape[1]), (self.n, self.n))
        self.inertia(&p[0], &pd[0], &pdd[0], &J[0], &F[0], &Fq[0, 0], &Fv[0, 0], &Fa[0, 0])

    def body_frame(self, const double[::1] p, const double[::1] pd, const double[::1] J, double[:, ::1] A):
        """A(q) into A (3 × 3); returns the rotational kinetic energy ½ ω'ᵀ J ω'."""
        _expect("p", (p.shape[0],), (self.n,))
        _expect("pd", (pd.shape[0],), (self.n,))
        _expect("J", (J.shape[0],), (3,))
        _expect("A", (A.shape[0], A.shape[1]), (3, 3))
        cdef double T
        self.frame(&p[0], &pd[0], &J[0], &A[0, 0], &T)
        return T

    def joint(self, const double[::1] x, const double[::1] c, double[::1] phi, double[:, ::1] Jx):
        """Joint rows and their Jacobian at x = (r_i, τ1, τ2, r_j, orientation)."""
        _expect("x", (x.shape[0],), (12 + self.n,))
        _expect("c", (c.shape[0],), (12,))
        _expect("phi", (phi.shape[0],), (self.rows,))
        _expect("Jx", (Jx.shape[0], Jx.shape[1]), (self.rows, 12 + self.n))
        self.joint_(&x[0], &c[0], &phi[0], &Jx[0, 0])

    def joint_many(self, const double[:, ::1] x, const double[::1] c, double[:, ::1] phi,
                   double[:, :, ::1] Jx):
        """joint() at each row of x, in one call."""
        _expect("x", (x.shape[1],), (12 + self.n,))
        _expect("c", (c.shape[0],), (12,))
        _expect("phi", (phi.shape[0], phi.shape[1]), (x.shape[0], self.rows))
        _expect("Jx", (Jx.shape[0], Jx.shape[1], Jx.shape[2]), (x.shape[0], self.rows, 12 + self.n))
        cdef Py_ssize_t i
        for i in range(x.shape[0]):
            self.joint_(&x[i, 0], &c[0], &phi[i, 0], &Jx[i, 0, 0])


# ancf.generated's kernels as module functions, under the names the generated module gave them
# (the orientations' kernels with their suffixes: body_inertia, body_inertia_cardan, ...).
PLATE = PlateKernels(plate_kernels)
BODIES = {kind: BodyKernels(multibody_kernels, kind) for kind in multibody_kernels.ORIENTATION_SUFFIXES}
element_energy, element_force, element_force_tangent = (PLATE.element_energy, PLATE.element_force,
                                                        PLATE.element_force_tangent)
energy_density, energy_gradient, energy_hessian = PLATE.energy_density, PLATE.energy_gradient, PLATE.energy_hessian
strain_curvature, strain_curvature_many = PLATE.strain_curvature, PLATE.strain_curvature_many
hermite, hermite_many = PLATE.hermite, PLATE.hermite_many
mass16, load16, rigidities = PLATE.mass16, PLATE.load16, PLATE.rigidities
for _kind, _suffix in multibody_kernels.ORIENTATION_SUFFIXES.items():
    for _name in ("body_inertia", "body_frame", "joint", "joint_many"):
        globals()[_name + _suffix] = getattr(BODIES[_kind], _name)
