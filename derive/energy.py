"""Strain energy density of the Kirchhoff plate (eq. 10-11) in the five local vectors."""
import sympy as sp

from .strain import curvature, green_strain


def rigidities(E11, E22, G12, nu12, h):
    """(D11, D22, D12, D¹¹₂₂) of an orthotropic plate; ν21 follows from E11 ν21 = E22 ν12.

    D12 is the twist stiffness E12 h³/6 with E12 the shear modulus.
    """
    nu21 = nu12 * E22 / E11
    den = 12 * (1 - nu12 * nu21)
    D11 = E11 * h**3 / den
    D22 = E22 * h**3 / den
    return (D11, D22, G12 * h**3 / 6, (D11 * nu21 + D22 * nu12) / 2)


def isotropic_moduli(E, nu):
    """(E11, E22, G12, ν12) of an isotropic material."""
    return (E, E, E / (2 * (1 + nu)), nu)


def local_vectors():
    """The 15 symbols q = (r_,1, r_,2, r_,11, r_,12, r_,22), component-major per vector."""
    q = sp.symbols("q0:15", real=True)
    return q, [sp.Matrix(q[3 * d:3 * d + 3]) for d in range(5)]


def material_symbols():
    """Kernel parameters: D11, D22, D12, D1122 and the thickness h."""
    return sp.symbols("D11 D22 D12 D1122 h", positive=True)


def quadratic_form(v, D11, D22, D12, D1122):
    """Σ_ij D_ij v_ij² + 2 D¹¹₂₂ v11 v22 for v = (v11, v22, v12), with v21 = v12."""
    return D11 * v[0] ** 2 + D22 * v[1] ** 2 + 2 * D12 * v[2] ** 2 + 2 * D1122 * v[0] * v[1]


def energy_density(r, params, normalization="cubed"):
    """W = (6/h²) Q(ε) + ½ Q(κ): energy per unit area of the reference surface."""
    D11, D22, D12, D1122, h = params
    r1, r2, r11, r12, r22 = r
    eps = green_strain(r1, r2)
    kap = curvature(r1, r2, r11, r12, r22, normalization)
    return (6 / h**2 * quadratic_form(eps, D11, D22, D12, D1122)
            + sp.Rational(1, 2) * quadratic_form(kap, D11, D22, D12, D1122))


def energy_derivatives(normalization="cubed"):
    """(q, params, W, ∇W (15), upper triangle of ∇²W as {(i, j): expr}) in the local vectors."""
    q, r = local_vectors()
    params = material_symbols()
    W = energy_density(r, params, normalization)
    grad = [sp.diff(W, s) for s in q]
    hess = {(i, j): sp.diff(grad[i], q[j]) for i in range(15) for j in range(i, 15)}
    return q, params, W, grad, hess
