"""The symbolic derivation itself, against the paper's closed forms (DESIGN.md section 2)."""
import random

import pytest
import sympy as sp

from ancf.derive import energy, hermite, mass, strain

a, b, mu, p1, p2, t = sp.symbols("a b mu p1 p2 t", positive=True)


def design_beam_mass(l):
    # DESIGN.md section 2, typed from the design rather than from derive/.
    return l / 420 * sp.Matrix([[156, 22 * l, 54, -13 * l],
                                [22 * l, 4 * l**2, 13 * l, -3 * l**2],
                                [54, 13 * l, 156, -22 * l],
                                [-13 * l, -3 * l**2, -22 * l, 4 * l**2]])


def kron(A, B):
    return sp.Matrix(A.rows * B.rows, A.cols * B.cols,
                     lambda i, j: A[i // B.rows, j // B.cols] * B[i % B.rows, j % B.cols])


def test_mass_matrix_is_the_kronecker_product_of_beam_matrices():
    expected = mu * kron(kron(design_beam_mass(a), design_beam_mass(b)), sp.eye(3))
    integrated = kron(mass.plate_mass_by_integration(a, b, mu), sp.eye(3))
    assert sp.simplify(integrated - expected) == sp.zeros(48, 48)
    assert sp.simplify(kron(mass.plate_mass(a, b, mu), sp.eye(3)) - expected) == sp.zeros(48, 48)


def test_gravity_vector_closed_form():
    g = sp.Matrix(sp.symbols("gx gy gz"))
    sbar = lambda l: sp.Matrix([l / 2, l**2 / 12, l / 2, -l**2 / 12])  # noqa: E731
    expected = mu * kron(kron(sbar(a), sbar(b)), g)
    S = hermite.plate_functions(p1, p2, a, b)
    direct = mu * kron(sp.Matrix([sp.integrate(s, (p1, 0, a), (p2, 0, b)) for s in S]), g)
    assert sp.simplify(direct - expected) == sp.zeros(48, 1)
    assert sp.simplify(mu * kron(mass.plate_load(a, b), g) - expected) == sp.zeros(48, 1)


def nodal_values(f):
    """Element vector (one component) of a scalar field: values and derivatives at corners."""
    out = []
    for k in range(16):
        (c1, c2), kind = hermite.node_of(k)
        d1, d2 = kind % 2, kind // 2
        out.append(sp.diff(f, p1, d1, p2, d2).subs({p1: c1 * a, p2: c2 * b}))
    return out


def test_shape_functions_reproduce_any_bicubic_field():
    rng = random.Random(7)
    f = sum(sp.Rational(rng.randint(-9, 9), rng.randint(1, 5)) * p1**i * p2**j
            for i in range(4) for j in range(4))
    S = hermite.plate_functions(p1, p2, a, b)
    interpolant = sum(s * v for s, v in zip(S, nodal_values(f)))
    assert sp.expand(interpolant - f) == 0


def test_value_functions_sum_to_one_and_node_map_is_a_bijection():
    S = hermite.plate_functions(p1, p2, a, b)
    values = [S[k] for k in range(16) if hermite.node_of(k)[1] == 0]
    assert sp.expand(sum(values)) == 1
    assert sorted(hermite.node_of(k) for k in range(16)) == sorted(
        ((c1, c2), kind) for c1 in (0, 1) for c2 in (0, 1) for kind in range(4))
    # The paper's vector (6): the first entries are r00, r00_,2, r0b, r0b_,2, r00_,1 ...
    assert [hermite.node_of(k) for k in range(6)] == [
        ((0, 0), 0), ((0, 0), 2), ((0, 1), 0), ((0, 1), 2), ((0, 0), 1), ((0, 0), 3)]


def displaced_surface():
    u = [sp.Function(f"u{i}")(p1, p2) for i in (1, 2, 3)]
    r = sp.Matrix([p1 + t * u[0], p2 + t * u[1], t * u[2]])
    return u, r


def test_green_strain_linearises_to_eq_12():
    u, r = displaced_surface()
    eps = strain.green_strain(r.diff(p1), r.diff(p2))
    linear = [sp.diff(e, t).subs(t, 0) for e in eps]
    expected = [u[0].diff(p1), u[1].diff(p2), (u[0].diff(p2) + u[1].diff(p1)) / 2]
    assert [sp.simplify(x - y) for x, y in zip(linear, expected)] == [0, 0, 0]
    # ... and is Green's strain exactly: the quadratic part of eq. after (15).
    quad = [sp.diff(e, t, 2).subs(t, 0) / 2 for e in eps]
    grads = [[ui.diff(p) for ui in u] for p in (p1, p2)]
    exp_quad = [sum(g * g for g in grads[0]) / 2, sum(g * g for g in grads[1]) / 2,
                sum(x * y for x, y in zip(*grads)) / 2]
    assert [sp.simplify(x - y) for x, y in zip(quad, exp_quad)] == [0, 0, 0]


@pytest.mark.parametrize("normalization", strain.NORMALIZATIONS)
def test_curvature_reduces_to_second_derivatives_of_w(normalization):
    u, r = displaced_surface()
    r1, r2 = r.diff(p1), r.diff(p2)
    second = (r.diff(p1, 2), r.diff(p1, p2), r.diff(p2, 2))
    w = u[2]
    expected = [w.diff(p1, 2), w.diff(p2, 2), w.diff(p1, p2)]
    # With the normal held at e_z (the paper's remark) the curvature is t·w_,ij exactly.
    ez = sp.Matrix([0, 0, 1])
    held = [second[0].dot(ez), second[2].dot(ez), second[1].dot(ez)]
    assert [sp.simplify(h - t * x) for h, x in zip(held, expected)] == [0, 0, 0]
    # With the true normal it agrees at first order.
    kap = strain.curvature(r1, r2, *second, normalization)
    first = [sp.diff(k, t).subs(t, 0) for k in kap]
    assert [sp.simplify(f - x) for f, x in zip(first, expected)] == [0, 0, 0]


def test_isotropic_rigidities_reduce_to_kirchhoff():
    E, nu, h = sp.symbols("E nu h", positive=True)
    D11, D22, D12, D1122 = energy.rigidities(*energy.isotropic_moduli(E, nu), h)
    D = E * h**3 / (12 * (1 - nu**2))
    assert [sp.simplify(x) for x in (D11 - D, D22 - D, D12 - D * (1 - nu), D1122 - nu * D)] == [0] * 4


def test_energy_density_of_a_cylinder_is_pure_bending():
    R, h = sp.symbols("R h", positive=True)
    params = energy.material_symbols()
    cyl = sp.Matrix([R * sp.sin(p1 / R), p2, R * (1 - sp.cos(p1 / R))])
    r = [cyl.diff(p1), cyl.diff(p2), cyl.diff(p1, 2), cyl.diff(p1, p2), cyl.diff(p2, 2)]
    for normalization in strain.NORMALIZATIONS:
        W = energy.energy_density(r, params, normalization)
        assert sp.simplify(W - params[0] / (2 * R**2)) == 0
