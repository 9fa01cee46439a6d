"""Plates against published solutions: Timoshenko, Navier, Leissa, Euler–Bernoulli, the elastica."""
import numpy as np
import pytest

from ancf.case import Damping, EdgeLoad, PointLoad, PressureLoad
from ancf.model import PlateModel
from ancf.solvers import natural_modes, solve_static
from ancf.testing import strip

E, NU, H, RHO = 2.1e11, 0.3, 0.01, 7800
D = E * H**3 / (12 * (1 - NU**2))
ALL_EDGES = ("p1=0", "p1=a", "p2=0", "p2=b")


def centre_deflection(bc, n, q=1.0, a=1.0):
    """Linear regime: w ≈ 2e-7 m on a 10 mm plate."""
    m = PlateModel(a, a, H, n, n, RHO, E, nu12=NU, boundaries=[(e, bc) for e in ALL_EDGES],
                   gravity=(0, 0, 0), loads=[PressureLoad(q)])
    x = m.full(solve_static(m, load_steps=1).u)
    return -(m.point_matrix([(a / 2, a / 2)]) @ x)[2] / (q * a**4 / D)


def navier_simply_supported_centre(terms=199):
    """w_c D/(q a⁴) of a simply supported square plate by Navier's double series."""
    m = np.arange(1, terms + 1, 2)
    M, N = np.meshgrid(m, m)
    sign = (-1.0) ** ((M + N) // 2 - 1)
    return 16 / np.pi**6 * np.sum(sign / (M * N * (M**2 + N**2) ** 2))


def test_simply_supported_square_plate_matches_timoshenko_and_converges():
    exact = navier_simply_supported_centre()
    assert abs(exact / 0.00406 - 1) < 1e-3           # the series reproduces Timoshenko's table
    w = {n: centre_deflection("simply-supported", n) for n in (2, 4, 8)}
    assert abs(w[8] / 0.00406 - 1) < 0.005
    err = {n: abs(w[n] - exact) for n in w}
    # Bogner–Fox–Schmit: deflection error O(h⁴); the observed order shows it.
    assert np.log2(err[2] / err[4]) > 3.5 and np.log2(err[4] / err[8]) > 3.5
    assert w[2] > w[4] > w[8] > exact * (1 - 1e-6)    # converges from above, as in DESIGN.md


def test_clamped_square_plate_matches_timoshenko():
    w = {n: centre_deflection("clamped", n) for n in (2, 4, 8)}
    assert abs(w[8] / 0.00126 - 1) < 0.005
    assert abs(w[4] - w[8]) < 0.1 * abs(w[2] - w[4])   # converged by 8 × 8


def test_cantilever_square_plate_frequencies_match_leissa():
    m = PlateModel(1.0, 1.0, H, 8, 8, RHO, E, nu12=NU, boundaries=[("p1=0", "clamped")], gravity=(0, 0, 0))
    f = natural_modes(m, 3).frequencies_hz
    lam = 2 * np.pi * f * np.sqrt(RHO * H / D)
    assert np.all(np.abs(lam / np.array([3.492, 8.525, 21.43]) - 1) < 0.01), lam


def test_strip_with_the_papers_data_matches_euler_bernoulli():
    # Table II: E = 189 GPa, ρ = 7554 kg/m³, h = 0.4 mm, l = 0.4 m; eq. 37 with β1 = 1.875.
    m = strip(n1=8, gravity=(0, 0, 0))
    f1 = natural_modes(m, 1).frequencies_hz[0]
    euler_bernoulli = 1.8751**2 * np.sqrt(189e9 * 4e-4**2 / 12 / (7554 * 0.4**4)) / (2 * np.pi)
    assert abs(euler_bernoulli / 2.02 - 1) < 0.005
    assert abs(f1 / euler_bernoulli - 1) < 0.005


def test_cantilever_strip_under_a_tip_load_follows_the_elastica():
    L, b, h, E_s = 1.0, 0.1, 0.01, 1e9
    P = E_s * b * h**3 / 12 / L**2                       # P L² / EI = 1
    m = PlateModel(L, b, h, 8, 1, 1000, E_s, nu12=0.0, boundaries=[("p1=0", "clamped")],
                   gravity=(0, 0, 0), loads=[EdgeLoad("p1=a", (0, 0, -P / b))])
    tip = (m.point_matrix([(L, b / 2)]) @ m.full(solve_static(m, load_steps=5).u))
    assert abs(-tip[2] / L / 0.3017 - 1) < 0.005          # Bisshopp–Drucker
    assert abs((L - tip[0]) / L / 0.0564 - 1) < 0.005


def test_static_step_cutting_reaches_a_deflection_of_the_plates_length():
    # One load step is too much for Newton from the flat state; halving gets there.
    L, b, h, E_s = 1.0, 0.1, 0.01, 1e9
    P = 10 * E_s * b * h**3 / 12 / L**2                   # P L² / EI = 10: tip drop ≈ 0.81 L
    m = PlateModel(L, b, h, 8, 1, 1000, E_s, nu12=0.0, boundaries=[("p1=0", "clamped")],
                   gravity=(0, 0, 0), loads=[EdgeLoad("p1=a", (0, 0, -P / b))])
    result = solve_static(m, load_steps=1, max_iter=12)
    tip = m.point_matrix([(L, b / 2)]) @ m.full(result.u)
    assert result.load_steps > 1
    assert abs(-tip[2] / L / 0.8106 - 1) < 0.01           # elastica, PL²/EI = 10


def test_loads_sum_to_the_applied_resultant():
    m = PlateModel(0.4, 0.2, 4e-4, 3, 2, 7554, 189e9, nu12=0.3, gravity=(0, 0, -9.81),
                   loads=[EdgeLoad("p2=b", (1.0, 0, 0)),
                          PointLoad((0.13, 0.07), (0, 2.0, 0)), PressureLoad(5.0)])
    values = np.flatnonzero((m.free % 12) < 3)             # free plate: every coordinate is free
    total = np.array([m.F[values[values % 3 == c]].sum() for c in range(3)])
    mass = 7554 * 0.4 * 0.2 * 4e-4
    assert np.allclose(total, [0.4 * 1.0, 2.0, -9.81 * mass - 5.0 * 0.08], rtol=1e-12)


def test_orthotropic_plate_bends_by_its_stiffer_direction():
    # A strip along p1 feels E11 only (ν12 = 0): f1 scales with √E11.
    f = []
    for E11, E22 in ((100e9, 10e9), (400e9, 10e9)):
        m = PlateModel(0.4, 0.02, 4e-4, 6, 1, 7554, E11, E22, 4e9, 0.0, boundaries=[("p1=0", "clamped")],
                       gravity=(0, 0, 0))
        f.append(natural_modes(m, 1).frequencies_hz[0])
    assert abs(f[1] / f[0] - 2) < 1e-3


@pytest.mark.parametrize("model", ["quadratic", "quadratic-mass", "mass-proportional"])
def test_damping_jacobians_match_finite_differences(model):
    d = Damping(model, alpha=0.3, alpha1=0.53, alpha2=3.61, beta1=0.17, beta2=0.85)
    m = PlateModel(0.4, 0.2, 4e-4, 3, 2, 7554, 189e9, nu12=0.3, boundaries=[("p1=0", "clamped")], damping=d)
    v = np.random.default_rng(1).standard_normal(m.n)
    Q, C = m.damping_force(v)
    step = 1e-6
    fd = np.array([(m.damping_force(v + step * e, False)[0] - m.damping_force(v - step * e,
                                                                              False)[0]) / (2 * step)
                   for e in np.eye(m.n)]).T
    assert np.abs(C.toarray() - fd).max() < 1e-6 * np.abs(fd).max()
    assert float(Q @ v) > 0                                # it dissipates


def test_reference_state_interpolates_the_flat_plate():
    m = PlateModel(0.4, 0.2, 4e-4, 5, 3, 7554, 189e9, nu12=0.3)
    pts = np.random.default_rng(3).uniform([0, 0], [0.4, 0.2], (20, 2))
    pos = (m.point_matrix(pts) @ m.x0).reshape(-1, 3)
    assert np.abs(pos - np.c_[pts, np.zeros(20)]).max() < 1e-15
    assert abs(m.strain_energy(m.u0())) < 1e-20 and np.abs(m.internal_force(m.u0())).max() < 1e-6


def test_the_point_maps_derivatives_are_those_of_the_positions():
    # point_matrix(points, order) against central differences of point_matrix(points) on a
    # deformed plate, at points inside elements (the map is bicubic there; C¹ across edges),
    # and the far edges' points found (they belong to the elements below them).
    m = PlateModel(0.4, 0.2, 4e-4, 5, 3, 7554, 189e9, nu12=0.3)
    rng = np.random.default_rng(4)
    x = m.x0 + 1e-2 * rng.standard_normal(m.x0.shape)
    cells = rng.integers(0, [5, 3], (30, 2))
    pts = (cells + rng.uniform(0.1, 0.9, (30, 2))) * [0.08, 0.2 / 3]
    h = 1e-4

    def at(shift, order=(0, 0)):
        return (m.point_matrix(pts + shift, order) @ x).reshape(-1, 3)
    e1, e2 = np.array([h, 0.0]), np.array([0.0, h])
    expected = {(1, 0): (at(e1) - at(-e1)) / (2 * h), (0, 1): (at(e2) - at(-e2)) / (2 * h),
                (2, 0): (at(e1) - 2 * at(0 * e1) + at(-e1)) / h**2,
                (0, 2): (at(e2) - 2 * at(0 * e2) + at(-e2)) / h**2,
                (1, 1): (at(e1 + e2) - at(e1 - e2) - at(e2 - e1) + at(-e1 - e2)) / (4 * h * h)}
    for order, fd in expected.items():
        assert np.abs(at(0 * e1, order) - fd).max() < 1e-5 * np.abs(fd).max(), order    # (h² terms: 1e-6)
    corners = (m.point_matrix([(0.4, 0.2), (0.0, 0.0)]) @ m.x0).reshape(-1, 3)
    assert np.abs(corners - [[0.4, 0.2, 0.0], [0.0, 0.0, 0.0]]).max() < 1e-15
    with pytest.raises(ValueError, match=r"point \(0.5, 0.1\) is outside the 0.4 × 0.2 plate"):
        m.point_matrix([(0.1, 0.1), (0.5, 0.1)])
