# cython: language_level=3, boundscheck=False, wraparound=False, cdivision=True, initializedcheck=False
"""The compiled generalized-α step (DESIGN.md section 4): Newton iterations, residuals, the
Newton matrix and its factorisation in C.

The generated kernels are called as C functions through their capsules (ancf.abi names
them). The element loop scatters force and tangent straight into the solver's storage
through an index map computed once (ancf.assembly.StorageMap): dense or banded LAPACK
storage, or the values of a sparse pattern that a Python factoriser takes. Rigid bodies
and constraint rows form a small border around the plate block,

    [A  W] [x]   [f]        A: plate block, K + β′M + γ′C + Σλ∂²Φ (plate part)
    [Wᵀ C] [z] = [g]        W: joint Hessian plate-body terms and β′Φ_qᵀ (plate rows)

solved through the Schur complement C − Wᵀ A⁻¹ W, so the plate block keeps its band and
is never densified. Python sets up and records; it does not iterate, and the iteration runs
without the GIL.

Modified Newton (the default) keeps the factorised matrix across iterations and steps. A thin
plate's membrane stiffness turns with the plate, so a carried matrix is used turned with the
nodes (P = R̂ S R̂ᵀ, R̂ each node's rotation since the matrix was made), its iterations are
Anderson-accelerated, and a step ends only when the error estimated from the increments and
the residual both meet the tolerance.
"""
from cpython.pycapsule cimport PyCapsule_GetPointer
from cython.parallel cimport prange
from libc.math cimport INFINITY, fabs, isfinite, log, sqrt
from libc.string cimport memcpy, memset
from posix.time cimport CLOCK_MONOTONIC, clock_gettime, timespec
from scipy.linalg.cython_blas cimport dgemm, dsyrk, sgemm, ssyrk
from scipy.linalg.cython_lapack cimport (dgbtrf, dgbtrs, dgetrf, dgetrs, dpotrf, dpotrs,
                                         dtrtrs)

import numpy as np

from ancf import abi

ctypedef void (*element_fn)(const double*, const double*, const double*, int, const double*, const double*,
                            int, const double*, int, double*, double*, double*) noexcept nogil
ctypedef void (*body_fn)(const double*, const double*, const double*, const double*, double*, double*,
                         double*, double*) noexcept nogil
ctypedef void (*joint_fn)(const double*, const double*, double*, double*) noexcept nogil
ctypedef void (*frame_fn)(const double*, const double*, const double*, double*, double*) noexcept nogil

# Storage kinds of the plate block (ancf.assembly.StorageMap.kind).
STORAGE = ("dense", "banded", "sparse")
# Damping models, in the order of ancf.model.DAMPING_MODELS.
cdef enum:
    D_NONE = 0
    D_MASS = 1
    D_QUADRATIC = 2
    D_QUADRATIC_MASS = 3
# Outcomes of a step.
cdef enum:
    S_CONVERGED = 0
    S_NOT_FINITE = 1
    S_NOT_CONVERGED = 2
    S_SINGULAR = 3
    S_REJECTED = 4      # (Stepper.steps: an error-controlled step's error above the redo limit)
CONVERGED, NOT_FINITE, NOT_CONVERGED, SINGULAR, REJECTED = (S_CONVERGED, S_NOT_FINITE, S_NOT_CONVERGED,
                                                            S_SINGULAR, S_REJECTED)
# The border's fixed-size buffers: coordinates of one body (centre of mass and at most 4
# orientation coordinates) and rows of the generated joint kernel. A derivation that needs
# more is refused when a Stepper is built (layout "orientation_size", "joint_rows").
cdef int MAX_BODY = 7
cdef int JOINT_ROWS = 11
# A reused matrix's increment is taken back when the residual grows by this factor.
cdef double GROWTH = 1.5
# Elements from which the tangent loop runs on threads (the force-only loop: layout "parallel_min").
cdef int PARALLEL_TANGENTS = 16      # (layout "parallel_tangents")
# The slowest contraction a reused matrix is assumed to give when its increments seem to
# shrink faster (they shrink unevenly: measured on the strip and the loaded plate, 0.2 still
# let a step end above the Newton tolerance).
cdef double THETA_MIN = 0.3
# The price of a new Newton matrix (tangent, scatter, factorisation) in plain iterates (residual
# and solve), as the refresh test takes it (layout "refresh_iterates"). Measured, a refresh
# costs 8–9 iterates at 6 × 2 and 16–23 from 16 × 8 to 64 × 32 (bench/bench_step.py
# --refresh-cost), but the test's count of the iterates a matrix still needs is rough: 16 for
# the wide bands gave the same step times as 6 (bench/README.md, thirteenth session). A
# constant, not a clock, so that a run's iterates do not depend on the machine's load.
cdef double REFRESH_ITERATES = 6.0
# Bandwidths up to which the band's Cholesky factor is double precision (single beyond).
cdef int OWN_BAND = 64
# Columns of a band's blocks in its factorisation: a wide band's (≤ OWN_BAND + 1), and a
# narrow one's (double precision; its pad of NARROW_BLOCK − 1 zero rows costs its solves
# nothing, they skip it). At most BLOCK: _factor_block's buffers are BLOCK wide.
cdef enum:
    BLOCK = 64
    NARROW_BLOCK = 32
# Increments that Anderson acceleration of a reused matrix's iteration looks back on.
cdef int ANDERSON = 5


cdef inline double _now() noexcept nogil:
    cdef timespec ts
    clock_gettime(CLOCK_MONOTONIC, &ts)
    return ts.tv_sec + 1e-9 * ts.tv_nsec


cdef inline double _weighted_norm(const double* x, const double* w, Py_ssize_t n) noexcept nogil:
    cdef double s = 0.0
    cdef Py_ssize_t i
    for i in range(n):
        s += (w[i] * x[i]) ** 2
    return sqrt(s)


cdef inline double _weighted_distance(const double* x, const double* y, const double* w,
                                      Py_ssize_t n) noexcept nogil:
    cdef double s = 0.0
    cdef Py_ssize_t i
    for i in range(n):
        s += (w[i] * (x[i] - y[i])) ** 2
    return sqrt(s)


cdef inline double _norm(const double* x, Py_ssize_t n) noexcept nogil:
    cdef double s = 0.0
    cdef Py_ssize_t i
    for i in range(n):
        s += x[i] * x[i]
    return sqrt(s)


ctypedef fused real:
    float
    double


cdef int _factor_block(real* A, int ld, int n, double* X, double* row, real* L) noexcept nogil:
    """The Cholesky factor U of the n × n upper triangle A (A = UᵀU) in place, and L = U⁻ᵀ
    (column-major, leading dimension BLOCK), both worked out in double in X (2·BLOCK² values).
    Whole rows are updated at a time, which vectorises: LAPACK's potrf of 32 or 64 columns ran
    at 0.5 GFlop/s, and a product with U⁻ᵀ replaces trsm (see _band_cholesky). Row k is copied
    to `row` first: the compiler cannot know that it is not the row it updates. Returns
    LAPACK's info (k + 1 where the k-th pivot is not positive)."""
    cdef Py_ssize_t i, j, k
    cdef double c
    cdef double* xi
    cdef double* Y = &X[BLOCK * BLOCK]
    for i in range(n):
        for j in range(i, n):
            X[i * BLOCK + j] = A[i + j * ld]
    for k in range(n):                  # U, row by row
        c = X[k * BLOCK + k]
        if not c > 0.0:
            return k + 1
        c = sqrt(c)
        X[k * BLOCK + k] = c
        c = 1.0 / c
        xi = &X[k * BLOCK]
        for j in range(k + 1, n):
            xi[j] *= c
            row[j] = xi[j]
        for i in range(k + 1, n):
            c = row[i]
            xi = &X[i * BLOCK]
            for j in range(i, n):
                xi[j] -= c * row[j]
    for i in range(n):
        for j in range(i, n):
            A[i + j * ld] = <real> X[i * BLOCK + j]
    # Row k of Y = U⁻¹ (row-major, after U in X) is (e_k − Σ_{m>k} U_km Y_m) / U_kk, from the
    # last row up; L's column k is Y's row k.
    for k in range(n - 1, -1, -1):
        xi = &Y[k * BLOCK]
        for j in range(k, n):
            xi[j] = 0.0
        xi[k] = 1.0
        for i in range(k + 1, n):
            c = -X[k * BLOCK + i]
            for j in range(i, n):
                xi[j] += c * Y[i * BLOCK + j]
        c = 1.0 / X[k * BLOCK + k]
        for j in range(k, n):
            xi[j] *= c
    for k in range(n):
        for j in range(n):
            L[j + k * BLOCK] = <real> Y[k * BLOCK + j] if j >= k else 0.0
    return 0


# Columns of a block's update from which they are split in two parts, run on two threads
# where there are two (the same two parts on one thread: the factor does not depend on the
# threads). A narrower update is one syrk.
cdef int SPLIT_UPDATE = 128


cdef void _panel(real* inv, real* work, real* A12, int ld, int ib, int c0, int c1) noexcept nogil:
    """Columns c0 ≤ j < c1 of a block's rows to the right, U₁₂ = U₁₁⁻ᵀA₁₂ (gemm, through work)."""
    cdef int j, w = c1 - c0, nbk = BLOCK
    cdef real zero = 0.0, plus = 1.0
    cdef char nd = b'N'
    if w <= 0:
        return
    for j in range(c0, c1):
        memcpy(&work[j * ib], &A12[j * ld], ib * sizeof(real))
    if real is float:
        sgemm(&nd, &nd, &ib, &w, &ib, &plus, inv, &nbk, &work[c0 * ib], &ib, &zero, &A12[c0 * ld], &ld)
    else:
        dgemm(&nd, &nd, &ib, &w, &ib, &plus, inv, &nbk, &work[c0 * ib], &ib, &zero, &A12[c0 * ld], &ld)


cdef void _update(real* A12, int ld, int ib, int c0, int c1) noexcept nogil:
    """Columns c0 ≤ j < c1 of the rank-ib update A₂₂ −= U₁₂ᵀU₁₂ (A₂₂ starts ib rows below
    A₁₂): the rows above c0 by a gemm, the triangle by a syrk."""
    cdef int w = c1 - c0
    cdef real plus = 1.0, minus = -1.0
    cdef char up = b'U'
    cdef char tr = b'T'
    cdef char nd = b'N'
    cdef real* A22 = &A12[ib]
    if w <= 0:
        return
    if c0 > 0:
        if real is float:
            sgemm(&tr, &nd, &c0, &w, &ib, &minus, A12, &ld, &A12[c0 * ld], &ld, &plus, &A22[c0 * ld], &ld)
        else:
            dgemm(&tr, &nd, &c0, &w, &ib, &minus, A12, &ld, &A12[c0 * ld], &ld, &plus, &A22[c0 * ld], &ld)
    if real is float:
        ssyrk(&up, &tr, &w, &ib, &minus, &A12[c0 * ld], &ld, &plus, &A22[c0 + c0 * ld], &ld)
    else:
        dsyrk(&up, &tr, &w, &ib, &minus, &A12[c0 * ld], &ld, &plus, &A22[c0 + c0 * ld], &ld)


cdef int _band_cholesky(real* U, int ld, Py_ssize_t n, int kd, int block, double* X, real* inv,
                        real* work, int threads, Py_ssize_t start, Py_ssize_t stop) noexcept nogil:
    """The band's Cholesky factor in place, by blocks of `block` columns: each block's triangle
    U₁₁ and its inverse (_factor_block), its rows to the right U₁₂ = U₁₁⁻ᵀA₁₂ and the
    rank-`block` update A₂₂ −= U₁₂ᵀU₁₂ of the next kd columns (syrk). U(i, j) is at
    U[i + j·ld], and at least block − 1 zero rows lie above the band (the pad), so that a
    block's rows are one dense matrix; the band's zeros in them stay zeros. U₁₂ is a product with U₁₁'s inverse (gemm), not trsm: OpenBLAS's trsm
    of 64 rows runs at a fifteenth of its gemm's rate, and it was most of LAPACK's ?pbtrf here,
    which goes by blocks of 32 through a work array (bench/README.md). A wide update
    (SPLIT_UPDATE) is done in two parts of equal work, on `threads` threads (at most two):
    OpenBLAS's own threads on these shapes made the step slower (bench/README.md). Only the
    columns start ≤ j < stop are factorised, and the kd columns after each block updated (those
    before start factorised already, their updates made): see _halves_cholesky. Returns
    LAPACK's info."""
    cdef int ib, w, info = 0, half, split, part
    cdef Py_ssize_t j0                  # (j0·ld reaches 1.4e9 on the longest strips, near 2³¹)
    cdef double row[BLOCK]
    cdef real* A12
    j0 = start
    while j0 < stop:
        ib = min(block, <int> (stop - j0))
        info = _factor_block(&U[j0 + j0 * ld], ld, ib, X, row, inv)
        if info != 0:
            return info + <int> j0
        w = min(kd, <int> (n - j0 - ib))
        if w > 0:
            A12 = &U[j0 + (j0 + ib) * ld]
            if w < SPLIT_UPDATE:
                _panel(inv, work, A12, ld, ib, 0, w)
                _update(A12, ld, ib, 0, w)
            else:
                # The panel's columns by halves; the update's where the triangle left of the
                # split holds half the work (w/√2, to a multiple of 16).
                half = w // 2
                split = (<int> (0.70710678 * w) + 8) // 16 * 16
                for part in prange(2, num_threads=min(threads, 2), schedule="static"):
                    _panel(inv, work, A12, ld, ib, half * part, w if part else half)
                for part in prange(2, num_threads=min(threads, 2), schedule="static"):
                    _update(A12, ld, ib, split * part, w if part else split)
        j0 += ib
    return 0


# The band factor's triangular solves (U(i, j) at U[i + j·ld]), in either precision. LAPACK's
# ?tbsv calls a BLAS dot or axpy per column (on a band of a few dozen that call cost more than
# its arithmetic: a tenth of the strip's run under perf), and OpenBLAS's sgemv and strsv by
# blocks of 64 columns swept a wide factor at a third of this rate (bench/README.md). Going
# forward, sixteen partial sums make each column's dot product vector instructions (four
# columns at once, sharing each x[i], compiled to spills and shuffles: slower). Going back,
# four columns at a time: each x[i] is loaded and stored once for the four. The rows a block
# reads above its later columns' bands are the factor's zero pad (at least SOLVE_BLOCK − 1
# rows: NARROW_BLOCK − 1 or BLOCK − 1); a band narrower than the block goes a column at a time.
cdef enum:
    SOLVE_BLOCK = 4


cdef inline real _solved(const real* col, const real* x, Py_ssize_t i0, Py_ssize_t j) noexcept nogil:
    """(x[j] − Σ_{i0 ≤ i < j} col[i]·x[i]) / col[j]: a forward substitution's column."""
    cdef Py_ssize_t i, l
    cdef real acc[16]
    cdef real s
    for l in range(16):
        acc[l] = 0.0
    i = i0
    while i + 16 <= j:
        for l in range(16):
            acc[l] = acc[l] + col[i + l] * x[i + l]
        i = i + 16
    l = 0
    while i < j:                        # (the rest into the partial sums too)
        acc[l] = acc[l] + col[i] * x[i]
        i = i + 1
        l = l + 1
    # summed as a tree: a running sum of the sixteen would be a chain of dependent
    # additions, longer than the column's own arithmetic
    s = ((((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7])))
         + (((acc[8] + acc[9]) + (acc[10] + acc[11])) + ((acc[12] + acc[13]) + (acc[14] + acc[15]))))
    return (x[j] - s) / col[j]


cdef void _forward(const real* U, int ld, Py_ssize_t j0, Py_ssize_t j1, Py_ssize_t kd, real* x) noexcept nogil:
    """x = U⁻ᵀ x, over the columns j0 ≤ j < j1 (the rows above j0 already solved)."""
    cdef Py_ssize_t j
    for j in range(j0, j1):
        x[j] = _solved(&U[j * ld], x, max(j - kd, 0), j)


cdef void _forward_many(const real* U, int ld, Py_ssize_t j1, Py_ssize_t kd, real* x, Py_ssize_t ldx,
                        Py_ssize_t nrhs) noexcept nogil:
    """x = U⁻ᵀ x for nrhs columns of x (ldx apart) at once: each column of U is read once."""
    cdef Py_ssize_t j, r
    for j in range(j1):
        for r in range(nrhs):
            x[r * ldx + j] = _solved(&U[j * ld], &x[r * ldx], max(j - kd, 0), j)


cdef void _backward(const real* U, int ld, Py_ssize_t j0, Py_ssize_t j1, Py_ssize_t kd, real* x) noexcept nogil:
    """x = U⁻¹ x, over the columns j1 > j ≥ j0 (the rows below j1 already solved; the columns'
    terms taken from all rows above them)."""
    cdef Py_ssize_t i, j = j1 - 1, i0
    cdef const real* c0
    cdef const real* c1
    cdef const real* c2
    cdef const real* c3
    cdef real t0, t1, t2, t3
    if kd >= SOLVE_BLOCK - 1:
        while j >= j0 + SOLVE_BLOCK - 1:    # columns j − 3 … j
            c3 = &U[j * ld]
            c2 = c3 - ld
            c1 = c2 - ld
            c0 = c1 - ld
            t3 = x[j] / c3[j]
            x[j] = t3
            t2 = (x[j - 1] - c3[j - 1] * t3) / c2[j - 1]
            x[j - 1] = t2
            t1 = (x[j - 2] - c3[j - 2] * t3 - c2[j - 2] * t2) / c1[j - 2]
            x[j - 2] = t1
            t0 = (x[j - 3] - c3[j - 3] * t3 - c2[j - 3] * t2 - c1[j - 3] * t1) / c0[j - 3]
            x[j - 3] = t0
            i0 = max(j - 3 - kd, 0)
            for i in range(i0, j - 3):
                x[i] = x[i] - ((c0[i] * t0 + c1[i] * t1) + (c2[i] * t2 + c3[i] * t3))
            j = j - SOLVE_BLOCK
    while j >= j0:
        c0 = &U[j * ld]
        t0 = x[j] / c0[j]
        x[j] = t0
        for i in range(max(j - kd, 0), j):
            x[i] = x[i] - c0[i] * t0
        j = j - 1


# A wide band's factor by halves. With kd consecutive positions s = [m, m + kd) of a band, the
# positions before them (l) and after them (r) do not meet: in the order (l, r, s),
#
#     U = [U_l  0   W_l]     U_l, W_l: the band of l and s, factorised over l alone (the left
#         [0    U_r W_r]     half); U_r, W_r: likewise the band of s and r, in reverse order (the
#         [0    0   U_s]     right half); U_sᵀU_s = A_ss − W_lᵀW_l − W_rᵀW_r, the left half's
#                            last kd columns once the right half's Schur part is added there.
#
# Each half is one thread's band factorisation and triangular solves, and only the kd × kd
# separator is serial: the threads need not meet every block (an update split in two parts
# does), and each sweeps its half of the factor, which two cores read at twice one's rate
# once it has left the L3 cache (bench/README.md). The same parts run in turn on one thread,
# so the factor does not depend on the threads. A body's border is kept where its plate rows
# are the right half's own (a tip body's): its Z = U⁻ᵀW is then zero in the left half, and
# each of its columns costs a sweep of the right half (_half_border). The halves take n + kd
# columns of storage:
# the left half's m + kd, then the right half's n − m (its last kd, the separator, are made
# the identity after the merge, so that its solves pass the separator's values through).
# The element blocks are scattered straight into that storage (Stepper.fmap), so their sums
# are single precision (not a double sum rounded once): the band S in double is made only for
# LU, should Cholesky fail, and for checks (newton_matrix; its memory is not touched before).


cdef int _halves_cholesky(float* F, int ldc, int pad, Py_ssize_t n, Py_ssize_t m, Py_ssize_t kd, double* X,
                          float* inv, float* work, int threads) noexcept nogil:
    """The factor by halves in place, the separator at m (F holds the matrix in the halves'
    layout: _halves_positions). X, inv, work: _band_cholesky's scratch, twice over (one for each
    thread). Returns 0, or a failed half's LAPACK info (a position in that half's order)."""
    cdef Py_ssize_t nl = m + kd, nr = n - m, nR = n - m - kd, a, b
    cdef int ld = ldc - 1, block = pad + 1, part
    cdef int info[2]
    cdef float* Ul = &F[pad + kd]
    cdef float* Ur = &F[nl * ldc + pad + kd]
    for part in prange(2, num_threads=min(threads, 2), schedule="static"):
        if part == 0:
            info[0] = _band_cholesky(Ul, ld, nl, kd, block, X, inv, work, 1, 0, m)
        else:
            info[1] = _band_cholesky(Ur, ld, nr, kd, block, &X[2 * BLOCK * BLOCK], &inv[BLOCK * BLOCK],
                                     &work[BLOCK * kd], 1, 0, nR)
    if info[0] != 0 or info[1] != 0:
        return info[0] if info[0] != 0 else info[1]
    for b in range(nR, nr):             # the right half's Schur part into the left's separator
        for a in range(nR, b + 1):
            Ul[(n - 1 - b) + (n - 1 - a) * ld] += Ur[a + b * ld]
            Ur[a + b * ld] = 1.0 if a == b else 0.0
    return _band_cholesky(Ul, ld, nl, kd, block, X, inv, work, threads, m, nl)


cdef void _halves_sweep(const float* F, int ldc, int pad, Py_ssize_t n, Py_ssize_t m, Py_ssize_t kd, float* x,
                        int threads, bint back) noexcept nogil:
    """x = U⁻ᵀx, or with `back` U⁻¹x, in the halves' layout: the left half's m + kd values, then
    the right half's n − m, whose last kd (the separator's places) must be zero going forward
    (they take −W_rᵀy_r) and may hold anything going back."""
    cdef Py_ssize_t nl = m + kd, nr = n - m, i
    cdef int ld = ldc - 1, part
    cdef const float* Ul = &F[pad + kd]
    cdef const float* Ur = &F[nl * ldc + pad + kd]
    cdef float* xl = x
    cdef float* xr = &x[nl]
    if back:
        _backward(Ul, ld, m, nl, kd, xl)
        for i in range(kd):
            xr[nr - 1 - i] = xl[m + i]
    for part in prange(2, num_threads=min(threads, 2), schedule="static"):
        if part == 0:
            if back:
                _backward(Ul, ld, 0, m, kd, xl)
            else:
                _forward(Ul, ld, 0, m, kd, xl)
        elif back:
            _backward(Ur, ld, 0, nr, kd, xr)
        else:
            _forward(Ur, ld, 0, nr, kd, xr)
    if not back:
        for i in range(kd):
            xl[m + i] += xr[nr - 1 - i]
        _forward(Ul, ld, m, nl, kd, xl)


cdef void _border_step(real* t, const double* Y, Py_ssize_t ny, Py_ssize_t y0, Py_ssize_t y1, int nw, double* z,
                       double* Sig, int* ipiv) noexcept nogil:
    """The border's part of a solve through Z = U⁻ᵀW (Y's nw columns, ny apart, rows y0 ≤ p < y1),
    between the forward and the backward sweep: z = Σ⁻¹(z − Zᵀt), then t −= Zz."""
    cdef Py_ssize_t i, p
    cdef int one = 1, info = 0
    cdef char trans = b'N'
    cdef double c
    for i in range(nw):
        c = 0.0
        for p in range(y0, y1):
            c = c + Y[i * ny + p] * t[p]
        z[i] -= c
    dgetrs(&trans, &nw, &one, Sig, &nw, ipiv, z, &nw, &info)
    for i in range(nw):
        c = z[i]
        for p in range(y0, y1):
            t[p] = t[p] - <real> (Y[i * ny + p] * c)


cdef void* _kernel(capsule, str signature) except NULL:
    return PyCapsule_GetPointer(capsule, signature.encode())


cdef class Stepper:
    """One system's compiled step; built from `system.step_layout()` (a dict of arrays)."""
    # plate
    cdef int n, ne, n1g, n2g, nthreads, par_min, par_tangents, damping
    cdef element_fn element
    cdef const long[:, ::1] red
    cdef const double[:, ::1] xfix
    cdef const double[:, :, ::1] ta, tb, tta, ttb
    cdef const double[::1] wa, wb, twa, twb, params, F, sbar, u0, weights
    cdef int n1t, n2t
    cdef double[:, ::1] Qt
    cdef const double[:, ::1] Me, Ms
    cdef double alpha, a1, a2, b1, b2, area
    cdef double[:, ::1] E, Ve, Ae, Qe
    cdef double[:, :, ::1] Ke
    # storage of the plate block
    cdef readonly str storage
    cdef int kind, kd, ldab             # ldab: LU's general band (3kd + 1 rows a column)
    cdef int sld, s0                    # S's band: rows a column, and where its upper triangle starts
    cdef int pad, ldc                   # Cholesky's compact band: zero rows above it, column length
    cdef const long[:, :, ::1] kmap
    cdef const long[:, :, ::1] fmap     # by halves: each element entry's place in the factor's storage (−1: none)
    cdef const long[:, ::1] half_elements   # by halves: the elements with entries in each half (its first nhalf)
    cdef long nhalf[2]
    cdef const long[::1] perm
    cdef double[::1] S, fac, tmp
    cdef float[::1] fac32, tmp32        # a wide band's Cholesky factor in single precision
    cdef double[::1] fac64              # a narrow band's, in double (fac: LU's and the dense factors)
    cdef float[::1] inv32, work32       # a block's inverse triangle and rows, while factorising
    cdef double[::1] inv_d, work_d      # (likewise, for the double factor)
    cdef double[::1] block_scratch      # a block's triangle and its inverse in double (_factor_block)
    cdef bint single
    cdef readonly Py_ssize_t halves     # a wide band factorised by halves: the separator's first position (0: one band)
    cdef int[::1] ipiv
    cdef bint chol
    cdef object factorize_sparse, solve_sparse
    # bodies and constraints: the border
    cdef readonly int nb, m, nw, N
    cdef int nbodies, njoints
    cdef double[::1] g
    cdef const long[::1] bstart, bsize, bkind
    cdef const double[::1] bmass
    cdef const double[:, ::1] binertia
    cdef body_fn body[2]
    cdef joint_fn joint[2]
    cdef frame_fn frame[2]
    cdef const double[:, ::1] bposition  # the bodies' centres of mass at the start (their weights' potential)
    cdef const long[::1] jel, jbody, jat, jnrows, nbody_norm, norm_row
    cdef const long[:, ::1] jrows
    cdef const double[:, :, ::1] jB
    cdef const double[:, ::1] jc
    cdef double[:, ::1] Jp, Jb          # per constraint row: 48 plate-element and MAX_BODY body columns
    cdef const long[::1] rel, rbody     # per row: element (−1 none) and body
    cdef double[::1] W, Cc, Y, Sig
    cdef bint half                      # Y holds Z = U⁻ᵀW, not A⁻¹W: its rows y0 ≤ p < y1 in the factor's
    cdef Py_ssize_t ny, y0, y1          # order (by halves: their layout), columns ny apart
    cdef int[::1] sipiv
    # the iteration
    cdef double[::1] r, rQ, rM, rD, phi, rhs, saved
    # Anderson acceleration: differences of the applied increments (dY) and of the matrix's raw
    # increments (dF), ANDERSON columns of N + m each, the last raw and applied increments, and
    # the weighted least-squares problem's workspace
    cdef double[:, ::1] dY, dF
    cdef double[::1] Fprev, Dprev
    cdef double[:, ::1] G
    cdef int nhist, hnext
    cdef bint have_prev
    cdef public bint anderson
    cdef readonly double refresh_iterates   # (layout "refresh_iterates")
    cdef readonly long accelerated
    # Turning a reused matrix with the nodes: where each node's four vectors start among the
    # unknowns (−1: fixed) and their reference values; the nodes' frames where the matrix was
    # made, and this step's rotations from there (row-major 3 × 3 each)
    cdef const long[:, ::1] nodes
    cdef const double[:, ::1] nx0
    cdef double[:, ::1] Tref, Rn, Tnow
    cdef bint rotated
    cdef public bint corotate
    cdef double saved_norms[2]
    cdef public double fac_bp
    cdef public bint have_factor
    cdef readonly double t_assembly, t_factor, t_solve, t_kernels
    cdef readonly long iterations, factorizations, rollbacks, refreshes_dt
    cdef int last_iterations
    cdef public object trace            # a list to append the iterations to, for diagnosis
    cdef object pending                 # an exception raised where the GIL was taken back
    cdef readonly double res_norm, cons, scale, external, power

    def __init__(self, layout):
        L = layout
        self.element = <element_fn>_kernel(L["element"], abi.ELEMENT)
        self.n, self.ne = L["n"], L["red"].shape[0]
        self.red, self.xfix = L["red"], L["xfix"]
        self.ta, self.wa, self.tb, self.wb, self.params = L["ta"], L["wa"], L["tb"], L["wb"], L["params"]
        self.n1g, self.n2g = L["ta"].shape[1], L["tb"].shape[1]
        # The Newton matrix's Gauss rule for modified Newton (default: the residual's).
        self.tta, self.twa, self.ttb, self.twb = L.get("tangent_rule", (L["ta"], L["wa"], L["tb"], L["wb"]))
        self.n1t, self.n2t = self.tta.shape[1], self.ttb.shape[1]
        self.Me, self.F, self.sbar, self.area = L["Me"], L["F"], L["sbar"], L["area"]
        # M_e = M_s ⊗ I3 (the shape functions act on each component alike): products with the
        # 16 × 16 scalar block cost a third
        self.Ms = np.ascontiguousarray(np.asarray(L["Me"])[0::3, 0::3])
        if not np.array_equal(np.kron(self.Ms, np.eye(3)), np.asarray(L["Me"])):
            raise ValueError("the element mass matrix is not M_s ⊗ I3")
        self.u0 = L["u0"]
        self.weights = L["increment_weights"]
        self.damping = L["damping"]
        self.alpha, self.a1, self.a2, self.b1, self.b2 = L["damping_coefficients"]
        self.nthreads, self.par_min = L.get("threads", 1), L.get("parallel_min", 128)
        self.par_tangents = L.get("parallel_tangents", PARALLEL_TANGENTS)
        shape = (self.ne, 48)
        self.E, self.Ve, self.Ae, self.Qe = (np.zeros(shape) for _ in range(4))
        self.Ke = np.zeros((self.ne, 48, 48))
        self.Qt = np.zeros(shape)
        st = L["storage"]
        self.storage, self.kind = st.kind, STORAGE.index(st.kind)
        self.kmap, self.kd = st.positions, st.kd
        self.perm = st.perm
        self.ldab = 3 * st.kd + 1
        # A symmetric band holds its upper triangle alone (ancf.assembly.StorageMap)
        self.sld, self.s0 = (st.kd + 1, 0) if st.symmetric else (self.ldab, st.kd)
        self.pad = (BLOCK if st.kd > OWN_BAND else NARROW_BLOCK) - 1
        self.ldc = st.kd + 1 + self.pad
        self.S = np.zeros(st.size)
        # (a band's LU storage, 3kd + 1 rows a column, when its Cholesky first fails: _lu_storage)
        self.fac = np.zeros(st.size if self.kind == 0 else 1)
        self.ipiv = np.zeros(max(self.n, 1), dtype=np.intc)
        self.factorize_sparse = st.factorize
        # border
        self.nb, self.m = L.get("nb", 0), L.get("m", 0)
        self.nw, self.N = self.nb + self.m, self.n + self.nb
        self.nbodies = len(L.get("bstart", ()))
        self.njoints = len(L.get("jel", ()))
        empty_i, empty_d = np.zeros(0, dtype=np.int_), np.zeros(0)
        self.g = np.array(L.get("gravity", (0.0, 0.0, 0.0)), dtype=float)
        self.bstart = L.get("bstart", empty_i)
        self.bsize = L.get("bsize", empty_i)
        self.bkind = L.get("bkind", empty_i)
        self.bmass = L.get("bmass", empty_d)
        self.binertia = L.get("binertia", np.zeros((0, 3)))
        self.nbody_norm = L.get("bnormalised", empty_i)
        self.norm_row = L.get("norm_row", empty_i)
        if L.get("joint_rows", 0) > JOINT_ROWS or 3 + L.get("orientation_size", 0) > MAX_BODY:
            raise ValueError(f"the derivation's joints ({L['joint_rows']} rows) or orientations "
                             f"({L['orientation_size']} coordinates) exceed the compiled step's buffers "
                             f"({JOINT_ROWS} rows, {MAX_BODY - 3} coordinates): raise them in runtime/stepper.pyx")
        for k, (inertia, joint, frame) in enumerate(L.get("kernels", ())):
            self.body[k] = <body_fn>_kernel(inertia, abi.BODY_INERTIA)
            self.joint[k] = <joint_fn>_kernel(joint, abi.JOINT)
            self.frame[k] = <frame_fn>_kernel(frame, abi.BODY_FRAME)
        self.bposition = L.get("bposition", np.zeros((0, 3)))
        self.jel = L.get("jel", empty_i)
        self.jbody = L.get("jbody", empty_i)
        self.jat = L.get("jat", empty_i)
        self.jnrows = L.get("jnrows", empty_i)
        self.jrows = L.get("jrows", np.zeros((0, 6), dtype=np.int_))
        self.jB = L.get("jB", np.zeros((0, 9, 48)))
        self.jc = L.get("jc", np.zeros((0, 12)))
        self.rel = L.get("rel", empty_i)
        self.rbody = L.get("rbody", empty_i)
        self.Jp, self.Jb = np.zeros((self.m, 48)), np.zeros((self.m, MAX_BODY))
        self.W, self.Y = np.zeros(max(self.n * self.nw, 1)), np.zeros(max(self.n * self.nw, 1))
        self.Cc, self.Sig = np.zeros(max(self.nw * self.nw, 1)), np.zeros(max(self.nw * self.nw, 1))
        self.sipiv = np.zeros(max(self.nw, 1), dtype=np.intc)
        self.r, self.rQ, self.rM, self.rD = (np.zeros(self.N) for _ in range(4))
        self.phi = np.zeros(max(self.m, 1))
        self.rhs = np.zeros(self.n + self.nw)
        self.tmp = np.zeros(self.n * max(1, self.nw))      # band-order copies of nw columns at most
        self.single = self.kind == 1 and self.kd > OWN_BAND
        # By halves (_halves_cholesky) where each is at least 1.5 kd long, and the border's
        # plate rows (the joints' elements') are all the right half's own (Z = U⁻ᵀW is then
        # zero in the left half: _half_border)
        m = (self.n - self.kd) // 2
        self.halves = (m if self.single and self.n >= 4 * self.kd and L.get("band_halves", True)
                       and self._border_start() >= m + self.kd else 0)
        if self.halves and self.nw:
            self.Y = np.zeros((self.n + self.kd) * self.nw)
        twice = 2 if self.halves else 1
        if self.halves:
            self.fmap = self._halves_positions()
            fm = np.asarray(self.fmap).reshape(self.ne, -1)
            split = (self.halves + self.kd) * self.ldc
            held = [((fm >= 0) & (fm < split)).any(axis=1), (fm >= split).any(axis=1)]
            self.half_elements = np.array([np.pad(np.flatnonzero(h), (0, self.ne - h.sum())) for h in held])
            self.nhalf[0], self.nhalf[1] = held[0].sum(), held[1].sum()
        self.fac32 = np.zeros((self.n + (self.kd if self.halves else 0)) * self.ldc if self.single else 1,
                              dtype=np.float32)
        self.fac64 = np.zeros(self.n * self.ldc if self.kind == 1 and not self.single else 1)
        self.tmp32 = np.zeros((self.n + self.kd) * max(1, self.nw) if self.single else 1, dtype=np.float32)
        band = self.kind == 1
        self.block_scratch = np.zeros(twice * 2 * BLOCK * BLOCK if band else 1)
        self.inv32 = np.zeros(twice * BLOCK * BLOCK if self.single else 1, dtype=np.float32)
        self.work32 = np.zeros(twice * BLOCK * self.kd if self.single else 1, dtype=np.float32)
        self.inv_d = np.zeros(BLOCK * BLOCK if band and not self.single else 1)
        self.work_d = np.zeros(BLOCK * self.kd if band and not self.single else 1)
        self.saved = np.zeros(4 * self.N + self.m)
        nx = self.N + self.m
        self.dY, self.dF = np.zeros((ANDERSON, nx)), np.zeros((ANDERSON, nx))
        self.Fprev, self.Dprev = np.zeros(nx), np.zeros(nx)
        self.G = np.zeros((ANDERSON, ANDERSON))
        self.anderson = L.get("anderson", True)
        self.refresh_iterates = L.get("refresh_iterates", REFRESH_ITERATES)
        self.nodes, self.nx0 = L["node_vectors"], L["node_x0"]
        nn = self.nodes.shape[0]
        self.Tref, self.Rn, self.Tnow = np.zeros((nn, 9)), np.zeros((nn, 9)), np.zeros((nn, 9))
        self.corotate = L.get("corotate", True)
        self.rotated = False
        self.have_factor = False
        self.fac_bp = 0.0

    def _border_start(self):
        """The first place in the band's order of a joint's element's unknowns (n: no joint)."""
        if not self.njoints:
            return self.n
        inv = np.empty(self.n, dtype=np.int_)
        inv[np.asarray(self.perm)] = np.arange(self.n)
        dofs = np.asarray(self.red)[np.asarray(self.jel)]
        return int(inv[dofs[dofs >= 0]].min())

    def _halves_positions(self):
        """Each element entry's place in the factor's storage by halves, from its place in S (−1:
        none, or below the diagonal, which Cholesky does not read): A(i, j), i ≤ j, is the left
        half's while j < m + kd, else the right half's (n − 1 − j, n − 1 − i), in the same row
        of the band (kd + i − j). (A loop: NumPy's temporaries were the run's peak of memory.)"""
        cdef long[:, :, ::1] out = np.empty((self.ne, 48, 48), dtype=np.int_)
        cdef Py_ssize_t e, a, b, n = self.n, kd = self.kd, m = self.halves, ldc = self.ldc
        cdef long q, row, i, j
        for e in range(self.ne):
            for a in range(48):
                for b in range(48):
                    q = self.kmap[e, a, b]
                    row, j = q % self.sld - self.s0, q // self.sld
                    i = j - kd + row
                    out[e, a, b] = (-1 if q < 0 or row < 0 or row > kd else
                                    self.pad + row + j * ldc if j < m + kd else
                                    (m + kd + n - 1 - i) * ldc + self.pad + row)
        return out

    # ------------------------------------------------------------------ the plate
    cdef void _gather(self, const double* u, const double* v, const double* acc) noexcept nogil:
        cdef Py_ssize_t e, i
        cdef long k
        for e in range(self.ne):
            for i in range(48):
                k = self.red[e, i]
                if k >= 0:
                    self.E[e, i] = u[k]
                    self.Ve[e, i] = v[k]
                    self.Ae[e, i] = acc[k]
                else:
                    self.E[e, i] = self.xfix[e, i]
                    self.Ve[e, i] = 0.0
                    self.Ae[e, i] = 0.0

    cdef void _elements(self, bint tangent, bint exact) noexcept nogil:
        """Element forces (the residual's Gauss rule) into Qe and, with `tangent`, tangents into
        Ke: from the same rule when `exact`, else from the Newton matrix's cheaper rule (its
        forces are then discarded into Qt)."""
        cdef Py_ssize_t e
        cdef int ne = self.ne, threads = self.nthreads
        cdef bint both = tangent and exact
        # Threads only where each has real work: a parallel region that waits for a thread the
        # system has not scheduled costs more than a small mesh's whole loop.
        if threads > 1 and ne >= (self.par_tangents if tangent else self.par_min):
            for e in prange(ne, num_threads=threads, schedule="static"):
                self._element(e, tangent, both)
        else:
            for e in range(ne):
                self._element(e, tangent, both)

    cdef inline void _element(self, Py_ssize_t e, bint tangent, bint both) noexcept nogil:
        cdef double* E = &self.E[e, 0]
        self.element(E, &self.ta[0, 0, 0], &self.wa[0], self.n1g, &self.tb[0, 0, 0], &self.wb[0], self.n2g,
                     &self.params[0], 2 if both else 1, NULL, &self.Qe[e, 0], &self.Ke[e, 0, 0] if both else NULL)
        if tangent and not both:
            self.element(E, &self.tta[0, 0, 0], &self.twa[0], self.n1t, &self.ttb[0, 0, 0], &self.twb[0], self.n2t,
                         &self.params[0], 2, NULL, &self.Qt[e, 0], &self.Ke[e, 0, 0])

    cdef double _mean_velocity(self, Py_ssize_t e, double* vc, double* un) noexcept nogil:
        """v_C = S̄ ė / (ab) of element e into vc and its direction into un; returns |v_C|."""
        cdef double speed = 0.0, c
        cdef int k, d
        for d in range(3):
            c = 0.0
            for k in range(16):
                c = c + self.sbar[k] * self.Ve[e, 3 * k + d]
            vc[d] = c / self.area
            speed += vc[d] * vc[d]
        speed = sqrt(speed)
        for d in range(3):
            un[d] = vc[d] / speed if speed > 0 else 0.0
        return speed

    cdef void _mass_times(self, const double* x, double* out) noexcept nogil:
        """out = M_e x for an element vector x (48)."""
        cdef int k, l
        cdef double c0, c1, c2, m
        for k in range(16):
            c0 = c1 = c2 = 0.0
            for l in range(16):
                m = self.Ms[k, l]
                c0 = c0 + m * x[3 * l]
                c1 = c1 + m * x[3 * l + 1]
                c2 = c2 + m * x[3 * l + 2]
            out[3 * k] = c0
            out[3 * k + 1] = c1
            out[3 * k + 2] = c2

    cdef double _damping(self, Py_ssize_t e, double* Qd) noexcept nogil:
        """Q_d of element e (48) into Qd (DESIGN.md section 2, damping (a)–(c)); returns the
        factor f = α1 + α2|v_C| or β1 + β2|v_C| of the quadratic models."""
        cdef double vc[3]
        cdef double un[3]
        cdef double Mv[48]
        cdef double f, speed
        cdef int i, k, d
        if self.damping == D_NONE:
            memset(Qd, 0, 48 * sizeof(double))
            return 0.0
        if self.damping != D_QUADRATIC:
            self._mass_times(&self.Ve[e, 0], Mv)
        if self.damping == D_MASS:
            for i in range(48):
                Qd[i] = self.alpha * Mv[i]
            return 0.0
        speed = self._mean_velocity(e, vc, un)
        if self.damping == D_QUADRATIC:
            f = self.a1 + self.a2 * speed
            for k in range(16):
                for d in range(3):
                    Qd[3 * k + d] = self.sbar[k] * f * vc[d]
        else:
            f = self.b1 + self.b2 * speed
            for i in range(48):
                Qd[i] = f * Mv[i]
        return f

    cdef double _plate(self, const double* u, const double* v, const double* acc, bint tangent, bint exact,
                       double bp, double gp) noexcept nogil:
        """Plate rows of the residual into rQ (internal), rM (mass), rD (damping); with
        `tangent`, K + β′M + γ′C scattered into the storage S (by halves: into the factor's
        storage, which then no longer holds a factor). Returns the damping power."""
        cdef Py_ssize_t e, i, k
        cdef double Qd[48]
        cdef double Ma[48]
        cdef double f, power = 0.0
        cdef double* K
        cdef double t0 = _now()
        self._gather(u, v, acc)
        self._elements(tangent, exact)
        self.t_kernels += _now() - t0
        memset(&self.rQ[0], 0, self.n * sizeof(double))
        memset(&self.rM[0], 0, self.n * sizeof(double))
        memset(&self.rD[0], 0, self.n * sizeof(double))
        if tangent and not self.halves:
            memset(&self.S[0], 0, self.S.shape[0] * sizeof(double))
        for e in range(self.ne):
            f = self._damping(e, Qd)
            self._mass_times(&self.Ae[e, 0], Ma)
            for i in range(48):
                k = self.red[e, i]
                if k >= 0:
                    self.rQ[k] += self.Qe[e, i]
                    self.rM[k] += Ma[i]
                    self.rD[k] += Qd[i]
            if not tangent:
                continue
            K = &self.Ke[e, 0, 0]
            for i in range(48 * 48):
                K[i] = K[i] + bp * (&self.Me[0, 0])[i]
            if self.damping == D_MASS:
                for i in range(48 * 48):
                    K[i] = K[i] + gp * self.alpha * (&self.Me[0, 0])[i]
            elif self.damping == D_QUADRATIC or self.damping == D_QUADRATIC_MASS:
                self._damping_jacobian(e, f, gp, K)
            if not self.halves:
                self._scatter(e)
        if tangent and self.halves:
            self._scatter_halves()
            self.have_factor = False
        for k in range(self.n):
            power += self.rD[k] * v[k]
        return power

    cdef void _scatter(self, Py_ssize_t e) noexcept nogil:
        """Element e's Newton matrix block (Ke, once _plate has made it) into S."""
        cdef Py_ssize_t i, j
        cdef long p
        cdef const double* K = &self.Ke[e, 0, 0]
        for i in range(48):
            for j in range(48):
                p = self.kmap[e, i, j]
                if p >= 0:
                    self.S[p] += K[i * 48 + j]

    cdef void _scatter_halves(self) noexcept nogil:
        """The element blocks (Ke, once _plate has made them) into the factor's storage by halves
        (fmap), each half cleared and summed by a thread of its own: the halves are apart in
        memory, so the sums do not depend on the threads (one thread did both at half the rate)."""
        cdef Py_ssize_t part, k, e, i, split = (self.halves + self.kd) * self.ldc
        cdef long p
        cdef const double* K
        cdef const long* where
        for part in prange(2, num_threads=min(self.nthreads, 2), schedule="static"):
            if part == 0:
                memset(&self.fac32[0], 0, split * sizeof(float))
            else:
                memset(&self.fac32[split], 0, (self.fac32.shape[0] - split) * sizeof(float))
            for k in range(self.nhalf[part]):
                e = self.half_elements[part, k]
                K = &self.Ke[e, 0, 0]
                where = &self.fmap[e, 0, 0]
                for i in range(48 * 48):
                    p = where[i]
                    if p >= 0 and (p < split) == (part == 0):
                        self.fac32[p] += <float> K[i]

    cdef void _assemble_s(self) noexcept nogil:
        """S from the element blocks, where a band by halves took them straight into its factor."""
        cdef Py_ssize_t e
        memset(&self.S[0], 0, self.S.shape[0] * sizeof(double))
        for e in range(self.ne):
            self._scatter(e)

    cdef void _damping_jacobian(self, Py_ssize_t e, double f, double gp, double* K) noexcept nogil:
        """γ′ ∂Q_d/∂ė of the quadratic drag (f = α1 + α2|v_C|) or the quadratic-mass model
        (f = β1 + β2|v_C|), added to the element block K."""
        cdef double vc[3]
        cdef double un[3]
        cdef double Mv[48]
        cdef double speed, c, s
        cdef int i, j, k, l, d, dd
        speed = self._mean_velocity(e, vc, un)
        if self.damping == D_QUADRATIC:
            # ∂f/∂v_C = f I + α2 |v_C| û ûᵀ, and v_C = S̄ ė / (ab).
            for k in range(16):
                for l in range(16):
                    s = gp * self.sbar[k] * self.sbar[l] / self.area
                    for d in range(3):
                        for dd in range(3):
                            c = self.a2 * speed * un[d] * un[dd]
                            if d == dd:
                                c = c + f
                            K[(3 * k + d) * 48 + 3 * l + dd] += s * c
        else:
            # (β1 + β2|v_C|) M + β2 (M ė) ⊗ (û S̄)/(ab)
            self._mass_times(&self.Ve[e, 0], Mv)
            for i in range(48):
                for j in range(48):
                    K[i * 48 + j] += gp * (f * self.Me[i, j]
                                           + self.b2 * Mv[i] * un[j % 3] * self.sbar[j // 3] / self.area)

    # ------------------------------------------------------------------ bodies and joints
    cdef void _border(self, const double* q, const double* v, const double* acc, const double* lam,
                      double load, bint tangent, double bp, double gp) noexcept nogil:
        """Body rows and constraint terms into r (plate rows: Φ_qᵀλ; body rows: inertia, weight and
        Φ_qᵀλ) and phi; with `tangent`, the border W, the corner Cc and the joint Hessian's plate
        block (into S)."""
        cdef Py_ssize_t k, i, j, a, b, row, rr
        cdef int s, nbk, o, nx, nr, e
        cdef long p, ci
        cdef double F[4]
        cdef double Fq[16]
        cdef double Fv[16]
        cdef double Fa[16]
        cdef double x[16]
        cdef double xs[16]
        cdef double phiall[11]
        cdef double Jx[11 * 16]
        cdef double Jp_[11 * 16]
        cdef double Jm[11 * 16]
        cdef double Hx[16 * 16]
        cdef double Hq[55 * 55]
        cdef double hstep, c, lk
        cdef int nq
        if tangent:
            memset(&self.W[0], 0, self.W.shape[0] * sizeof(double))
            memset(&self.Cc[0], 0, self.Cc.shape[0] * sizeof(double))
        # Bodies: m (r̈ − load g) and the rotational inertia force.
        for k in range(self.nbodies):
            s = self.bstart[k]
            nbk = self.bsize[k]
            o = nbk - 3
            for i in range(3):
                self.r[s + i] = self.bmass[k] * (acc[s + i] - load * self.g[i])
            self.body[self.bkind[k]](q + s + 3, v + s + 3, acc + s + 3, &self.binertia[k, 0], F, Fq, Fv, Fa)
            for i in range(o):
                self.r[s + 3 + i] = F[i]
            if tangent:
                for i in range(3):
                    self._corner(s - self.n + i, s - self.n + i, bp * self.bmass[k])
                for i in range(o):
                    for j in range(o):
                        self._corner(s - self.n + 3 + i, s - self.n + 3 + j,
                                     Fq[i * o + j] + gp * Fv[i * o + j] + bp * Fa[i * o + j])
        # Joints: rows, Jacobians, and Σ λ ∂²Φ by central differences of the exact Jacobian.
        for k in range(self.njoints):
            e = self.jel[k]
            s = self.bstart[self.jbody[k]]
            nbk = self.bsize[self.jbody[k]]
            nx = 9 + nbk
            nr = self.jnrows[k]
            for i in range(9):
                c = 0.0
                for j in range(48):
                    c = c + self.jB[k, i, j] * self.E[e, j]
                x[i] = c
            for i in range(nbk):
                x[9 + i] = q[s + i]
            self.joint[self.bkind[self.jbody[k]]](x, &self.jc[k, 0], phiall, Jx)
            for rr in range(nr):
                row = self.jat[k] + rr
                self.phi[row] = phiall[self.jrows[k, rr]]
                for j in range(48):
                    c = 0.0
                    for i in range(9):
                        c = c + Jx[self.jrows[k, rr] * nx + i] * self.jB[k, i, j]
                    self.Jp[row, j] = c
                for i in range(nbk):
                    self.Jb[row, i] = Jx[self.jrows[k, rr] * nx + 9 + i]
            if not tangent:
                continue
            hstep = 0.0
            for i in range(nx):
                hstep = max(hstep, fabs(x[i]))
            hstep = 1e-7 * max(1.0, hstep)
            memset(Hx, 0, sizeof(Hx))
            for a in range(nx):
                memcpy(xs, x, nx * sizeof(double))
                xs[a] = x[a] + hstep
                self.joint[self.bkind[self.jbody[k]]](xs, &self.jc[k, 0], phiall, Jp_)
                xs[a] = x[a] - hstep
                self.joint[self.bkind[self.jbody[k]]](xs, &self.jc[k, 0], phiall, Jm)
                for rr in range(nr):
                    lk = lam[self.jat[k] + rr] / (2 * hstep)
                    for b in range(nx):
                        Hx[a * nx + b] += lk * (Jp_[self.jrows[k, rr] * nx + b] - Jm[self.jrows[k, rr] * nx + b])
            # Hq = Tᵀ sym(Hx) T with T = diag(B, I): plate-plate, plate-body and body-body blocks.
            nq = 48 + nbk
            for a in range(nx):
                for b in range(a + 1, nx):
                    c = 0.5 * (Hx[a * nx + b] + Hx[b * nx + a])
                    Hx[a * nx + b] = c
                    Hx[b * nx + a] = c
            self._joint_hessian(k, Hx, nx, nbk, Hq)
            for i in range(48):
                ci = self.red[e, i]
                if ci < 0:
                    continue
                for j in range(48):
                    if self.halves:     # into the factor's storage, and the block for _assemble_s
                        p = self.fmap[e, i, j]
                        if p >= 0:
                            self.fac32[p] += <float> Hq[i * nq + j]
                        self.Ke[e, i, j] += Hq[i * nq + j]
                    else:
                        p = self.kmap[e, i, j]
                        if p >= 0:
                            self.S[p] += Hq[i * nq + j]
                for j in range(nbk):
                    self.W[(s - self.n + j) * self.n + ci] += Hq[i * nq + 48 + j]
            for i in range(nbk):
                for j in range(nbk):
                    self._corner(s - self.n + i, s - self.n + j, Hq[(48 + i) * nq + 48 + j])
        # Euler parameters: pᵀp − 1, ∂/∂p = 2pᵀ, λ ∂² = 2λ I.
        for i in range(self.nbody_norm.shape[0]):
            k = self.nbody_norm[i]
            row = self.norm_row[i]
            s = self.bstart[k]
            c = -1.0
            for j in range(4):
                c = c + q[s + 3 + j] * q[s + 3 + j]
                self.Jb[row, 3 + j] = 2 * q[s + 3 + j]
            self.phi[row] = c
            if tangent:
                for j in range(4):
                    self._corner(s - self.n + 3 + j, s - self.n + 3 + j, 2 * lam[row])
        # Φ_qᵀ λ into the residual; β′Φ_q into W and the corner.
        for row in range(self.m):
            e = self.rel[row]
            s = self.bstart[self.rbody[row]]
            nbk = self.bsize[self.rbody[row]]
            if e >= 0:
                for j in range(48):
                    ci = self.red[e, j]
                    if ci >= 0:
                        self.r[ci] += self.Jp[row, j] * lam[row]
                        if tangent:
                            self.W[(self.nb + row) * self.n + ci] += bp * self.Jp[row, j]
            for j in range(nbk):
                self.r[s + j] += self.Jb[row, j] * lam[row]
                if tangent:
                    self._corner(s - self.n + j, self.nb + row, bp * self.Jb[row, j])
                    self._corner(self.nb + row, s - self.n + j, bp * self.Jb[row, j])

    cdef inline void _corner(self, Py_ssize_t i, Py_ssize_t j, double value) noexcept nogil:
        self.Cc[j * self.nw + i] += value      # column-major, as LAPACK

    cdef void _joint_hessian(self, Py_ssize_t k, const double* Hx, int nx, int nbk, double* Hq) noexcept nogil:
        """Hq = Tᵀ Hx T for T = diag(B (9 × 48), I): the joint's Hessian in (element, body) coordinates."""
        cdef double BH[48 * 16]
        cdef int i, j, a, nq = 48 + nbk
        cdef double c
        for i in range(48):                      # BH = Bᵀ Hx[:9, :]
            for j in range(nx):
                c = 0.0
                for a in range(9):
                    c = c + self.jB[k, a, i] * Hx[a * nx + j]
                BH[i * nx + j] = c
        for i in range(48):
            for j in range(48):
                c = 0.0
                for a in range(9):
                    c = c + BH[i * nx + a] * self.jB[k, a, j]
                Hq[i * nq + j] = c
            for j in range(nbk):
                Hq[i * nq + 48 + j] = BH[i * nx + 9 + j]
                Hq[(48 + j) * nq + i] = BH[i * nx + 9 + j]
        for i in range(nbk):
            for j in range(nbk):
                Hq[(48 + i) * nq + 48 + j] = Hx[(9 + i) * nx + 9 + j]

    # ------------------------------------------------------------------ residual
    cdef void _residual(self, const double* q, const double* v, const double* acc, const double* lam,
                        double load, bint tangent, bint exact, double bp, double gp) noexcept nogil:
        cdef Py_ssize_t i, k
        cdef double wmax = 0.0, gnorm
        self.power = self._plate(q, v, acc, tangent, exact, bp, gp)
        for i in range(self.n):
            self.r[i] = self.rQ[i] + self.rM[i] + self.rD[i] - load * self.F[i]
        if self.nw:
            self._border(q, v, acc, lam, load, tangent, bp, gp)
        # Force scales: the applied loads (with the bodies' weights), and this iterate's.
        self.external = 0.0
        for i in range(self.n):
            self.external += (load * self.F[i]) ** 2
        self.external = sqrt(self.external)
        gnorm = sqrt(self.g[0] ** 2 + self.g[1] ** 2 + self.g[2] ** 2)
        for k in range(self.nbodies):
            wmax = max(wmax, load * self.bmass[k] * gnorm)
        self.scale = max(max(self.external, _norm(&self.rQ[0], self.n)), _norm(&self.rM[0], self.n))
        self.scale = max(max(self.scale, wmax), 1e-300)
        self.external = max(self.external, wmax)
        self.res_norm = _norm(&self.r[0], self.N)
        self.cons = _norm(&self.phi[0], self.m) if self.m else 0.0

    def residual(self, double[::1] q, double[::1] v, double[::1] acc, double[::1] lam, double load=1.0,
                 bint tangent=False, double bp=0.0, double gp=0.0, bint exact=True):
        """(r, phi) at (q, v, q̈, λ): a check of the compiled residual against the Python one
        (with `tangent`, the Newton matrix is made too: exact, or with modified Newton's rule)."""
        if tangent:
            self.have_factor = False        # the border is overwritten: the factor no longer matches it
        self._residual(&q[0], &v[0], &acc[0], &lam[0] if self.m else NULL, load, tangent, exact, bp, gp)
        return np.array(self.r), np.array(self.phi[:self.m])

    def newton_matrix(self, double[::1] q, double[::1] v, double[::1] acc, double[::1] lam, double bp,
                      double gp, bint exact=True):
        """(plate block values in the storage, W (n × nw), C (nw × nw)) of the Newton matrix at
        (q, v, q̈, λ), for checks against the Python assembly (StorageMap.to_dense)."""
        self.have_factor = False            # the border is overwritten: the factor no longer matches it
        self._residual(&q[0], &v[0], &acc[0], &lam[0] if self.m else NULL, 1.0, True, exact, bp, gp)
        if self.halves:
            self._assemble_s()
        n, nw = self.n, self.nw
        return (np.array(self.S), np.array(self.W[:n * nw]).reshape(nw, n).T,
                np.array(self.Cc[:nw * nw]).reshape(nw, nw).T)

    def solve_newton(self, double[::1] q, double[::1] v, double[::1] acc, double[::1] lam, double bp,
                     double gp, const double[::1] b):
        """x with A x = b for the Newton matrix A at (q, v, q̈, λ) (plate and border), through the
        factor a step would use, for checks of the factorisations and solves."""
        cdef double[::1] x = np.array(b, dtype=float)
        cdef int failed
        self.have_factor = False
        self._residual(&q[0], &v[0], &acc[0], &lam[0] if self.m else NULL, 1.0, True, True, bp, gp)
        with nogil:
            failed = self._factorize()
        self._raise_pending()
        if failed:
            raise np.linalg.LinAlgError(f"{self.storage} factorisation failed")
        self.rotated = False
        self._solve(&x[0])
        return np.asarray(x)

    def energies(self, const double[::1] u, const double[::1] v):
        """(kinetic, strain, external) energy at (u, v): the plate's ½ vᵀMv, Σ ∫∫ W and −Fᵀ(u − u0),
        and each body's ½ m|ṙ|² + ½ ω'ᵀJω' and −m gᵀ(r − r0). A row of output is written every
        step, and these sums in Python cost as much as a residual."""
        cdef double out[3]
        if u.shape[0] != self.N or v.shape[0] != self.N:
            raise ValueError(f"energies: expected {self.N} coordinates, got {u.shape[0]} and {v.shape[0]}")
        self._energies(&u[0], &v[0], out)
        return out[0], out[1], out[2]

    cdef void _energies(self, const double* u, const double* v, double* out) noexcept nogil:
        """(kinetic, strain, external) energy at (u, v) into out (see energies)."""
        cdef Py_ssize_t e, i, k, s
        cdef double kinetic = 0.0, strain = 0.0, external = 0.0, U, T
        cdef double Mv[48]
        cdef double A[9]
        self._gather(u, v, v)
        for e in range(self.ne):
            self.element(&self.E[e, 0], &self.ta[0, 0, 0], &self.wa[0], self.n1g, &self.tb[0, 0, 0], &self.wb[0],
                         self.n2g, &self.params[0], 0, &U, NULL, NULL)
            strain += U
            self._mass_times(&self.Ve[e, 0], Mv)
            for i in range(48):
                kinetic += 0.5 * self.Ve[e, i] * Mv[i]
        for i in range(self.n):
            external -= self.F[i] * (u[i] - self.u0[i])
        for k in range(self.nbodies):
            s = self.bstart[k]
            self.frame[self.bkind[k]](&u[s + 3], &v[s + 3], &self.binertia[k, 0], A, &T)
            kinetic += T
            for i in range(3):
                kinetic += 0.5 * self.bmass[k] * v[s + i] * v[s + i]
                external -= self.bmass[k] * self.g[i] * (u[s + i] - self.bposition[k, i])
        out[0], out[1], out[2] = kinetic, strain, external

    def damping_power(self, double[::1] u, double[::1] v):
        """Q_dᵀ v of the plate at (u, v)."""
        return self._damping_power(&u[0], &v[0])

    cdef double _damping_power(self, const double* u, const double* v) noexcept nogil:
        cdef Py_ssize_t e, i
        cdef double Qd[48]
        cdef double p = 0.0
        self._gather(u, v, v)       # (the accelerations gathered are not used)
        for e in range(self.ne):
            self._damping(e, Qd)
            for i in range(48):
                if self.red[e, i] >= 0:
                    p += Qd[i] * v[self.red[e, i]]
        return p

    # ------------------------------------------------------------------ linear algebra
    cdef int _factorize(self) noexcept nogil:
        """Factorise the plate block, then the Schur complement of the border. 0, or 1 when singular."""
        cdef int n = self.n, info = 0, kd = self.kd, ldab = self.ldab, nw = self.nw, one = 1, ldc = self.ldc
        cdef int sld = self.sld, s0 = self.s0
        cdef char uplo = b'U'
        cdef Py_ssize_t i, j, k
        cdef double c
        if self.kind == 2:
            with gil:
                try:
                    self.solve_sparse = self.factorize_sparse(np.asarray(self.S))
                except (RuntimeError, np.linalg.LinAlgError, ValueError):
                    return 1
                except BaseException as err:    # noqa: BLE001 (raised by step() once the GIL is back)
                    self.pending = err
                    return 2
        else:
            self.chol = True
            if self.kind == 0:
                memcpy(&self.fac[0], &self.S[0], self.S.shape[0] * sizeof(double))
                dpotrf(&uplo, &n, &self.fac[0], &n, &info)
            else:
                # Cholesky's band is stored compactly (kd + 1 rows a column, not the 3kd + 1 of
                # a general band's storage, which leaves room for LU): a third of the memory the
                # solves sweep. BLOCK − 1 zero rows above it (NARROW_BLOCK − 1 on narrow bands) let the
                # factorisation take each block's rows as one dense matrix.
                # A wide band's factor is single precision: it is a preconditioner of Newton's
                # iteration, which its round-off (|I − P⁻¹S| ≈ 3e-4 at 32 × 16) slows no more
                # than a step's staleness does (0.1–0.3), and its solves sweep half the memory
                # (they are memory-bound there) and factorise at twice the rate.
                if self.halves:         # (the matrix is there already: _plate)
                    info = _halves_cholesky(&self.fac32[0], ldc, self.pad, n, self.halves, kd,
                                            &self.block_scratch[0], &self.inv32[0], &self.work32[0], self.nthreads)
                elif self.single:       # (the pad rows: zeros since allocation, never written)
                    for j in range(n):
                        for i in range(kd + 1):
                            self.fac32[self.pad + i + j * ldc] = <float> self.S[s0 + i + j * sld]
                    info = _band_cholesky(&self.fac32[self.pad + kd], ldc - 1, n, kd, self.pad + 1,
                                          &self.block_scratch[0], &self.inv32[0], &self.work32[0], self.nthreads,
                                          0, n)
                else:                   # (likewise, in double)
                    for j in range(n):
                        memcpy(&self.fac64[self.pad + j * ldc], &self.S[s0 + j * sld],
                               (kd + 1) * sizeof(double))
                    info = _band_cholesky(&self.fac64[self.pad + kd], ldc - 1, n, kd, self.pad + 1,
                                          &self.block_scratch[0], &self.inv_d[0], &self.work_d[0], self.nthreads,
                                          0, n)
            if info != 0:           # not positive definite: LU of the same matrix
                self.chol = False
                if self.halves:
                    self._assemble_s()
                if self.kind == 1 and self._lu_storage():
                    return 2
                if self.kind == 1 and sld != ldab:
                    self._full_band()
                else:
                    memcpy(&self.fac[0], &self.S[0], self.S.shape[0] * sizeof(double))
                if self.kind == 0:
                    dgetrf(&n, &n, &self.fac[0], &n, &self.ipiv[0], &info)
                else:
                    dgbtrf(&n, &n, &kd, &kd, &self.fac[0], &ldab, &self.ipiv[0], &info)
                if info != 0:
                    return 1
        return self._factorize_border() if nw else 0

    cdef int _lu_storage(self) noexcept nogil:
        """A band's LU storage, allocated when first needed (1.9 GB at 128 × 64): 0, or 2 when
        there is no memory for it (the MemoryError is raised by step())."""
        if self.fac.shape[0] >= self.n * self.ldab:
            return 0
        with gil:
            try:
                self.fac = np.zeros(self.n * self.ldab)
            except MemoryError as err:
                self.pending = err
                return 2
        return 0

    cdef void _full_band(self) noexcept nogil:
        """LU's general band in fac from the upper triangle S holds: each entry above the
        diagonal also in its mirror place below it."""
        cdef Py_ssize_t i, j, kd = self.kd, ldab = self.ldab, sld = self.sld
        cdef double x
        memset(&self.fac[0], 0, self.fac.shape[0] * sizeof(double))
        for j in range(self.n):
            for i in range(max(0, kd - j), kd + 1):     # row j − kd + i, column j
                x = self.S[i + j * sld]
                self.fac[kd + i + j * ldab] = x
                self.fac[2 * kd + (kd - i) + (j - kd + i) * ldab] = x

    cdef int _factorize_border(self) noexcept nogil:
        """The Schur complement Σ = C − Wᵀ A⁻¹ W of the border, with the plate block's factor.
        0, or 1 when singular."""
        cdef int n = self.n, nw = self.nw, info = 0
        cdef Py_ssize_t i, j, k
        cdef double c
        self.half = self.chol and self.kind != 2
        if self.half:
            self._half_border()
        else:
            memcpy(&self.Y[0], &self.W[0], n * nw * sizeof(double))
            self._solve_plate(&self.Y[0], nw)
            for j in range(nw):              # Σ = C − Wᵀ A⁻¹ W
                for i in range(nw):
                    c = 0.0
                    for k in range(n):
                        c = c + self.W[i * n + k] * self.Y[j * n + k]
                    self.Sig[j * nw + i] = self.Cc[j * nw + i] - c
        dgetrf(&nw, &nw, &self.Sig[0], &nw, &self.sipiv[0], &info)
        return 1 if info != 0 else 0

    cdef void _half_border(self) noexcept nogil:
        """With A = UᵀU: Z = U⁻ᵀW into Y and Σ = C − ZᵀZ. The border's plate rows are one joint
        element's, at the end of the band's order, so Z is zero above their first row r0 and the
        forward substitution runs over the last rows only (A⁻¹W would cost two full solves a column)."""
        cdef int n = self.n, nw = self.nw, kd = self.kd, ldc = self.ldc, info = 0, nn
        cdef char uplo = b'U'
        cdef char trans = b'T'
        cdef char diag = b'N'
        cdef Py_ssize_t i, j, p, r0 = n
        cdef double c
        if self.halves:                 # (the rows are the right half's: Z is zero in the left one's)
            self._halves_border()
            return
        for p in range(n):
            for i in range(nw):
                if self.W[i * n + self.perm[p]] != 0.0:
                    r0 = p
                    break
            if r0 < n:
                break
        self.ny, self.y0, self.y1 = n, r0, n
        nn = n - r0
        for i in range(nw):
            for p in range(n):
                self.Y[i * n + p] = self.W[i * n + self.perm[p]] if p >= r0 else 0.0
        if nn > 0:
            if self.kind == 0:
                dtrtrs(&uplo, &trans, &diag, &nn, &nw, &self.fac[r0 + r0 * n], &n, &self.Y[r0], &n, &info)
            elif self.single:               # (U's rows and columns from r0 on: a band like U)
                for i in range(nw):
                    for p in range(nn):
                        self.tmp32[p] = <float> self.Y[i * n + r0 + p]
                    _forward(&self.fac32[self.pad + kd + r0 * ldc], ldc - 1, 0, nn, kd, &self.tmp32[0])
                    for p in range(nn):
                        self.Y[i * n + r0 + p] = self.tmp32[p]
            else:
                for i in range(nw):
                    _forward(&self.fac64[self.pad + kd + r0 * ldc], ldc - 1, 0, nn, kd, &self.Y[i * n + r0])
        self._border_schur()

    cdef void _halves_border(self) noexcept nogil:
        """_half_border by halves: Z = U⁻ᵀW over the right half, its columns in two groups on
        two threads (each group's sweep reads the half's factor once), then the separator's."""
        cdef Py_ssize_t i, j, p, part, n = self.n, kd = self.kd, m = self.halves, nl = m + kd, nr = n - m
        cdef Py_ssize_t ny = n + kd, nw = self.nw, half = (nw + 1) // 2
        cdef float* x
        cdef const float* Ur = &self.fac32[nl * self.ldc + self.pad + kd]
        self.ny, self.y0, self.y1 = ny, m, n        # (the separator's rows, then the right half's own)
        for i in range(nw):
            self._into_halves(&self.W[i * n], &self.tmp32[i * ny])
        for part in prange(2, num_threads=min(self.nthreads, 2), schedule="static"):
            _forward_many(Ur, self.ldc - 1, nr, kd, &self.tmp32[part * half * ny + nl], ny,
                          (nw - half) if part else half)
        for i in range(nw):
            x = &self.tmp32[i * ny]
            for j in range(kd):
                x[m + j] += x[nl + nr - 1 - j]
            _forward(&self.fac32[self.pad + kd], self.ldc - 1, m, nl, kd, x)
            for p in range(ny):
                self.Y[i * ny + p] = x[p] if m <= p < n else 0.0
        self._border_schur()

    cdef void _border_schur(self) noexcept nogil:
        """Σ = C − ZᵀZ over Z's rows y0 ≤ p < y1."""
        cdef Py_ssize_t i, j, p, nw = self.nw, ny = self.ny
        cdef double c
        for j in range(nw):
            for i in range(nw):
                c = 0.0
                for p in range(self.y0, self.y1):
                    c = c + self.Y[i * ny + p] * self.Y[j * ny + p]
                self.Sig[j * nw + i] = self.Cc[j * nw + i] - c

    cdef void _into_halves(self, const double* x, float* y) noexcept nogil:
        """x (the unknowns' order) into the halves' layout y (n + kd values; the right half's
        separator places zero)."""
        cdef Py_ssize_t i, n = self.n, nl = self.halves + self.kd, nR = self.n - nl
        for i in range(nl):
            y[i] = <float> x[self.perm[i]]
        for i in range(n - self.halves):
            y[nl + i] = <float> x[self.perm[n - 1 - i]] if i < nR else 0.0

    cdef void _out_of_halves(self, const float* y, double* x) noexcept nogil:
        cdef Py_ssize_t i, n = self.n, nl = self.halves + self.kd, nR = self.n - nl
        for i in range(nl):
            x[self.perm[i]] = y[i]
        for i in range(nR):
            x[self.perm[n - 1 - i]] = y[nl + i]

    cdef void _triangular(self, double* b, char trans) noexcept nogil:
        """b = U⁻ᵀb (trans 'T') or U⁻¹b ('N') for the plate block's Cholesky factor, b in its order."""
        cdef int n = self.n, kd = self.kd, ldab = self.ldab, info = 0, one = 1
        cdef char uplo = b'U'
        cdef char diag = b'N'
        if self.kind == 0:
            dtrtrs(&uplo, &trans, &diag, &n, &one, &self.fac[0], &n, b, &n, &info)
        elif self.single:
            self._single_solve(b, trans)
        elif trans == b'T':
            _forward(&self.fac64[self.pad + self.kd], self.ldc - 1, 0, self.n, self.kd, b)
        else:
            _backward(&self.fac64[self.pad + self.kd], self.ldc - 1, 0, self.n, self.kd, b)

    # A wide band's single-precision factor: U(i, j) at fac32[pad + kd + i + j·(ldc − 1)], a
    # dense matrix of leading dimension ldc − 1 as in dpbtrf's layout.
    cdef void _single_solve(self, double* b, char trans) noexcept nogil:
        """b = U⁻ᵀ b (trans 'T') or U⁻¹ b ('N') through the single-precision factor."""
        cdef Py_ssize_t i
        cdef float* x = &self.tmp32[0]
        cdef const float* U = &self.fac32[self.pad + self.kd]
        for i in range(self.n):
            x[i] = <float> b[i]
        if trans == b'T':
            _forward(U, self.ldc - 1, 0, self.n, self.kd, x)
        else:
            _backward(U, self.ldc - 1, 0, self.n, self.kd, x)
        for i in range(self.n):
            b[i] = x[i]

    cdef void _solve_half(self, double* x) noexcept nogil:
        """The bordered system in place through Z = U⁻ᵀW: y = U⁻ᵀf, Σz = g − Zᵀy, x = U⁻¹(y − Zz)."""
        cdef Py_ssize_t p, n = self.n, kd = self.kd
        cdef double* t = &self.tmp[0]
        cdef float* y = &self.tmp32[0]
        if self.halves:
            self._into_halves(x, y)
            _halves_sweep(&self.fac32[0], self.ldc, self.pad, n, self.halves, kd, y, self.nthreads, False)
            _border_step(y, &self.Y[0], self.ny, self.y0, self.y1, self.nw, x + n, &self.Sig[0], &self.sipiv[0])
            _halves_sweep(&self.fac32[0], self.ldc, self.pad, n, self.halves, kd, y, self.nthreads, True)
            self._out_of_halves(y, x)
            return
        for p in range(n):
            t[p] = x[self.perm[p]]
        self._triangular(t, b'T')
        _border_step(t, &self.Y[0], self.ny, self.y0, self.y1, self.nw, x + n, &self.Sig[0], &self.sipiv[0])
        self._triangular(t, b'N')
        for p in range(n):
            x[self.perm[p]] = t[p]

    cdef void _solve_plate(self, double* b, int nrhs) noexcept nogil:
        """A⁻¹ b in place, b being n × nrhs, column-major."""
        cdef int n = self.n, info = 0, kd = self.kd, ldab = self.ldab, one_ = 1
        cdef char uplo = b'U'
        cdef char trans = b'N'
        cdef Py_ssize_t i, c, back
        cdef double[::1] col
        if self.kind == 2:
            with gil:
                try:
                    for c in range(nrhs):
                        col = np.ascontiguousarray(self.solve_sparse(np.asarray(<double[:n]> (b + c * n))))
                        memcpy(b + c * n, &col[0], n * sizeof(double))
                except BaseException as err:    # noqa: BLE001 (raised by step(); the iteration stops)
                    self.pending = err
                    for i in range(n * nrhs):
                        b[i] = float("nan")
            return
        if self.kind == 0:
            if self.chol:
                dpotrs(&uplo, &n, &nrhs, &self.fac[0], &n, b, &n, &info)
            else:
                dgetrs(&trans, &n, &nrhs, &self.fac[0], &n, &self.ipiv[0], b, &n, &info)
            return
        if self.chol and self.halves:
            for c in range(nrhs):
                self._into_halves(b + c * n, &self.tmp32[0])
                for back in range(2):
                    _halves_sweep(&self.fac32[0], self.ldc, self.pad, n, self.halves, kd, &self.tmp32[0],
                                  self.nthreads, back)
                self._out_of_halves(&self.tmp32[0], b + c * n)
            return
        for c in range(nrhs):               # into the band's order, all columns at once
            for i in range(n):
                self.tmp[c * n + i] = b[c * n + self.perm[i]]
        if self.chol:
            for c in range(nrhs):
                self._triangular(&self.tmp[c * n], b'T')
                self._triangular(&self.tmp[c * n], b'N')
        else:
            dgbtrs(&trans, &n, &kd, &kd, &nrhs, &self.fac[0], &ldab, &self.ipiv[0], &self.tmp[0], &n, &info)
        for c in range(nrhs):
            for i in range(n):
                b[c * n + self.perm[i]] = self.tmp[c * n + i]

    cdef void _solve(self, double* x) noexcept nogil:
        """The bordered system in place: x = (plate part n, border part nw). A matrix carried
        over from earlier steps is turned with the nodes, P = R̂ S R̂ᵀ: a thin plate's membrane
        stiffness turns with it, and an unturned one is useless after a step of fast rotation."""
        if self.rotated:
            self._rotate(x, True)
        self._solve_bordered(x)
        if self.rotated:
            self._rotate(x, False)

    cdef void _solve_bordered(self, double* x) noexcept nogil:
        cdef int n = self.n, nw = self.nw, one = 1, info = 0
        cdef char trans = b'N'
        cdef Py_ssize_t i, k
        cdef double c
        if nw and self.half:
            self._solve_half(x)
            return
        self._solve_plate(x, 1)
        if not nw:
            return
        for i in range(nw):                 # z = Σ⁻¹ (g − Wᵀ A⁻¹ f)
            c = 0.0
            for k in range(n):
                c = c + self.W[i * n + k] * x[k]
            x[n + i] -= c
        dgetrs(&trans, &nw, &one, &self.Sig[0], &nw, &self.sipiv[0], x + n, &nw, &info)
        for i in range(nw):                 # x = A⁻¹ f − A⁻¹ W z
            c = x[n + i]
            for k in range(n):
                x[k] -= self.Y[i * n + k] * c

    # ------------------------------------------------------------------ turning a reused matrix
    cdef void _frames(self, const double* u, double[:, ::1] T) noexcept nogil:
        """Each node's orthonormal frame [e1 e2 e3] (columns; row-major): e1 along r_,1, e3
        along r_,1 × r_,2."""
        cdef Py_ssize_t k, i
        cdef long p
        cdef double r1[3]
        cdef double r2[3]
        cdef double e2[3]
        cdef double e3[3]
        cdef double c
        for k in range(self.nodes.shape[0]):
            for i in range(3):
                p = self.nodes[k, 1]
                r1[i] = u[p + i] if p >= 0 else self.nx0[k, 3 + i]
                p = self.nodes[k, 2]
                r2[i] = u[p + i] if p >= 0 else self.nx0[k, 6 + i]
            e3[0] = r1[1] * r2[2] - r1[2] * r2[1]
            e3[1] = r1[2] * r2[0] - r1[0] * r2[2]
            e3[2] = r1[0] * r2[1] - r1[1] * r2[0]
            c = sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2])
            for i in range(3):
                r1[i] = r1[i] / c
            c = sqrt(e3[0] * e3[0] + e3[1] * e3[1] + e3[2] * e3[2])
            for i in range(3):
                e3[i] = e3[i] / c
            e2[0] = e3[1] * r1[2] - e3[2] * r1[1]
            e2[1] = e3[2] * r1[0] - e3[0] * r1[2]
            e2[2] = e3[0] * r1[1] - e3[1] * r1[0]
            for i in range(3):
                T[k, 3 * i] = r1[i]
                T[k, 3 * i + 1] = e2[i]
                T[k, 3 * i + 2] = e3[i]

    cdef void _turn(self, const double* u) noexcept nogil:
        """This step's nodal rotations from the matrix's frames: R = T Trefᵀ."""
        cdef Py_ssize_t k, i, j, l
        cdef double c
        self._frames(u, self.Tnow)
        for k in range(self.nodes.shape[0]):
            for i in range(3):
                for j in range(3):
                    c = 0.0
                    for l in range(3):
                        c = c + self.Tnow[k, 3 * i + l] * self.Tref[k, 3 * j + l]
                    self.Rn[k, 3 * i + j] = c

    cdef void _rotate(self, double* x, bint transpose) noexcept nogil:
        """The plate's vectors in x turned by their nodes' rotations (or back, `transpose`)."""
        cdef Py_ssize_t k, t, i
        cdef long p
        cdef double y[3]
        for k in range(self.nodes.shape[0]):
            for t in range(4):
                p = self.nodes[k, t]
                if p < 0:
                    continue
                for i in range(3):
                    if transpose:
                        y[i] = self.Rn[k, i] * x[p] + self.Rn[k, 3 + i] * x[p + 1] + self.Rn[k, 6 + i] * x[p + 2]
                    else:
                        y[i] = (self.Rn[k, 3 * i] * x[p] + self.Rn[k, 3 * i + 1] * x[p + 1]
                                + self.Rn[k, 3 * i + 2] * x[p + 2])
                x[p] = y[0]
                x[p + 1] = y[1]
                x[p + 2] = y[2]

    # ------------------------------------------------------------------ Anderson acceleration
    cdef inline void _forget(self) noexcept nogil:
        """Start a new history: the matrix (and so the fixed-point map) changed, or an iterate was taken back."""
        self.nhist = 0
        self.hnext = 0
        self.have_prev = False

    cdef void _accelerate(self, double* x) noexcept nogil:
        """Turn the reused matrix's raw increment x (= F_k) into Anderson's (type II, Walker & Ni 2011):
        y_{k+1} = y_k + F_k − (ΔY + ΔF) γ with γ the least-squares fit of F_k by the last
        differences ΔF in the metre-weighted norm of the coordinates. A modified-Newton iteration
        converges linearly at the rate of its slowest error modes (here the plate's membrane
        stiffness turned by the rotation since the matrix was made); this removes them from the
        few increments already taken, at no extra residual. γ solves the normal equations, whose
        Gram matrix gains one row an iteration (a QR of the history costs more than the step
        saves on small meshes); a history they cannot resolve is cut to its newest column."""
        cdef int N = self.N, nx = self.N + self.m, k, i, j, c
        cdef double g
        cdef double L[25]
        cdef double b[5]
        if self.have_prev:
            k = self.hnext
            for i in range(nx):
                self.dF[k, i] = x[i] - self.Fprev[i]
                self.dY[k, i] = self.Dprev[i]
            self.hnext = (k + 1) % ANDERSON
            self.nhist = min(self.nhist + 1, ANDERSON)
            for j in range(self.nhist):
                g = 0.0
                for i in range(N):
                    g = g + self.weights[i] * self.weights[i] * self.dF[k, i] * self.dF[j, i]
                self.G[k, j] = g
                self.G[j, k] = g
        for i in range(nx):
            self.Fprev[i] = x[i]
        c = self.nhist
        if c > 0:
            for j in range(c):
                g = 0.0
                for i in range(N):
                    g = g + self.weights[i] * self.weights[i] * self.dF[j, i] * x[i]
                b[j] = g
            if not self._cholesky_solve(c, L, b):
                k = (self.hnext + ANDERSON - 1) % ANDERSON       # the newest column alone
                for j in range(c):
                    b[j] = b[k] / self.G[k, k] if j == k and self.G[k, k] > 0 else 0.0
            for j in range(c):
                g = b[j]
                if g != 0.0 and isfinite(g):
                    for i in range(nx):
                        x[i] -= g * (self.dY[j, i] + self.dF[j, i])
            self.accelerated += 1
        for i in range(nx):
            self.Dprev[i] = x[i]
        self.have_prev = True

    cdef bint _cholesky_solve(self, int c, double* L, double* b) noexcept nogil:
        """b = G⁻¹b for the history's c × c Gram matrix; False where G is not safely positive."""
        cdef int i, j, k
        cdef double d, top = 0.0
        for i in range(c):
            top = max(top, self.G[i, i])
        if not top > 0:
            return False
        for i in range(c):
            for j in range(i + 1):
                d = self.G[i, j] + (1e-12 * top if i == j else 0.0)
                for k in range(j):
                    d = d - L[i * c + k] * L[j * c + k]
                if i == j:
                    if not d > 1e-10 * top:
                        return False
                    L[i * c + i] = sqrt(d)
                else:
                    L[i * c + j] = d / L[j * c + j]
        for i in range(c):                      # L y = b, then Lᵀ γ = y
            d = b[i]
            for k in range(i):
                d = d - L[i * c + k] * b[k]
            b[i] = d / L[i * c + i]
        for i in range(c - 1, -1, -1):
            d = b[i]
            for k in range(i + 1, c):
                d = d - L[k * c + i] * b[k]
            b[i] = d / L[i * c + i]
        return True

    # ------------------------------------------------------------------ one step
    cdef bint _worth_refreshing(self, double dn, double lim, double theta) noexcept nogil:
        """Whether a new matrix is cheaper than going on with this one: the iterates this one still
        needs at its contraction θ (< 1, as the convergence test takes it) against those of a new
        one (a refresh's cost in plain iterates, and two more)."""
        cdef double target = lim * (1 - theta) / theta          # the increment that passes the test
        if dn <= target:
            return False
        return log(target / dn) / log(theta) > 2 + self.refresh_iterates

    cdef double _size(self, const double* du) noexcept nogil:
        """|du| in metres: each coordinate times the length that turns it into a displacement."""
        return _weighted_norm(du, &self.weights[0], self.N)

    cdef int _converged(self, int iterations) noexcept nogil:
        self.iterations += iterations
        self.last_iterations = iterations
        return S_CONVERGED

    cdef void _take(self, const double* x, double[::1] u, double[::1] v, double[::1] acc, double[::1] a,
                    double[::1] lam, double gp, double bp, double ca) noexcept nogil:
        """The iterate moved by the increment x (and the multipliers by x's last m entries)."""
        cdef Py_ssize_t i
        for i in range(self.N):
            u[i] += x[i]
            v[i] += gp * x[i]
            acc[i] += bp * x[i]
            a[i] += ca * x[i]
        for i in range(self.m):
            lam[i] += bp * x[self.N + i]

    cdef void _save(self, double[::1] u, double[::1] v, double[::1] acc, double[::1] a,
                    double[::1] lam) noexcept nogil:
        cdef Py_ssize_t N = self.N
        memcpy(&self.saved[0], &u[0], N * sizeof(double))
        memcpy(&self.saved[N], &v[0], N * sizeof(double))
        memcpy(&self.saved[2 * N], &acc[0], N * sizeof(double))
        memcpy(&self.saved[3 * N], &a[0], N * sizeof(double))
        if self.m:
            memcpy(&self.saved[4 * N], &lam[0], self.m * sizeof(double))

    cdef void _restore(self, double[::1] u, double[::1] v, double[::1] acc, double[::1] a,
                       double[::1] lam) noexcept nogil:
        cdef Py_ssize_t N = self.N
        memcpy(&u[0], &self.saved[0], N * sizeof(double))
        memcpy(&v[0], &self.saved[N], N * sizeof(double))
        memcpy(&acc[0], &self.saved[2 * N], N * sizeof(double))
        memcpy(&a[0], &self.saved[3 * N], N * sizeof(double))
        if self.m:
            memcpy(&lam[0], &self.saved[4 * N], self.m * sizeof(double))

    def step(self, const double[::1] u0, const double[::1] v0, const double[::1] acc0, const double[::1] a0,
             const double[::1] lam0, double[::1] u, double[::1] v, double[::1] acc, double[::1] a,
             double[::1] lam, double h, double am, double af, double gamma, double beta, bint full,
             double tol, int max_iter, double length, double scale_prev, double max_rate, double share=0.0,
             double cap=0.0):
        """One generalized-α step from (u0, v0, acc0, a0, lam0) into (u, v, acc, a, lam).

        Newton stops within tol·length of the step's solution; with `share` > 0, within that
        share of the step's truncation error instead, estimated from the iterate, but never
        further than cap·length nor nearer than tol·length (ancf.dynamic.Integrator).

        Returns (outcome, iterations); the last iterate's residual norm, constraint norm, force
        scale and damping power are attributes. Without `full` the factorised Newton matrix is
        kept across iterations and steps (turned with the nodes), and refreshed when it
        contracts slower than `max_rate` twice, its increments grow, the iterates it still needs
        cost more than a new one, an increment makes the residual grow, or the step size changes.
        An exception of the sparse factoriser (or Ctrl-C while it runs) is raised here.
        """
        cdef bint tracing = self.trace is not None
        cdef int status
        with nogil:
            status = self._iterate(u0, v0, acc0, a0, lam0, u, v, acc, a, lam, h, am, af, gamma, beta, full, tol,
                                   max_iter, length, scale_prev, max_rate, share, max(cap, tol), tracing)
        self._raise_pending()
        return status, self.last_iterations

    def _raise_pending(self):
        """Raise an exception of the sparse factoriser (or Ctrl-C in it) kept while the GIL was off."""
        if self.pending is not None:
            err, self.pending = self.pending, None
            self.have_factor = False
            raise err

    def steps(self, double[:, ::1] work, int count, double t, double h, long first, long every,
              double[:, ::1] rows, double dissipated, double power, double scale,
              double am, double af, double gamma, double beta, bint full, double tol, int max_iter,
              double length, double max_rate, double share, double cap,
              const int[::1] pptr, const int[::1] pcols, const double[::1] pvals, const double[::1] poffset,
              control=None, double[:, ::1] states=None, long frame_every=0, long[::1] row_steps=None):
        """Up to `count` steps of h (step() each) from t and the state in work[0] (u, v, acc, a, λ
        one after the other), the new states in work's two rows in turn, without Python between
        them: the small models' steps cost less than the Python around each.

        A step whose number (first, first + 1, …) is a multiple of `every` or of `frame_every`
        (its VTK frames', made from its row's state) adds a row to `rows`: t, the output points' positions (P q + poffset, P in CSR
        as pptr, pcols, pvals), the energies (kinetic, strain, external, dissipated, total) and the bodies'
        centres of mass, as ancf.output.Recorder writes them; with `states`, that step's u and v
        (one row of 2N numbers a row of `rows`, for the fields); with `row_steps`, its number.
        The dissipated energy, the damping
        power and the force scale are carried from step to step as ancf.dynamic does.

        control = (t_end, accept, positions, weight, redo): error-controlled steps of
        min(h, t_end − t) up to t_end (whose step has a row too), each with the local error
        h²·weight·max|Δq̈| over the positions (ancf.dynamic.StepControl); a step whose error is
        at most `redo` is accepted and h = accept(error, h) is the next one's, else the batch
        stops before it (REJECTED) and the controller redoes it.

        Stops at the first step that does not converge. Returns (steps done, outcome of the last
        step tried, the row of work with the last converged state, rows written, its t, dissipated,
        power, scale, the converged steps' iterations, the last step's, h, the last error)."""
        cdef Py_ssize_t N = self.N, m = self.m, np_ = poffset.shape[0]
        cdef Py_ssize_t i, j, b, c, r = 0, width = 1 + np_ + 5 + 3 * self.nbodies
        cdef int k, status = S_CONVERGED, cur = 0, done = 0
        cdef long iterations = 0
        cdef double power_new, acc_sum, en[3], hk = h, error = 0.0, change
        cdef double t_end = INFINITY, t_stop = INFINITY, weight = 0.0, redo = INFINITY
        cdef double* row
        cdef const double* q
        cdef const long[::1] positions = self.bstart[:0]
        cdef bint tracing = self.trace is not None, controlled = control is not None, final = False
        if work.shape[0] != 2 or work.shape[1] != 4 * N + m:
            raise ValueError(f"steps: work must be (2, {4 * N + m}), got ({work.shape[0]}, {work.shape[1]})")
        if (rows.shape[1] != width or pptr.shape[0] != np_ + 1 or pcols.shape[0] != pvals.shape[0]
                or pcols.shape[0] < pptr[np_] or (pcols.shape[0] and (np.min(pcols) < 0 or np.max(pcols) >= N))):
            raise ValueError("steps: the rows or the point map do not match the model")
        if states is not None and (states.shape[0] < rows.shape[0] or states.shape[1] != 2 * N):
            raise ValueError(f"steps: states must be ({rows.shape[0]}, {2 * N}) at least")
        if row_steps is not None and row_steps.shape[0] < rows.shape[0]:
            raise ValueError(f"steps: row_steps must hold {rows.shape[0]} numbers at least")
        if controlled:
            t_end, accept, positions, weight, redo = control
            t_stop = t_end * (1 - 1e-12)
        views = [(work[w, 0:N], work[w, N:2 * N], work[w, 2 * N:3 * N], work[w, 3 * N:4 * N], work[w, 4 * N:])
                 for w in range(2)]
        cdef double[::1] u0, v0, acc0, a0, lam0, u, v, acc, a, lam
        for k in range(count):
            if t >= t_stop:
                break
            hk = min(h, t_end - t) if controlled else h
            u0, v0, acc0, a0, lam0 = views[cur]
            u, v, acc, a, lam = views[1 - cur]
            with nogil:
                status = self._iterate(u0, v0, acc0, a0, lam0, u, v, acc, a, lam, hk, am, af, gamma, beta, full,
                                       tol, max_iter, length, scale, max_rate, share, max(cap, tol), tracing)
            self._raise_pending()
            if status != S_CONVERGED:
                break
            if controlled:      # (as StepControl: the largest change of a position's q̈)
                change = 0.0
                for i in range(positions.shape[0]):
                    change = max(change, fabs(acc[positions[i]] - acc0[positions[i]]))
                error = hk * hk * weight * change
                if error > redo:
                    status = S_REJECTED
                    break
                h = accept(error, hk)
            cur, done = 1 - cur, done + 1
            iterations += self.last_iterations
            t = t + hk
            power_new = self.power
            dissipated = dissipated + 0.5 * hk * (power + power_new)
            power, scale = power_new, self.scale
            final = t >= t_stop
            if ((first + k) % every != 0 and not (frame_every > 0 and (first + k) % frame_every == 0)
                    and not final):
                continue
            if r >= rows.shape[0]:
                raise ValueError("steps: more rows than `rows` holds")
            row, q = &rows[r, 0], &work[cur, 0]
            row[0] = t
            for i in range(np_):
                acc_sum = 0.0
                for j in range(pptr[i], pptr[i + 1]):
                    acc_sum += pvals[j] * q[pcols[j]]
                row[1 + i] = acc_sum + poffset[i]
            self._energies(q, &work[cur, N], en)
            c = 1 + np_
            row[c], row[c + 1], row[c + 2], row[c + 3] = en[0], en[1], en[2], dissipated
            row[c + 4] = en[0] + en[1] + en[2] + dissipated
            for b in range(self.nbodies):
                for i in range(3):
                    row[c + 5 + 3 * b + i] = q[self.bstart[b] + i]
            if states is not None:
                memcpy(&states[r, 0], q, 2 * N * sizeof(double))    # (u and v, one after the other)
            if row_steps is not None:
                row_steps[r] = first + k
            r += 1
        return done, status, cur, r, t, dissipated, power, scale, iterations, self.last_iterations, h, error

    cdef int _iterate(self, const double[::1] u0, const double[::1] v0, const double[::1] acc0,
                      const double[::1] a0, const double[::1] lam0, double[::1] u, double[::1] v,
                      double[::1] acc, double[::1] a, double[::1] lam, double h, double am, double af,
                      double gamma, double beta, bint full, double tol, int max_iter, double length,
                      double scale_prev, double max_rate, double share, double cap,
                      bint tracing) noexcept nogil:
        cdef Py_ssize_t i
        cdef int N = self.N, m = self.m, it = 0, status = S_NOT_CONVERGED, slow = 0
        cdef double bp = (1 - am) / (beta * h * h * (1 - af)), gp = gamma / (beta * h)
        cdef double previous = INFINITY, last_dn = INFINITY, dn, error, t0, t1, scale = 1.0, rate = 0.0
        cdef double th = 1.0, stiff = INFINITY
        cdef double lim = tol * length, rtol = tol, ca = (1 - af) / (1 - am) * bp
        cdef double truncation = share * fabs(beta - 1.0 / 6) * h * h   # times |Δq̈|: Zienkiewicz & Xie's estimate
        cdef bint need, reused = False, shrink
        cdef double* x = &self.rhs[0]
        cdef double* lp = &lam[0] if m else NULL
        # Predictor: q̈ and λ held; a, q and v from the generalized-α recurrences.
        for i in range(N):
            acc[i] = acc0[i]
            a[i] = (af * acc0[i] - am * a0[i] + (1 - af) * acc0[i]) / (1 - am)
            u[i] = u0[i] + h * v0[i] + h * h * ((0.5 - beta) * a0[i] + beta * a[i])
            v[i] = v0[i] + h * ((1 - gamma) * a0[i] + gamma * a[i])
        for i in range(m):
            lam[i] = lam0[i]
        if self.have_factor and self.fac_bp != bp:
            self.have_factor = False        # factorised for another step size
            self.refreshes_dt += 1
        # A matrix that needed refreshing in the last step is carried all the same: turned
        # with the nodes it usually serves (refreshing at once after such a step, as the
        # first version did, cost a factorisation in 40 % of the loaded plate's steps).
        self._forget()
        self.rotated = self.have_factor and self.corotate
        if self.rotated:
            self._turn(&u[0])            # at the predictor, for the whole step
        for it in range(1, max_iter + 1):
            need = full or not self.have_factor
            t0 = _now()
            self._residual(&u[0], &v[0], &acc[0], lp, 1.0, need, full, bp, gp)
            t1 = _now()
            self.t_assembly += t1 - t0
            # Measured against the last converged state and the applied loads, not this
            # iterate's own forces, which could be anything.
            scale = max(scale_prev, self.external)
            if tracing:
                with gil:
                    self.trace.append(("R", it, need, self.res_norm, scale))
            if reused and not self.res_norm < GROWTH * previous:
                # An increment from a reused matrix made things worse (a rotation turns the old
                # membrane stiffness against the motion): take it back, and refresh the matrix
                # where the iterate was still good. (A stiff plate's residual is dominated by its
                # membrane part, which a good matrix may leave a little larger: growth below
                # GROWTH is left to the contraction test.)
                self._restore(u, v, acc, a, lam)
                previous, last_dn = self.saved_norms[0], self.saved_norms[1]
                reused = False
                self.rollbacks += 1
                self.have_factor = False
                continue
            if not (isfinite(self.res_norm) and isfinite(self.cons)):
                status = S_NOT_FINITE
                break
            if self.res_norm <= rtol * scale and self.cons <= lim:
                return self._converged(it - 1)
            if need:
                if self._factorize():
                    self.have_factor = False
                    self.last_iterations = it
                    return S_SINGULAR           # (or an exception, which step() raises)
                self.have_factor = True
                self.fac_bp = bp
                self._frames(&u[0], self.Tref)
                self.rotated = False
                self.factorizations += 1
                t0 = _now()
                self.t_factor += t0 - t1
                t1 = t0
            for i in range(N):
                x[i] = -self.r[i]
            for i in range(m):
                x[N + i] = -bp * self.phi[i]
            self._solve(x)
            t0 = _now()
            self.t_solve += t0 - t1
            dn = self._size(x)
            if need:
                self._forget()
            if tracing:
                with gil:
                    self.trace.append(("du", it, need, dn, last_dn))
            # A reused matrix whose increments grow, or shrink slowly twice running (the first
            # increments of a step can shrink slowly while the matrix is good): refresh it here,
            # after this increment if it shrank.
            slow = slow + 1 if not need and isfinite(last_dn) and dn > max_rate * last_dn else 0
            # The contraction of a reused matrix so far, this increment's included (for the
            # refresh below and the convergence test after the update).
            shrink = not need and isfinite(last_dn) and dn < last_dn
            th = max(max(rate, dn / last_dn), THETA_MIN) if shrink else 1.0
            if not full and not need and (slow >= 2 or (slow and dn > last_dn) or it % 16 == 0
                                          or (shrink and self._worth_refreshing(dn, lim, th))):
                if reused and self.res_norm > previous:
                    # and the reused increment that led here made the residual grow: go back
                    # to where it was smaller before refreshing
                    self._restore(u, v, acc, a, lam)
                    self.rollbacks += 1
                elif shrink:
                    # A slow but contracting increment is taken: the new matrix then starts
                    # nearer the solution (the loaded plate: 3.7 % fewer iterations).
                    self._take(x, u, v, acc, a, lam, gp, bp, ca)
                self.have_factor = False
                last_dn, reused, slow = INFINITY, False, 0
                continue
            reused = not need
            if reused:
                self._save(u, v, acc, a, lam)
                self.saved_norms[0], self.saved_norms[1] = self.res_norm, last_dn
            if self.anderson and not full:
                self._accelerate(x)
            self._take(x, u, v, acc, a, lam, gp, bp, ca)
            if share > 0:       # the tolerance follows the step's truncation error, as this iterate puts it
                rtol = max(tol, min(truncation * _weighted_distance(&acc[0], &acc0[0], &self.weights[0], N) / length,
                                    cap))
                lim = rtol * length
            # A stiff plate's residual has a round-off floor far above tol·|F|: an increment
            # below tol times the plate's size is converged all the same. On a reused matrix
            # Newton converges linearly, with error |du|·θ/(1 − θ): θ is the slowest contraction
            # seen with this matrix in this step, and at least THETA_MIN (a matrix's first
            # increment takes out the predictor's error far better than the rest, and
            # accelerated increments shrink unevenly). An increment that small is not enough
            # where the matrix is stiffer than the true one in some direction: the error there
            # hardly shows in the increments, but in the residual. So the residual must also be
            # below what the first increments of this step and of each new matrix make of lim
            # (the least |r|/|du|, times lim), times 1/θ.
            if need:
                error = dn
                rate = 0.0
            elif shrink:
                rate = max(rate, dn / last_dn)
                error = dn * th / (1 - th)
            else:
                error = INFINITY
            if (it == 1 or need) and dn > 0:
                stiff = min(stiff, self.res_norm / dn)
            if error <= lim and self.cons <= lim and (need or self.res_norm * th <= stiff * lim):
                self.power = self._damping_power(&u[0], &v[0])
                return self._converged(it)
            last_dn = dn
            previous = self.res_norm
        self.have_factor = False
        self.iterations += it
        self.last_iterations = it
        return status
