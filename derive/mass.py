"""Mass matrix (eq. 7-8) and the integrated shape functions behind gravity (eq. 9)."""
import sympy as sp

from .hermite import beam_functions, plate_functions


def beam_mass(l):
    """M̂_l = ∫₀ˡ s sᵀ dp (4×4), exact."""
    p = sp.Symbol("p")
    s = beam_functions(p, l)
    return sp.Matrix(4, 4, lambda i, j: sp.factor(sp.integrate(s[i] * s[j], (p, 0, l))))


def beam_load(l):
    """s̄_l = ∫₀ˡ s dp: [l/2, l²/12, l/2, -l²/12]."""
    p = sp.Symbol("p")
    return sp.Matrix([sp.factor(sp.integrate(f, (p, 0, l))) for f in beam_functions(p, l)])


def plate_mass(a, b, mu):
    """Scalar 16×16 block pattern of M = μ ∫∫ SᵀS dP; the full matrix is this ⊗ I3.

    Separable, so the double integral is a Kronecker product of beam matrices.
    """
    ma, mb = beam_mass(a), beam_mass(b)
    return mu * sp.Matrix(16, 16, lambda k, m: ma[k // 4, m // 4] * mb[k % 4, m % 4])


def plate_load(a, b):
    """S̄ = ∫∫ S dP as 16 scalars (the gravity force is μ S̄ ⊗ g)."""
    sa, sb = beam_load(a), beam_load(b)
    return sp.Matrix([sa[k // 4] * sb[k % 4] for k in range(16)])


def plate_mass_by_integration(a, b, mu):
    """The same matrix by direct double integration of the products (for tests)."""
    p1, p2 = sp.symbols("p1 p2")
    S = [sp.Poly(s, p1, p2) for s in plate_functions(p1, p2, a, b)]

    def integral(k, m):
        antiderivative = (S[k] * S[m]).integrate(p1).integrate(p2).as_expr()
        return antiderivative.subs({p1: a, p2: b})  # it vanishes on p1 = 0 and on p2 = 0

    return mu * sp.Matrix(16, 16, integral)
