"""Green strain (eq. 13) and curvature (eq. 14) of the mid-surface from its local vectors."""
import sympy as sp

NORMALIZATIONS = ("cubed", "unit")


def green_strain(r1, r2):
    """(ε11, ε22, ε12) with ε_ij = (r_,iᵀ r_,j − δ_ij)/2."""
    return ((r1.dot(r1) - 1) / 2, (r2.dot(r2) - 1) / 2, r1.dot(r2) / 2)


def normal(r1, r2):
    """n = r_,1 × r_,2 (not normalised)."""
    return r1.cross(r2)


def curvature(r1, r2, r11, r12, r22, normalization="cubed"):
    """(κ11, κ22, κ12) with κ_ij = r_,ijᵀ n / |n|³ (paper) or / |n| (unit normal)."""
    if normalization not in NORMALIZATIONS:
        raise ValueError(f"curvature normalization {normalization!r}: expected one of {NORMALIZATIONS}")
    n = normal(r1, r2)
    nn = n.dot(n)
    scale = nn ** sp.Rational(3, 2) if normalization == "cubed" else sp.sqrt(nn)
    return (r11.dot(n) / scale, r22.dot(n) / scale, r12.dot(n) / scale)
