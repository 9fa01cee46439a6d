"""Supernodal sparse Cholesky for large symmetric positive definite systems of one pattern.

CHOLMOD (SuiteSparse) as CVXOPT's wheels bundle it, with its AMD fill-reducing ordering:
on the plate's Newton matrices of 128 × 64 elements it refactorises 2-4× faster than the
banded Cholesky and 20-40× faster than SuperLU, with less fill than either (bench/README.md,
"Sparse direct solvers").
"""
import weakref

import numpy as np


def available():
    try:
        import cvxopt.cholmod  # noqa: F401
    except ImportError:
        return False
    return True


class SparseCholesky:
    """The ordering and the symbolic analysis once, for the pattern of the first matrix
    (CSR, sorted indices, symmetric); the numbers at each `factorize` of a matrix of that
    same pattern.

    CHOLMOD overwrites a factor in place when it refactorises, so two factors are kept in
    turn: a solve function stays valid through the next factorisation, and if it is still
    referenced at the one after, a fresh analysis is made rather than overwrite it (a solve
    function never answers for another matrix).
    """

    def __init__(self, A):
        from cvxopt import matrix, spmatrix
        n = A.shape[0]
        rows = np.repeat(np.arange(n), np.diff(A.indptr))
        # The upper triangle in CSR order is the lower triangle in CSC order, as CHOLMOD
        # stores it: its values can go straight into the CVXOPT matrix at each factorisation.
        self._upper = np.flatnonzero(A.indices >= rows)

        def index(i):       # an int64 array becomes CVXOPT's integer matrix without a copy to lists
            return matrix(np.ascontiguousarray(i[self._upper], dtype=np.int64))
        self._S = spmatrix(matrix(A.data[self._upper]), index(A.indices), index(rows), (n, n))
        self._slots = [None, None]      # (factor, weak reference to the solve function using it)
        self._turn = 0

    def factorize(self, A):
        """A solve function for A; ArithmeticError if A is not positive definite."""
        from cvxopt import cholmod, matrix
        self._S.V = matrix(A.data[self._upper])
        k, self._turn = self._turn, 1 - self._turn
        slot, self._slots[k] = self._slots[k], None
        F = slot[0] if slot is not None and slot[1]() is None else cholmod.symbolic(self._S, uplo="L")
        cholmod.numeric(self._S, F)

        def solve(b):
            x = matrix(np.asarray(b, dtype=float))
            cholmod.solve(F, x)
            return np.array(x).reshape(np.shape(b))
        self._slots[k] = (F, weakref.ref(solve))
        return solve
