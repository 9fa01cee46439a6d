"""Cubic Hermite beam functions (eq. 1) and the plate's Kronecker products S_ij (eq. 5)."""

# Index k = 4*(i-1) + (j-1) of S_ij = s_i(p1, a) s_j(p2, b): the paper's vector (6).
N_SHAPE = 16
# Derivative orders (along p1, along p2) of the five local vectors the energy depends on:
# r_,1  r_,2  r_,11  r_,12  r_,22.
LOCAL_VECTOR_ORDERS = ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2))


def beam_functions(p, l):
    """s1..s4(p, l): value at 0, slope at 0, value at l, slope at l."""
    xi = p / l
    return [
        1 - 3 * xi**2 + 2 * xi**3,
        l * (xi - 2 * xi**2 + xi**3),
        3 * xi**2 - 2 * xi**3,
        l * (xi**3 - xi**2),
    ]


def plate_functions(p1, p2, a, b):
    """The 16 products S_ij in Kronecker order."""
    s1 = beam_functions(p1, a)
    s2 = beam_functions(p2, b)
    return [s1[i] * s2[j] for i in range(4) for j in range(4)]


def node_of(k):
    """Map of element shape index k to (corner (c1, c2) in {0,1}², nodal type t).

    t follows the global per-node order [r, r_,1, r_,2, r_,12]: functions s2, s4 carry
    a p1-derivative and s2, s4 of p2 a p2-derivative.
    """
    i, j = divmod(k, 4)
    return (i // 2, j // 2), (i % 2) + 2 * (j % 2)
