"""Rectangular meshes of n1 × n2 plate elements and the map from element to global coordinates.

Globally each node carries [r, r_,1, r_,2, r_,12] (12 coordinates); inside an element the
48 coordinates follow the paper's Kronecker order (vector 6). `NODE_MAP` of the generated
kernels is the one map between the two.
"""
import numpy as np

from ancf.kernels import NODE_MAP

EDGES = ("p1=0", "p1=a", "p2=0", "p2=b")
NODAL = 12  # coordinates per node


class PlateMesh:
    """n1 × n2 equal elements on the a × b rectangle; node (i1, i2) has id i1·(n2+1) + i2."""

    def __init__(self, a, b, n1, n2):
        if not (a > 0 and b > 0):
            raise ValueError(f"plate sizes must be positive, got a={a}, b={b}")
        if int(n1) != n1 or int(n2) != n2 or n1 < 1 or n2 < 1:
            raise ValueError(f"mesh n1, n2 must be integers >= 1, got {n1}, {n2}")
        self.a, self.b, self.n1, self.n2 = float(a), float(b), int(n1), int(n2)
        self.da, self.db = self.a / self.n1, self.b / self.n2
        self.n_nodes = (self.n1 + 1) * (self.n2 + 1)
        self.n_dof = NODAL * self.n_nodes
        self.n_elements = self.n1 * self.n2
        self.dofs = self._element_dofs()

    def node(self, i1, i2):
        return i1 * (self.n2 + 1) + i2

    def _element_dofs(self):
        """(ne, 48) global index of each element coordinate; element (m1, m2) is m1·n2 + m2."""
        dofs = np.empty((self.n_elements, 48), dtype=np.int64)
        for m1 in range(self.n1):
            for m2 in range(self.n2):
                for k, (c1, c2, kind) in enumerate(NODE_MAP):
                    base = NODAL * self.node(m1 + c1, m2 + c2) + 3 * kind
                    dofs[m1 * self.n2 + m2, 3 * k:3 * k + 3] = base + np.arange(3)
        return dofs

    def reference(self):
        """Global coordinates of the flat plate r0 = (p1, p2, 0)."""
        x = np.zeros((self.n1 + 1, self.n2 + 1, 4, 3))
        p1 = np.linspace(0, self.a, self.n1 + 1)
        p2 = np.linspace(0, self.b, self.n2 + 1)
        x[:, :, 0, 0] = p1[:, None]
        x[:, :, 0, 1] = p2[None, :]
        x[:, :, 1, 0] = 1.0
        x[:, :, 2, 1] = 1.0
        return x.ravel()

    def edge_nodes(self, edge):
        if edge not in EDGES:
            raise ValueError(f"edge {edge!r}: expected one of {', '.join(EDGES)}")
        i1 = np.arange(self.n1 + 1)[:, None]
        i2 = np.arange(self.n2 + 1)[None, :]
        ids = (i1 * (self.n2 + 1) + i2)
        return {"p1=0": ids[0], "p1=a": ids[-1], "p2=0": ids[:, 0], "p2=b": ids[:, -1]}[edge]

    def edge_elements(self, edge):
        """Elements touching the edge, and the edge's parameter along p1 (0/1) or p2."""
        m1 = np.arange(self.n1)[:, None]
        m2 = np.arange(self.n2)[None, :]
        ids = m1 * self.n2 + m2
        return {"p1=0": ids[0], "p1=a": ids[-1], "p2=0": ids[:, 0], "p2=b": ids[:, -1]}[edge]

    def locate_many(self, p1, p2):
        """(elements, local p1, local p2) arrays of material points; points on edges belong
        to the element below them, so the far edges are found."""
        p1, p2 = np.asarray(p1, dtype=float), np.asarray(p2, dtype=float)
        outside = ~((p1 >= -1e-12) & (p1 <= self.a * (1 + 1e-12))
                    & (p2 >= -1e-12) & (p2 <= self.b * (1 + 1e-12)))
        if outside.any():
            q1, q2 = p1[outside][0], p2[outside][0]
            raise ValueError(f"point ({q1}, {q2}) is outside the {self.a} × {self.b} plate")
        m1 = np.minimum((p1 / self.da).astype(int), self.n1 - 1)     # (truncated toward zero)
        m2 = np.minimum((p2 / self.db).astype(int), self.n2 - 1)
        return m1 * self.n2 + m2, p1 - m1 * self.da, p2 - m2 * self.db

    def locate(self, p1, p2):
        """(element, local p1, local p2) of one material point (locate_many)."""
        e, l1, l2 = self.locate_many([p1], [p2])
        return int(e[0]), float(l1[0]), float(l2[0])
