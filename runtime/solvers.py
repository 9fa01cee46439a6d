"""Static (Newton with load steps), modal and shared linear-algebra pieces."""
import functools
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import reverse_cuthill_mckee

from ancf import sparse_cholesky


class SimulationError(RuntimeError):
    """A solver that could not go on: the message says where, why and what to try."""


def single_thread_blas():
    """A context in which BLAS runs on one thread: the element kernels' OpenMP loop has the
    cores, and a multi-threaded BLAS waiting beside it slows both several times over. Where
    the environment already says one thread to OpenBLAS and MKL (their own variables, or
    OMP_NUM_THREADS, which they follow without them), nothing is done: threadpoolctl's scan of the loaded
    libraries costs 10–15 ms, a tenth of a short run."""
    import contextlib
    import os
    env = os.environ
    openblas = env.get("OPENBLAS_NUM_THREADS") or env.get("GOTO_NUM_THREADS") or env.get("OMP_NUM_THREADS")
    mkl = env.get("MKL_NUM_THREADS") or env.get("OMP_NUM_THREADS")
    if openblas == "1" and mkl == "1":
        return contextlib.nullcontext()
    from threadpoolctl import threadpool_limits
    return threadpool_limits(limits=1, user_api="blas")


def on_one_blas_thread(function):
    """function, run inside single_thread_blas()."""
    @functools.wraps(function)
    def limited(*args, **kwargs):
        with single_thread_blas():
            return function(*args, **kwargs)
    return limited


DENSE_LIMIT = 600        # below this many unknowns LAPACK's dense Cholesky is fastest
# DirectSolver's banded Cholesky (double precision; and the compiled step's general band, LU)
# while n·(bandwidth+1)² stays below this, sparse Cholesky (CHOLMOD) above:
# on the plate's Newton matrices the two tie at 64 × 32 (4.5e9); CHOLMOD refactorises
# 1.7× faster at 96 × 48 (2.1e10) and 2-4× at 128 × 64 (6.5e10), with less fill
# (bench/README.md, "Sparse direct solvers").
BAND_FLOPS_LIMIT = 5e9
# The compiled step's limit for a symmetric band, whose Cholesky factor it keeps in single
# precision and updates on two threads (ancf.stepper): a step on that band costs less than
# on CHOLMOD's factor at 96 × 48 and 128 × 64 (6.4e10), on one thread and on two, with less
# memory (bench/README.md, sixteenth session).
STEP_BAND_FLOPS_LIMIT = 1e11


def band_ordering(indptr, indices, n):
    """(bandwidth, order) of a symmetric CSR pattern: the natural or the reverse
    Cuthill–McKee order, whichever band is narrower."""
    rows = np.repeat(np.arange(n), np.diff(indptr))
    pattern = sps.csr_matrix((np.ones(len(indices)), indices, indptr), shape=(n, n))
    best = None
    for perm in (np.arange(n), reverse_cuthill_mckee(pattern, symmetric_mode=True)):
        inv = np.empty_like(perm)
        inv[perm] = np.arange(n)
        bw = int(np.abs(inv[rows] - inv[indices]).max()) if len(rows) else 0
        if best is None or bw < best[0]:
            best = (bw, perm)
    return best


class DirectSolver:
    """Factorises a sequence of matrices of one sparsity pattern.

    Small systems: dense Cholesky (symmetric) or LU. Larger symmetric ones: banded Cholesky
    (natural or reverse Cuthill–McKee order, whichever band is narrower, worked out once per
    pattern) when the
    band is narrow; CHOLMOD's supernodal Cholesky (ancf.sparse_cholesky, its ordering and
    analysis once per pattern) when it is wide; SciPy's SuperLU whenever Cholesky finds the
    matrix not positive definite. Larger unsymmetric or indefinite ones (constraints,
    quadratic-mass damping): SuperLU.
    """

    def __init__(self, symmetric=True):
        self.symmetric = symmetric
        self._pattern = None

    def _analyse(self, A):
        n = A.shape[0]
        bw, perm = band_ordering(A.indptr, A.indices, n)
        inv = np.empty_like(perm)
        inv[perm] = np.arange(n)
        pi, pj = inv[np.repeat(np.arange(n), np.diff(A.indptr))], inv[A.indices]
        upper = pi <= pj
        self._pattern = (A.indptr.copy(), A.indices.copy())
        self._band = (bw, perm, bw + pi[upper] - pj[upper], pj[upper], np.flatnonzero(upper))
        self._banded = n * (bw + 1) ** 2 < BAND_FLOPS_LIMIT
        self._sparse = None
        if not self._banded and sparse_cholesky.available():
            self._sparse = sparse_cholesky.SparseCholesky(A)

    @property
    def method(self):
        """The factorisation the last large symmetric pattern gets: 'banded', 'sparse
        Cholesky' or 'SuperLU' (None before the first one)."""
        if self._pattern is None:
            return None
        return "banded" if self._banded else "sparse Cholesky" if self._sparse else "SuperLU"

    def factorize(self, A):
        """A solve function for A (sparse, or a dense ndarray of a small system)."""
        n = A.shape[0]
        if n <= DENSE_LIMIT:
            D = A if isinstance(A, np.ndarray) else A.toarray()
            if self.symmetric:
                try:
                    c = sla.cho_factor(D, check_finite=False)
                    return lambda b: sla.cho_solve(c, b, check_finite=False)
                except np.linalg.LinAlgError:
                    pass
            f = sla.lu_factor(D, check_finite=False)
            return lambda b: sla.lu_solve(f, b, check_finite=False)
        A = sps.csr_matrix(A)
        if self.symmetric:
            A.sort_indices()
            same = (self._pattern is not None and np.array_equal(self._pattern[0], A.indptr)
                    and np.array_equal(self._pattern[1], A.indices))
            if not same:
                self._analyse(A)
            if self._banded:
                bw, perm, bi, bj, keep = self._band
                ab = np.zeros((bw + 1, n))
                ab[bi, bj] = A.data[keep]
                try:
                    cb = sla.cholesky_banded(ab, check_finite=False)
                except np.linalg.LinAlgError:
                    cb = None
                if cb is not None:
                    def solve(b):
                        x = np.empty_like(b)
                        x[perm] = sla.cho_solve_banded((cb, False), b[perm], check_finite=False)
                        return x
                    return solve
            elif self._sparse is not None:
                try:
                    return self._sparse.factorize(A)
                except ArithmeticError:      # not positive definite: SuperLU below
                    pass
        return spla.splu(A.tocsc()).solve


def factorize(A, symmetric=True):
    """One factorisation of A as a solve function (see DirectSolver)."""
    return DirectSolver(symmetric).factorize(A)


def _norm(x):
    return float(np.linalg.norm(x))


def newton_matrix(res, s_c):
    """The Newton matrix of a residual: A, or [A, s_c Φ_qᵀ; s_c Φ_q, 0] with constraints
    (the scaling keeps the saddle point balanced); small systems come back dense."""
    if res.J is None:
        return res.A
    n, m = res.A.shape[0], res.J.shape[0]
    if n + m <= DENSE_LIMIT:
        D = np.zeros((n + m, n + m))
        D[:n, :n] = res.A.toarray()
        Jd = s_c * res.J.toarray()
        D[n:, :n], D[:n, n:] = Jd, Jd.T
        return D
    return sps.bmat([[res.A, s_c * res.J.T], [s_c * res.J, None]], format="csr")


@dataclass
class StaticResult:
    u: np.ndarray           # coordinates q at equilibrium
    load_steps: int         # accepted load increments
    iterations: int         # Newton iterations in all
    lam: np.ndarray = None  # Lagrange multipliers (constraint forces), if any


def _static_newton(model, q, lam, load, tol, max_iter, solver):
    """Newton on the exact tangent for the equilibrium at one load factor.

    Converged when |r| <= tol·scale and |Φ| <= tol·length, or when the increment is below
    tol·length: a stiff plate's residual has a round-off floor that can lie above tol·|F|.
    """
    n, zero = model.n, np.zeros(model.n)
    length, res_norm = model.length, np.inf
    for it in range(1, max_iter + 1):
        res = model.residual(q, zero, zero, lam, 0.0, 0.0, True, load)
        res_norm = _norm(res.r)
        cons = _norm(res.phi) if len(res.phi) else 0.0
        if not (np.isfinite(res_norm) and np.isfinite(cons)):
            return q, lam, False, it, res_norm
        # Measured against the applied loads: a scale taken from the iterate's own internal
        # forces would call a wild iterate converged.
        if res_norm <= tol * max(res.external, 1e-300) and cons <= tol * length:
            return q, lam, True, it - 1, res_norm
        s_c = float(np.median(np.abs(res.A.diagonal()))) or 1.0
        rhs = np.concatenate([res.r, s_c * res.phi]) if len(res.phi) else res.r
        try:
            sol = solver.factorize(newton_matrix(res, s_c))(rhs)
        except (np.linalg.LinAlgError, RuntimeError):   # singular: no static stiffness
            return q, lam, False, it, res_norm
        q = q - sol[:n]
        if len(res.phi):
            lam = lam - s_c * sol[n:]
        if not np.all(np.isfinite(sol)):
            return q, lam, False, it, res_norm
        if _norm(sol[:n]) <= tol * length and cons <= tol * length:
            return q, lam, True, it, res_norm
    return q, lam, False, max_iter, res_norm


def solve_static(model, load_steps=10, tol=1e-8, max_iter=30, u=None, log=None, min_fraction=1e-4):
    """Equilibrium under the dead loads, applied in `load_steps` increments; a PlateModel
    or a Mechanism (bodies on joints, with their weight). A Newton failure halves the
    increment (step cutting) down to `min_fraction` of the load."""
    q = model.q0() if u is None else np.array(u, dtype=float)
    lam = np.zeros(model.m)
    solver = DirectSolver(symmetric=model.m == 0)
    load, dload, accepted, its = 0.0, 1.0 / load_steps, 0, 0
    while load < 1.0:
        target = load + dload
        if target > 1.0 - 1e-9:      # no sliver of a step from rounding in the increments
            target = 1.0
        trial, trial_lam, ok, n, res = _static_newton(model, q, lam, target, tol, max_iter, solver)
        its += n
        if ok:
            q, lam, load, accepted = trial, trial_lam, target, accepted + 1
            if log:
                log(f"load factor {load:.4g}: {n} Newton iterations, residual {res:.2e}")
            continue
        dload /= 2
        if dload < min_fraction:
            raise SimulationError(
                f"static: Newton did not converge at load factor {target:.4g} (residual {res:.3e}) "
                f"even with increments of {2 * dload:.2e}; try more [solver] load_steps, a larger "
                f"max_iter, or check the boundary conditions (a body on a spherical or revolute "
                f"joint has no static stiffness about it: try `ancf run` with damping)")
    return StaticResult(q, accepted, its, lam)


@dataclass
class ModalResult:
    frequencies_hz: np.ndarray
    shapes: np.ndarray      # (count, n) mass-normalised, in the unknowns u


def natural_modes(model, count=6, u=None, lam=None):
    """Lowest natural frequencies about the state u (default: the undeformed plate);
    negative values are unstable modes (ω² < 0), reported as −√|ω²|/2π.

    With constraints (a Mechanism) the problem is reduced to the null space of Φ_q, with
    the constraint forces λ of that state in the stiffness (Σ λ_k ∂²Φ_k).
    """
    u = model.q0() if u is None else u
    lam = np.zeros(model.m) if lam is None else lam
    zero = np.zeros(model.n)
    res = model.residual(u, zero, zero, lam, 0.0, 0.0, True)
    K, M = res.A, model.mass_matrix(u)
    Z = None
    if model.m:
        if model.n > 3000:
            raise SimulationError(f"modes: {model.n} coordinates with constraints is more than the dense "
                                  "null-space reduction here handles (3000); use a coarser mesh")
        Z = sla.null_space(res.J.toarray())
        K, M = Z.T @ K.toarray() @ Z, Z.T @ M.toarray() @ Z
        K, M = 0.5 * (K + K.T), 0.5 * (M + M.T)
    n = K.shape[0]
    if count > n:
        raise SimulationError(f"[modes] count = {count}: the model has only {n} degrees of freedom")
    if n <= 2000 or Z is not None:
        Kd = K if isinstance(K, np.ndarray) else K.toarray()
        Md = M if isinstance(M, np.ndarray) else M.toarray()
        w2, X = sla.eigh(Kd, Md, subset_by_index=[0, count - 1])
    else:
        # Shift-invert about a small negative value: safe even with rigid-body modes.
        w2, X = spla.eigsh(K.tocsc(), k=count, M=M.tocsc(), sigma=-1.0, which="LM")
        order = np.argsort(w2)
        w2, X = w2[order], X[:, order]
    if Z is not None:
        X = Z @ X
    # An unstable state (buckled, or a tangent gone wrong) shows as a negative frequency
    # rather than being clipped to zero.
    freq = np.sign(w2) * np.sqrt(np.abs(w2)) / (2 * np.pi)
    return ModalResult(freq, X.T)
