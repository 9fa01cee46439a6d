"""Static (Newton with load steps), modal and shared linear-algebra pieces."""
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps
import scipy.sparse.linalg as spla


class SimulationError(RuntimeError):
    """A solver that could not go on: the message says where, why and what to try."""


def single_thread_blas():
    """A context in which BLAS runs on one thread: the element kernels' OpenMP loop has the
    cores, and a multi-threaded BLAS waiting beside it slows both several times over."""
    from threadpoolctl import threadpool_limits
    return threadpool_limits(limits=1, user_api="blas")


DENSE_LIMIT = 600        # below this many unknowns LAPACK's dense Cholesky is fastest
BAND_FLOPS_LIMIT = 1e10  # banded Cholesky while n·(bandwidth+1)² stays below this


class DirectSolver:
    """Factorises a sequence of matrices of one sparsity pattern.

    Small systems: dense Cholesky (symmetric) or LU. Larger symmetric ones: banded Cholesky (natural or reverse
    Cuthill–McKee order, whichever band is narrower, worked out once per pattern) when the
    band is narrow; SciPy's SuperLU otherwise, and whenever Cholesky finds the matrix not
    positive definite. Larger unsymmetric ones (constraints, quadratic-mass damping): SuperLU.
    """

    def __init__(self, symmetric=True):
        self.symmetric = symmetric
        self._pattern = None

    def _analyse(self, A):
        from scipy.sparse.csgraph import reverse_cuthill_mckee
        n = A.shape[0]
        rows = np.repeat(np.arange(n), np.diff(A.indptr))
        best = None
        for perm in (np.arange(n), reverse_cuthill_mckee(A, symmetric_mode=True)):
            inv = np.empty_like(perm)
            inv[perm] = np.arange(n)
            pi, pj = inv[rows], inv[A.indices]
            bw = int(np.abs(pi - pj).max()) if len(pi) else 0
            if best is None or bw < best[0]:
                best = (bw, perm, pi, pj)
        bw, perm, pi, pj = best
        upper = pi <= pj
        self._pattern = (A.indptr.copy(), A.indices.copy())
        self._band = (bw, perm, bw + pi[upper] - pj[upper], pj[upper], np.flatnonzero(upper))
        self._banded = n * (bw + 1) ** 2 < BAND_FLOPS_LIMIT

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
        return spla.splu(A.tocsc()).solve


def factorize(A, symmetric=True):
    """One factorisation of A as a solve function (see DirectSolver)."""
    return DirectSolver(symmetric).factorize(A)


def _norm(x):
    return float(np.linalg.norm(x))


@dataclass
class StaticResult:
    u: np.ndarray
    load_steps: int        # accepted load increments
    iterations: int        # Newton iterations in all


def newton(residual_tangent, u, tol, max_iter, scale, length):
    """Newton on the exact tangent; returns (u, converged, iterations, residual norm).

    Converged when |r| <= tol·scale, or when the increment is below tol·length: a stiff
    plate's residual has a round-off floor that can lie above tol·|F|.
    """
    r, K = residual_tangent(u)
    res = _norm(r)
    solver = DirectSolver(symmetric=True)
    for it in range(1, max_iter + 1):
        if not np.isfinite(res):
            return u, False, it, res
        if res <= tol * scale:
            return u, True, it - 1, res
        du = solver.factorize(K)(r)
        u = u - du
        r, K = residual_tangent(u)
        res = _norm(r)
        if _norm(du) <= tol * length and np.isfinite(res):
            return u, True, it, res
    return u, res <= tol * scale, max_iter, res


def solve_static(model, load_steps=10, tol=1e-8, max_iter=30, u=None, log=None, min_fraction=1e-4):
    """Equilibrium Q_e(u) = F under dead loads, the load applied in `load_steps` increments.

    A Newton failure halves the increment (step cutting) down to `min_fraction` of the load.
    """
    u = model.u0() if u is None else np.array(u, dtype=float)
    F = model.F
    scale = max(_norm(F), 1e-300)
    lam, dlam, accepted, its = 0.0, 1.0 / load_steps, 0, 0
    while lam < 1.0:
        target = lam + dlam
        if target > 1.0 - 1e-9:      # no sliver of a step from rounding in the increments
            target = 1.0

        def residual_tangent(x, target=target):
            Q, K = model.internal_force_tangent(x)
            return Q - target * F, K

        trial, ok, n, res = newton(residual_tangent, u, tol, max_iter, scale,
                                   max(model.mesh.a, model.mesh.b))
        its += n
        if ok:
            u, lam, accepted = trial, target, accepted + 1
            if log:
                log(f"load factor {lam:.4g}: {n} Newton iterations, residual {res:.2e}")
            continue
        dlam /= 2
        if dlam < min_fraction:
            raise SimulationError(
                f"static: Newton did not converge at load factor {target:.4g} (residual {res:.3e}, "
                f"tolerance {tol * scale:.3e}) even with increments of {2 * dlam:.2e}; "
                f"try more [solver] load_steps, a larger max_iter, or check the boundary conditions")
    return StaticResult(u, accepted, its)


@dataclass
class ModalResult:
    frequencies_hz: np.ndarray
    shapes: np.ndarray      # (count, n) mass-normalised, in the unknowns u


def natural_modes(model, count=6, u=None):
    """Lowest natural frequencies about the state u (default: the undeformed plate)."""
    u = model.u0() if u is None else u
    _, K = model.internal_force_tangent(u)
    M = model.M
    count = min(count, model.n)
    if model.n <= 2000:
        w2, X = sla.eigh(K.toarray(), M.toarray(), subset_by_index=[0, count - 1])
    else:
        # Shift-invert about a small negative value: safe even with rigid-body modes.
        w2, X = spla.eigsh(K.tocsc(), k=count, M=M.tocsc(), sigma=-1.0, which="LM")
        order = np.argsort(w2)
        w2, X = w2[order], X[:, order]
    freq = np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)
    return ModalResult(freq, X.T)
