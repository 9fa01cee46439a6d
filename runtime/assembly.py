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
