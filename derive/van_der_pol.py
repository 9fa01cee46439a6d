"""The Van der Pol auxiliary problem behind the paper's damping model (sect. 4.1) (one degree of freedom).

The plate's motion is represented by its tip deflection e with the static shape of a
uniformly loaded cantilever, S(ξ) = (6ξ² − 4ξ³ + ξ⁴)/3, ξ = p1/a.
"""
import sympy as sp

xi = sp.Symbol("xi", nonnegative=True)
SHAPE = (6 * xi**2 - 4 * xi**3 + xi**4) / 3


def mass_coefficient():
    """M / M0 = ∫₀¹ S² dξ (the paper: 104/405)."""
    return sp.integrate(SHAPE**2, (xi, 0, 1))


def cubic_coefficient():
    """∫₀¹ S³ dξ (the paper: 2336/12285), the quadratic drag's generalized weight."""
    return sp.integrate(SHAPE**3, (xi, 0, 1))


def drag_ratio():
    """β2 μ / α2 = ∫S³ / ∫S² (the paper rounds it to 0.74 in eq. 36)."""
    return cubic_coefficient() / mass_coefficient()
