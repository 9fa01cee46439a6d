"""Sparse assembly over a pattern computed once: element blocks scattered by bincount."""
import numpy as np
import scipy.sparse as sps


class Assembler:
    """Scatters element vectors (ne, n) and matrices (ne, n, n) into the reduced system.

    `dofs` (ne, n) are global indices; `reduced` maps a global index to its place among
    the unknowns, or -1 for a coordinate eliminated by a boundary condition.
    """

    def __init__(self, dofs, reduced):
        self.n = int(reduced.max()) + 1 if reduced.size and reduced.max() >= 0 else 0
        r = reduced[dofs]                                     # (ne, n)
        self._vec_keep = np.flatnonzero(r.ravel() >= 0)
        self._vec_rows = r.ravel()[self._vec_keep]
        rows = np.broadcast_to(r[:, :, None], r.shape + (r.shape[1],)).ravel()
        cols = np.broadcast_to(r[:, None, :], r.shape + (r.shape[1],)).ravel()
        keep = np.flatnonzero((rows >= 0) & (cols >= 0))
        keys = rows[keep].astype(np.int64) * self.n + cols[keep]
        unique, self._mat_pos = np.unique(keys, return_inverse=True)
        self._mat_keep = keep
        self.nnz = len(unique)
        self.indices = (unique % self.n).astype(np.int32)
        self.indptr = np.zeros(self.n + 1, dtype=np.int32)
        np.cumsum(np.bincount(unique // self.n, minlength=self.n), out=self.indptr[1:])

    def vector(self, blocks):
        return np.bincount(self._vec_rows, weights=blocks.ravel()[self._vec_keep], minlength=self.n)

    def matrix(self, blocks):
        data = np.bincount(self._mat_pos, weights=blocks.ravel()[self._mat_keep], minlength=self.nnz)
        return sps.csr_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))


class StorageMap:
    """Where each element matrix entry goes in a solver's storage of the reduced matrix: an
    index (ne, n, n) into dense (column-major), banded (in a bandwidth-reducing order) or
    sparse (the assembler's CSR values) storage, −1 where an entry is dropped (an eliminated
    coordinate, or the lower triangle nobody reads).

    A band is LAPACK's general layout (3kd + 1 rows, room for LU), or for a `symmetric`
    matrix its upper triangle alone (kd + 1 rows, as ?pbtrf takes it): a third of the memory
    to clear, scatter into and read for each new matrix.

    `kind` is chosen by size: dense while the band saves nothing, banded while its
    factorisation stays cheap, sparse (a Python factoriser, `factorize(values) -> solve`)
    beyond.
    """

    def __init__(self, assembler, dofs, reduced, kind=None, factorize=None, symmetric=False):
        from ancf.solvers import BAND_FLOPS_LIMIT, DENSE_LIMIT, STEP_BAND_FLOPS_LIMIT, band_ordering
        n, a = assembler.n, assembler
        r = reduced[dofs]                                             # (ne, k)
        ne, k = r.shape
        rows = np.broadcast_to(r[:, :, None], (ne, k, k)).ravel()[a._mat_keep]
        cols = np.broadcast_to(r[:, None, :], (ne, k, k)).ravel()[a._mat_keep]
        kd, perm = band_ordering(a.indptr, a.indices, n)
        if kind is None:
            banded_cost, dense_cost = n * (kd + 1) ** 2, n ** 3 / 3
            limit = STEP_BAND_FLOPS_LIMIT if symmetric else BAND_FLOPS_LIMIT
            kind = ("banded" if banded_cost < min(0.5 * dense_cost, limit) else
                    "dense" if n <= DENSE_LIMIT else "sparse")
        positions = np.full(ne * k * k, -1, dtype=np.int64)
        self.kd, self.perm, self.factorize = 0, np.arange(n), None
        if kind == "dense":
            positions[a._mat_keep] = rows + cols * n
            self.size = n * n
        elif kind == "banded":
            inv = np.empty_like(perm)
            inv[perm] = np.arange(n)
            pi, pj = inv[rows], inv[cols]
            if symmetric:
                ldab = kd + 1
                positions[a._mat_keep] = np.where(pi <= pj, (kd + pi - pj) + pj * ldab, -1)
            else:
                ldab = 3 * kd + 1
                positions[a._mat_keep] = (2 * kd + pi - pj) + pj * ldab
            self.kd, self.perm, self.size = kd, np.ascontiguousarray(perm, dtype=np.int64), ldab * n
        elif kind == "sparse":
            import scipy.sparse as sps
            positions[a._mat_keep] = a._mat_pos
            self.size = a.nnz

            def factorize_values(values, _solver=factorize):
                return _solver(sps.csr_matrix((values, a.indices, a.indptr), shape=(n, n)))
            self.factorize = factorize_values
        else:
            raise ValueError(f"storage {kind!r}: expected dense, banded or sparse")
        self.kind, self.symmetric = kind, symmetric and kind == "banded"
        self.positions = positions.reshape(ne, k, k)
        self._rows, self._cols, self._keep, self.n = rows, cols, a._mat_keep, n

    def to_dense(self, values):
        """The reduced matrix held in `values` (this storage), as a dense array."""
        D = np.zeros((self.n, self.n))
        where = self.positions.ravel()[self._keep]
        held = where >= 0
        D[self._rows[held], self._cols[held]] = values[where[held]]
        if self.symmetric:          # each pair is held once, on or above the band's diagonal
            D += D.T - np.diag(np.diag(D))
        return D
