"""Tests of the independent NumPy plate element (ancf.testing, runtime/testing.py)."""

import numpy as np
import pytest

from ancf import testing as ref

NORMALIZATIONS = ["cubed", "unit"]

# the paper's plate, one element of the 6 x 2 mesh
A, B, H = 0.4 / 6, 0.1, 4e-4
E_MOD, NU = 189e9, 0.3


def _rel_max(x, y):
    return np.max(np.abs(x - y)) / np.max(np.abs(y))


def _random_q(rng, n):
    """Local vectors near a mildly deformed state: slopes ~ e_x, e_y, curvatures O(1)."""
    Q = np.zeros((n, 5, 3))
    Q[:, 0] = [1.0, 0.0, 0.0]
    Q[:, 1] = [0.0, 1.0, 0.0]
    Q[:, :2] += 0.2 * rng.standard_normal((n, 2, 3))
    Q[:, 2:] = rng.standard_normal((n, 3, 3))
    return Q.reshape(n, 15)


def _skew(x):
    return np.array([[0, -x[2], x[1]], [x[2], 0, -x[0]], [-x[1], x[0], 0]])


def _rigid_motion(e, R, t):
    """Apply x -> R x + t to the nodal vector (positions get t, derivative vectors don't)."""
    E = e.reshape(-1, 4, 4, 3) @ R.T
    E[:, 0::2, 0::2] += t  # value-value functions: positions
    return E.reshape(-1, 48)


# --------------------------------------------------------------------------------------
# 1. density derivatives vs finite differences
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("normalization", NORMALIZATIONS)
def test_density_gradient_and_hessian_vs_finite_differences(normalization):
    rng = np.random.default_rng(1)
    # O(1) rigidities and h = 1 so that the membrane and bending parts are comparable
    D = (1.3, 0.8, 0.45, 0.35)
    h = 1.0
    q = _random_q(rng, 8)
    d = 1e-5
    steps = d * np.eye(15)[:, None, :]  # (15, 1, 15)

    G = ref.energy_density_gradient(q, D, h, normalization)
    Wp = ref.energy_density(q + steps, D, h, normalization)  # (15, 8)
    Wm = ref.energy_density(q - steps, D, h, normalization)
    G_fd = ((Wp - Wm) / (2 * d)).T
    assert _rel_max(G, G_fd) < 1e-6
    # each part must be tested: the bending blocks alone too
    assert _rel_max(G[:, 6:], G_fd[:, 6:]) < 1e-6

    Hs = ref.energy_density_hessian(q, D, h, normalization)
    Gp = ref.energy_density_gradient(q + steps, D, h, normalization)  # (15, 8, 15)
    Gm = ref.energy_density_gradient(q - steps, D, h, normalization)
    H_fd = ((Gp - Gm) / (2 * d)).transpose(1, 0, 2)  # (8, 15, 15): [n, i, j] = d2W/dq_i dq_j
    assert _rel_max(Hs, H_fd) < 1e-6
    assert _rel_max(Hs[:, 6:, 6:], H_fd[:, 6:, 6:]) < 1e-6
    assert _rel_max(Hs[:, :6, 6:], H_fd[:, :6, 6:]) < 1e-6
    np.testing.assert_allclose(Hs, Hs.transpose(0, 2, 1), rtol=0, atol=1e-13 * np.abs(Hs).max())


def test_density_leading_shape_and_normalizations_differ():
    rng = np.random.default_rng(2)
    D, h = (1.0, 1.0, 0.35, 0.3), 1.0
    q = _random_q(rng, 6).reshape(2, 3, 15)
    assert ref.energy_density(q, D, h).shape == (2, 3)
    assert ref.energy_density_gradient(q, D, h).shape == (2, 3, 15)
    assert ref.energy_density_hessian(q, D, h).shape == (2, 3, 15, 15)
    np.testing.assert_allclose(ref.energy_density(q, D, h).reshape(6),
                               ref.energy_density(q.reshape(6, 15), D, h), rtol=1e-15)
    # |n| != 1 here, so the two curvature definitions must give different energies
    Wc = ref.energy_density(q, D, h, "cubed")
    Wu = ref.energy_density(q, D, h, "unit")
    assert np.all(np.abs(Wc - Wu) > 1e-6 * np.abs(Wu))


# --------------------------------------------------------------------------------------
# 2. element force and tangent vs finite differences
# --------------------------------------------------------------------------------------
def _perturbed_flat(rng, scale=1.0):
    e = ref.flat_element(A, B)
    E = e.reshape(4, 4, 3).copy()
    E[0::2, 0::2] += scale * 1e-3 * rng.standard_normal((2, 2, 3))   # positions (m)
    E[1::2, 0::2] += scale * 1e-2 * rng.standard_normal((2, 2, 3))   # slopes
    E[0::2, 1::2] += scale * 1e-2 * rng.standard_normal((2, 2, 3))
    E[1::2, 1::2] += scale * 1e-1 * rng.standard_normal((2, 2, 3))   # mixed (1/m)
    return E.reshape(1, 48)


@pytest.mark.parametrize("normalization", NORMALIZATIONS)
def test_element_force_and_tangent_vs_finite_differences(normalization):
    rng = np.random.default_rng(3)
    el = ref.ReferencePlateElement(A, B, H, ref.rigidities(E_MOD, NU, H),
                                   normalization=normalization)
    e = _perturbed_flat(rng)
    d = 1e-6
    steps = d * np.eye(48)

    Qf, K = el.force_tangent(e)
    np.testing.assert_allclose(el.force(e), Qf, rtol=0, atol=1e-14 * np.abs(Qf).max())
    Q_fd = (el.energy(e + steps) - el.energy(e - steps)) / (2 * d)
    assert _rel_max(Qf[0], Q_fd) < 1e-6

    K_fd = (el.force(e + steps) - el.force(e - steps)) / (2 * d)  # row i = dQ/de_i
    assert _rel_max(K[0], K_fd.T) < 1e-6
    np.testing.assert_allclose(K[0], K[0].T, rtol=0, atol=1e-12 * np.abs(K).max())

    # the transverse (bending) block is tiny next to the membrane one: check it on its own
    z = np.arange(2, 48, 3)
    assert _rel_max(K[0][np.ix_(z, z)], K_fd.T[np.ix_(z, z)]) < 1e-6


def test_element_is_vectorised_consistently():
    rng = np.random.default_rng(4)
    el = ref.ReferencePlateElement(A, B, H, ref.rigidities(E_MOD, NU, H), chunk=2)
    e = np.concatenate([_perturbed_flat(rng) for _ in range(5)])
    U = el.energy(e)
    Qf, K = el.force_tangent(e)  # chunk=2: three batches
    for i in range(5):
        Ui = el.energy(e[i:i + 1])
        Qi, Ki = el.force_tangent(e[i:i + 1])
        np.testing.assert_allclose(U[i], Ui[0], rtol=1e-14)
        np.testing.assert_allclose(Qf[i], Qi[0], rtol=0, atol=1e-13 * np.abs(Qi).max())
        np.testing.assert_allclose(K[i], Ki[0], rtol=0, atol=1e-13 * np.abs(Ki).max())
    # energy = quadrature of the density at the local vectors; q = B e with the explicit B
    q = el.local_vectors(e)
    np.testing.assert_allclose(q, np.einsum("pij,nj->npi", el.B, e), rtol=0,
                               atol=1e-13 * np.abs(q).max())
    W = ref.energy_density(q, el.rigidities, H)
    np.testing.assert_allclose(U, W @ el.weights, rtol=1e-13)
    assert np.isclose(el.weights.sum(), A * B, rtol=1e-14)


# --------------------------------------------------------------------------------------
# 3. rigid-body invariance
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("normalization", NORMALIZATIONS)
def test_rigid_body_motion(normalization):
    rng = np.random.default_rng(5)
    el = ref.ReferencePlateElement(A, B, H, ref.rigidities(E_MOD, NU, H),
                                   normalization=normalization)
    R = ref.rotation(rng.standard_normal(3), 1.0)
    t = np.array([0.3, -1.2, 0.7])
    e0 = ref.flat_element(A, B, origin=(0.1, -0.05))[None]

    # reference scales: a unit-order deformation (10 % stretch plus bending)
    E = ref.flat_element(A, B).reshape(4, 4, 3).copy()
    E[..., 0] *= 1.1
    E[1::2, 1::2, 2] = 1.0
    e_def = E.reshape(1, 48)
    U_scale = el.energy(e_def)[0]
    Q_scale = np.abs(el.force(e_def)).max()
    K_scale = np.abs(el.force_tangent(e_def)[1]).max()
    assert U_scale > 0 and Q_scale > 0

    e_rig = _rigid_motion(e0, R, t)
    Q_rig, K_rig = el.force_tangent(e_rig)
    assert abs(el.energy(e_rig)[0]) < 1e-12 * U_scale
    assert np.abs(Q_rig).max() < 1e-9 * Q_scale
    # the tangent is not zero but has the six infinitesimal rigid-body modes in its null
    # space: translations (positions only) and rotations (omega x every nodal vector)
    trans = [_rigid_motion(np.zeros((1, 48)), np.eye(3), ax) for ax in np.eye(3)]
    rots = [(e_rig.reshape(16, 3) @ _skew(ax).T).reshape(1, 48) for ax in np.eye(3)]
    modes = np.concatenate(trans + rots)  # (6, 48), entries O(1)
    assert np.abs(K_rig[0] @ modes.T).max() < 1e-9 * K_scale
    assert np.abs(K_rig[0]).max() > 1e-3 * K_scale

    # a deformed state: energy invariant, force rotates with the body
    e1 = _perturbed_flat(rng)
    Q1 = el.force(e1)
    e1_rig = _rigid_motion(e1, R, t)
    np.testing.assert_allclose(el.energy(e1_rig), el.energy(e1), rtol=1e-11)
    Q1_rot = (Q1.reshape(16, 3) @ R.T).reshape(1, 48)
    np.testing.assert_allclose(el.force(e1_rig), Q1_rot, rtol=0, atol=1e-10 * np.abs(Q1).max())


def test_flat_element_local_vectors():
    el = ref.ReferencePlateElement(A, B, H, ref.rigidities(E_MOD, NU, H))
    q = el.local_vectors(ref.flat_element(A, B, origin=(2.0, 3.0))[None])
    expected = np.zeros(15)
    expected[0], expected[4] = 1.0, 1.0
    np.testing.assert_allclose(q[0], np.broadcast_to(expected, q[0].shape), atol=1e-12)
    # position interpolation at the Gauss points reproduces (p1, p2, 0) + origin
    s_a = ref.hermite(el.points[:, 0], A)[0]
    s_b = ref.hermite(el.points[:, 1], B)[0]
    S = np.einsum("pi,pj->pij", s_a, s_b).reshape(-1, 16)
    r = S @ ref.flat_element(A, B, origin=(2.0, 3.0)).reshape(16, 3)
    np.testing.assert_allclose(r[:, :2], el.points + [2.0, 3.0], rtol=1e-14)
    np.testing.assert_allclose(r[:, 2], 0.0, atol=1e-15)


# --------------------------------------------------------------------------------------
# 4. cylinder
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("normalization", NORMALIZATIONS)
def test_cylinder_density(normalization):
    D = ref.rigidities(E_MOD, NU, H)
    R = 0.37
    th = np.linspace(0.0, 2.0, 11)  # theta = p1 / R
    c, s, z = np.cos(th), np.sin(th), np.zeros_like(th)
    r1 = np.stack([c, z, s], -1)
    r2 = np.stack([z, 1 + z, z], -1)
    r11 = np.stack([-s / R, z, c / R], -1)
    q = np.concatenate([r1, r2, r11, np.zeros((11, 6))], axis=-1)
    W = ref.energy_density(q, D, H, normalization)
    np.testing.assert_allclose(W, D[0] / (2 * R**2), rtol=1e-12)
    # membrane part zero: the same state with no bending stiffness has W ~ 0
    W_membrane = ref.energy_density(q, D, H, normalization) - 0.5 * D[0] / R**2
    assert np.abs(W_membrane).max() < 1e-12 * D[0] / R**2
    D_membrane_only = ref.energy_density(np.concatenate([r1, r2, np.zeros((11, 9))], -1), D, H)
    assert np.abs(D_membrane_only).max() < 1e-10 * D[0] / R**2


def test_cylinder_element_energy():
    """Hermite interpolation of a gently curved cylinder: U -> D11 a b / (2 R^2)."""
    D = ref.rigidities(E_MOD, NU, H)
    el = ref.ReferencePlateElement(A, B, H, D)
    R = 2.0
    E = np.zeros((4, 4, 3))
    for i, p1 in ((0, 0.0), (2, A)):
        th = p1 / R
        for j, p2 in ((0, 0.0), (2, B)):
            E[i, j] = (R * np.sin(th), p2, R * (1 - np.cos(th)))
            E[i + 1, j] = (np.cos(th), 0.0, np.sin(th))
            E[i, j + 1] = (0.0, 1.0, 0.0)
    U = el.energy(E.reshape(1, 48))[0]
    assert abs(U / (D[0] * A * B / (2 * R**2)) - 1) < 1e-3


# --------------------------------------------------------------------------------------
# 5. linear limit: Bogner-Fox-Schmit bending stiffness
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("normalization", NORMALIZATIONS)
def test_linear_limit_bfs_bending(normalization):
    el = ref.ReferencePlateElement(A, B, H, ref.rigidities(E_MOD, NU, H),
                                   normalization=normalization)
    _, K = el.force_tangent(ref.flat_element(A, B)[None])
    K = K[0]
    z = np.arange(2, 48, 3)
    xy = np.setdiff1d(np.arange(48), z)
    K_bfs = ref.bfs_bending_stiffness(A, B, E_MOD, NU, H)
    assert _rel_max(K[np.ix_(z, z)], K_bfs) < 1e-10
    # in-plane and transverse motions decouple at the flat state
    assert np.abs(K[np.ix_(xy, z)]).max() < 1e-12 * np.abs(K).max()


# --------------------------------------------------------------------------------------
# material helpers and input checks
# --------------------------------------------------------------------------------------
def test_rigidities():
    D11, D22, D12, D1122 = ref.rigidities(E_MOD, NU, H)
    assert np.isclose(D11, E_MOD * H**3 / (12 * (1 - NU**2)), rtol=1e-15) and D22 == D11
    assert np.isclose(D12, E_MOD / (2 * (1 + NU)) * H**3 / 6, rtol=1e-15)
    assert np.isclose(D1122, NU * D11, rtol=1e-15)
    # orthotropic with E11 = E22 = E, G12 = E / (2 (1 + nu)) is the isotropic case
    G = E_MOD / (2 * (1 + NU))
    np.testing.assert_allclose(ref.rigidities_orthotropic(E_MOD, E_MOD, G, NU, H),
                               (D11, D22, D12, D1122), rtol=1e-14)
    E11, E22, G12, nu12 = 140e9, 10e9, 5e9, 0.3
    O11, O22, O12, O1122 = ref.rigidities_orthotropic(E11, E22, G12, nu12, H)
    nu21 = nu12 * E22 / E11
    assert np.isclose(E11 * nu21, E22 * nu12)
    assert np.isclose(O11, E11 * H**3 / (12 * (1 - nu12 * nu21)), rtol=1e-15)
    assert np.isclose(O22, E22 * H**3 / (12 * (1 - nu12 * nu21)), rtol=1e-15)
    assert np.isclose(O12, G12 * H**3 / 6, rtol=1e-15)
    assert np.isclose(O1122, 0.5 * (O11 * nu21 + O22 * nu12), rtol=1e-15)
    assert np.isclose(O1122, nu12 * O22, rtol=1e-14)  # = nu21 D11 = nu12 D22


def test_input_validation():
    D = ref.rigidities(E_MOD, NU, H)
    el = ref.ReferencePlateElement(A, B, H, D)
    with pytest.raises(ValueError, match=r"\(n, 48\)"):
        el.energy(np.zeros(48))
    with pytest.raises(ValueError, match=r"\(n, 48\)"):
        el.force(np.zeros((2, 47)))
    with pytest.raises(ValueError, match="float64"):
        el.force_tangent(np.zeros((1, 48), dtype=np.float32))
    with pytest.raises(ValueError, match=r"\(\.\.\., 15\)"):
        ref.energy_density(np.zeros((3, 14)), D, H)
    with pytest.raises(ValueError, match="float64"):
        ref.energy_density_hessian(np.zeros((3, 15), dtype=int), D, H)
    with pytest.raises(ValueError, match="normalization"):
        ref.ReferencePlateElement(A, B, H, D, normalization="squared")
    with pytest.raises(ValueError, match="normalization"):
        ref.energy_density_gradient(_random_q(np.random.default_rng(0), 2), D, H, "none")
