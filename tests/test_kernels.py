"""Compiled kernels against the SymPy derivation, finite differences and the NumPy oracle."""
import mpmath
import numpy as np
import pytest
import sympy as sp

from ancf import kernels as k
from ancf import testing as ref
from ancf.derive import energy, hermite, mass, strain
from ancf.element import PlateElement, rigidities, shape_functions

A, B, H = 0.4 / 6, 0.1, 4e-4          # one element of the paper's 6 × 2 mesh
E, NU = 189e9, 0.3
NORM = k.CURVATURE_NORMALIZATION
D = rigidities(E, E, E / (2 * (1 + NU)), NU, H)
P = np.array([*D, H])
rng = np.random.default_rng(2004)


def rel(x, y):
    return np.max(np.abs(np.asarray(x) - y)) / np.max(np.abs(y))


@pytest.fixture(scope="module")
def symbolic():
    q, params, W, grad, hess = energy.energy_derivatives(NORM)
    args = (q, params)
    H_full = sp.Matrix(15, 15, lambda i, j: hess[min(i, j), max(i, j)])
    # Evaluated in 30-digit arithmetic, so the reference carries no round-off of its own.
    return (sp.lambdify(args, W, "mpmath"), sp.lambdify(args, grad, "mpmath"),
            sp.lambdify(args, H_full.tolist(), "mpmath"))


def random_q(n):
    q = np.zeros((n, 5, 3))
    q[:, 0], q[:, 1] = [1, 0, 0], [0, 1, 0]
    q[:, :2] += 0.3 * rng.standard_normal((n, 2, 3))
    q[:, 2:] = 5 * rng.standard_normal((n, 3, 3))
    return q.reshape(n, 15)


def test_pointwise_kernels_match_sympy(symbolic):
    W_s, g_s, H_s = symbolic
    g, Hm, g2 = np.empty(15), np.empty((15, 15)), np.empty(15)
    mpmath.mp.dps = 30
    for q in random_q(20):
        args = ([mpmath.mpf(x) for x in q], [mpmath.mpf(x) for x in P])
        assert abs(k.energy_density(q, P) / W_s(*args) - 1) < 1e-12
        k.energy_gradient(q, P, g)
        assert rel(g, np.array(g_s(*args), float)) < 1e-12
        k.energy_hessian(q, P, g2, Hm)
        assert rel(Hm, np.array(H_s(*args), float)) < 1e-12
        assert rel(g2, g) < 1e-14


def test_strain_curvature_hermite_mass_and_rigidities_match_sympy():
    qs, r = energy.local_vectors()
    vals = strain.green_strain(r[0], r[1]) + strain.curvature(*r, NORM)
    f = sp.lambdify([qs], list(vals), "math")
    out = np.empty(6)
    for q in random_q(5):
        k.strain_curvature(q, out)
        assert rel(out, np.array(f(list(q)))) < 1e-12
    p, l = sp.symbols("p l")
    s = hermite.beam_functions(p, l)
    tab = np.empty((3, 4))
    for x in (0.0, 0.013, 0.05, A):
        k.hermite(x, A, tab)
        exact = [[float(sp.diff(fn, p, o).subs({p: x, l: A})) for fn in s] for o in range(3)]
        assert rel(tab, np.array(exact)) < 1e-12
    a, b, mu = sp.symbols("a b mu")
    M = np.empty((16, 16))
    k.mass16(A, B, 3.02, M)
    exact = np.array(mass.plate_mass(a, b, mu).subs({a: A, b: B, mu: 3.02}), float)
    assert rel(M, exact) < 1e-13
    s16 = np.empty(16)
    k.load16(A, B, s16)
    assert rel(s16, np.array(mass.plate_load(a, b).subs({a: A, b: B}), float).ravel()) < 1e-14
    E11, E22, G12, nu12, h = 150e9, 10e9, 5e9, 0.25, 1e-3
    exact = [float(d) for d in energy.rigidities(E11, E22, G12, sp.Float(nu12), h)]
    assert rel(rigidities(E11, E22, G12, nu12, h), np.array(exact)) < 1e-13


def flat(a=A, b=B):
    return ref.flat_element(a, b)


def perturbed(n, scale=0.02):
    e = np.tile(flat(), (n, 1))
    return e + scale * A * rng.standard_normal(e.shape)


@pytest.fixture(scope="module")
def element():
    return PlateElement(A, B, H, D)


def test_force_is_the_gradient_of_the_energy(element):
    e = perturbed(1)[0]
    Q = element.force(e)[0]
    step = 1e-6 * A
    fd = np.array([(element.energy(e + step * d)[0] - element.energy(e - step * d)[0]) / (2 * step)
                   for d in np.eye(48)])
    assert rel(Q, fd) < 1e-6


def test_tangent_is_the_jacobian_of_the_force(element):
    e = perturbed(1)[0]
    _, K = element.force_tangent(e)
    step = 1e-7 * A
    fd = np.array([(element.force(e + step * d)[0] - element.force(e - step * d)[0]) / (2 * step)
                   for d in np.eye(48)]).T
    assert rel(K[0], fd) < 1e-6
    assert rel(K[0], K[0].T) < 1e-13


def test_compiled_element_matches_the_numpy_oracle(element):
    e = perturbed(7, scale=0.1)
    oracle = ref.ReferencePlateElement(A, B, H, D, normalization=NORM)
    Q, K = element.force_tangent(e)
    Qr, Kr = oracle.force_tangent(e)
    assert rel(Q, Qr) < 1e-11
    assert rel(K, Kr) < 1e-11
    assert rel(element.force(e), Qr) < 1e-11
    assert rel(element.energy(e), oracle.energy(e)) < 1e-11


@pytest.mark.parametrize("rule", [(2, 2), (3, 3), (4, 4), (6, 6), (10, 10), (5, 3), (1, 4)])
def test_the_loops_compiled_per_rule_and_for_any_rule_match_the_numpy_oracle(rule):
    # Square rules run the element loop compiled for them (FIXED_RULES); the others, which
    # only tables through ancf.kernels can give, the loop for any rule. Each against the
    # oracle at the same rule (two rules differ by 1e-2 here).
    n1, n2 = rule
    along1, along2 = PlateElement(A, B, H, D, gauss=n1), PlateElement(A, B, H, D, gauss=n2)
    tables = (along1.ta, along1.wa, along2.tb, along2.wb, along1.params)
    oracle = ref.ReferencePlateElement(A, B, H, D, gauss=rule, normalization=NORM)
    e = perturbed(3, scale=0.1)
    Q, K, U, Qf = np.empty((3, 48)), np.empty((3, 48, 48)), np.empty(3), np.empty((3, 48))
    k.element_force_tangent(e, *tables, Q, K)
    k.element_force(e, *tables, Qf)
    k.element_energy(e, *tables, U)
    Qr, Kr = oracle.force_tangent(e)
    assert rel(Q, Qr) < 1e-11
    assert rel(K, Kr) < 1e-11
    assert rel(Qf, Qr) < 1e-11
    assert rel(U, oracle.energy(e)) < 1e-11


def test_rigid_motion_stores_no_energy(element):
    R = ref.rotation([0.3, -1.0, 0.7], 1.3)
    moved = flat().reshape(16, 3) @ R.T
    values = [kk for kk in range(16) if hermite.node_of(kk)[1] == 0]
    moved[values] += [0.5, -0.2, 1.0]
    scale = np.abs(element.force(perturbed(1))).max()
    assert abs(element.energy(moved.ravel())[0]) < 1e-20 * scale
    assert np.abs(element.force(moved.ravel())).max() < 1e-9 * scale


def test_cylinder_energy_density_is_D11_over_2R2():
    R, p1 = 0.15, 0.07
    q = np.array([np.cos(p1 / R), 0, np.sin(p1 / R), 0, 1, 0,
                  -np.sin(p1 / R) / R, 0, np.cos(p1 / R) / R, 0, 0, 0, 0, 0, 0])
    assert abs(k.energy_density(q, P) / (D[0] / (2 * R**2)) - 1) < 1e-12
    out = np.empty(6)
    k.strain_curvature(q, out)
    assert np.abs(out[:3]).max() < 1e-15 and abs(out[3] * R - 1) < 1e-14


def test_flat_tangent_is_the_bogner_fox_schmit_plate(element):
    _, K = element.force_tangent(flat())
    z = np.arange(2, 48, 3)
    assert rel(K[0][np.ix_(z, z)], ref.bfs_bending_stiffness(A, B, E, NU, H)) < 1e-10


def test_batches_reproduce_single_elements(element):
    e = perturbed(12)
    Q, K = element.force_tangent(e)
    Q5, K5 = element.force_tangent(e[5])
    assert np.array_equal(Q[5], Q5[0]) and np.array_equal(K[5], K5[0])


def test_batches_on_threads_and_on_one_reproduce_single_elements(element):
    # From kernels.PARALLEL_TANGENTS (tangents) and PARALLEL_FORCES elements (forces,
    # energies) a batch runs on threads, below on one: the same numbers either way.
    n = max(k.PARALLEL_FORCES, k.PARALLEL_TANGENTS) + 3
    e = perturbed(n)
    Q, K = element.force_tangent(e)
    F, U = element.force(e), element.energy(e)
    for i in (0, n // 2, n - 1):
        Qi, Ki = element.force_tangent(e[i])
        assert np.array_equal(Q[i], Qi[0]) and np.array_equal(K[i], Ki[0])
        assert np.array_equal(F[i], element.force(e[i])[0]) and U[i] == element.energy(e[i])[0]
    small = k.PARALLEL_TANGENTS - 1         # (tangents on one thread, forces too)
    assert np.array_equal(element.force_tangent(e[:small])[1], K[:small])


def test_gauss_rule_is_configurable_and_exact_for_the_mass():
    # A 3×3 and a 5×5 rule agree on the polynomial energy of a flat stretched plate.
    e = flat() * 1.01
    U3 = PlateElement(A, B, H, D, gauss=3).energy(e)
    U5 = PlateElement(A, B, H, D, gauss=5).energy(e)
    assert abs(U3[0] / U5[0] - 1) < 1e-12
    el = PlateElement(A, B, H, D)
    M = el.mass(3.02)
    # Kinetic energy of a rigid translation with velocity v: ½ m |v|².
    v = np.array([0.3, -1.2, 2.0])
    edot = np.zeros(48)
    values = [kk for kk in range(16) if hermite.node_of(kk)[1] == 0]
    for kk in values:
        edot[3 * kk:3 * kk + 3] = v
    assert abs(0.5 * edot @ M @ edot / (0.5 * 3.02 * A * B * v @ v) - 1) < 1e-14
    g = np.array([0, 0, -9.81])
    assert abs(edot @ el.gravity(3.02, g) / (3.02 * A * B * v @ g) - 1) < 1e-14


def test_shape_functions_interpolate_positions():
    e = flat()
    S = shape_functions(0.02, 0.07, A, B)
    assert rel(S @ e.reshape(16, 3), np.array([0.02, 0.07, 0.0])) < 1e-15


def test_wrapper_rejects_bad_arrays_with_clear_errors(element):
    with pytest.raises(ValueError, match=r"e: expected shape \(\.\.\., 48\), got \(47,\)"):
        element.force(np.zeros(47))
    with pytest.raises(TypeError, match="e: expected float64 values, got dtype int64"):
        element.force(np.zeros(48, dtype=np.int64))
    with pytest.raises(ValueError, match="gauss = 11: expected an integer from 1 to 10"):
        PlateElement(A, B, H, D, gauss=11)
    with pytest.raises(ValueError, match=r"Q: expected shape \(2, 48\), got \(3, 48\)"):
        k.element_force(np.zeros((2, 48)), element.ta, element.wa, element.tb, element.wb, P,
                        np.zeros((3, 48)))
