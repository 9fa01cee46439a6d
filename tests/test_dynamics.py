"""Implicit time integration: energy, period, numerical damping, Newton variants."""
import numpy as np
import pytest
from signals import period

from ancf.case import Damping
from ancf.dynamic import Integrator, coefficients
from ancf.solvers import natural_modes
from ancf.testing import strip


def integrate(model, dt, steps, **kw):
    integ = Integrator(model, dt, **kw)
    s = integ.initial_state()
    P = model.point_matrix([(0.4, 0.01)])
    t, z, energy = [], [], []
    for _ in range(steps):
        s = integ.advance(s, dt)
        t.append(s.t)
        z.append((P @ model.full(s.u))[2])
        energy.append(integ.energies(s))
    return integ, np.array(t), np.array(z), energy


@pytest.mark.parametrize("newton", ["full", "modified"])
def test_trapezoidal_limit_keeps_energy_and_the_modal_period(newton):
    # A small free vibration (dropped from flat under 1e-3 m/s² of gravity) over 20 periods.
    m = strip()
    T = 1 / natural_modes(m, 1).frequencies_hz[0]
    integ, t, z, energy = integrate(m, T / 100, 2000, rho_inf=1.0, newton=newton, tol=1e-10)
    total = np.array([e["total"] for e in energy])
    swing = max(e["strain"] for e in energy)
    assert np.abs(total).max() < 1e-3 * swing
    # Trapezoidal period elongation is (ωh)²/12 = 0.033 % here.
    assert abs(period(t, z) / T - 1 - (2 * np.pi / 100) ** 2 / 12) < 2e-4
    if newton == "modified":
        assert integ.timing.factorizations < 0.02 * integ.timing.steps   # the factorisation is reused


@pytest.mark.parametrize("method,rho", [("generalized-alpha", 0.5), ("hht-alpha", 0.6)])
def test_numerical_damping_dissipates_high_frequencies_only(method, rho):
    m = strip()
    T = 1 / natural_modes(m, 1).frequencies_hz[0]
    _, t, z, energy = integrate(m, T / 50, 500, rho_inf=rho, method=method)
    amp = lambda w: w.max() - w.min()  # noqa: E731
    first, last = amp(z[:50]), amp(z[-50:])
    assert 0.9 < last / first < 1.0        # a resolved mode loses a little
    total = np.array([e["total"] for e in energy])
    assert total[-1] < 0                   # and the scheme only ever takes energy out


def test_air_drag_energy_balance():
    d = Damping("quadratic", alpha1=0.53, alpha2=3.61)
    m = strip(gravity=(0, 0, -9.81), damping=d)
    _, _, z, energy = integrate(m, 2e-3, 300, rho_inf=1.0, tol=1e-10)
    dissipated = energy[-1]["dissipated"]
    assert dissipated > 0
    # Work done by drag is accounted: kinetic + strain + external + dissipated stays constant.
    total = np.array([e["total"] for e in energy])
    assert np.abs(total).max() < 2e-3 * max(e["strain"] for e in energy)


@pytest.mark.parametrize("method,rho", [("generalized-alpha", 0.0), ("generalized-alpha", 1.0),
                                        ("hht-alpha", 0.5), ("hht-alpha", 1.0)])
def test_coefficients_are_second_order_and_unconditionally_stable(method, rho):
    am, af, gamma, beta = coefficients(method, rho)
    assert abs(gamma - (0.5 + af - am)) < 1e-15                # second order
    assert am <= af <= 0.5 and beta >= 0.25 + 0.5 * (af - am)  # stability (Chung & Hulbert)


def test_newton_failure_names_the_time_the_residual_and_what_to_try():
    m = strip(gravity=(0, 0, -9.81))
    integ = Integrator(m, 0.05, max_iter=1, tol=1e-14)
    with pytest.raises(Exception, match=r"t = 0 -> 0.00625 s: residual .* try a smaller \[solver\] dt"):
        integ.advance(integ.initial_state(), 0.05)


def test_modes_about_a_static_state_match_small_vibrations_about_it():
    # Gravity along the strip's length (x) pulls the cantilever taut; bending about that
    # state is stiffer. The integrator, started on the static state with a small push in
    # the first mode, oscillates with the modal solver's period about that state.
    from ancf.solvers import solve_static
    m = strip(gravity=(200.0, 0, 0))
    flat = natural_modes(m, 1).frequencies_hz[0]
    us = solve_static(m).u
    modal = natural_modes(m, 1, us)
    f = modal.frequencies_hz[0]
    assert f > 1.1 * flat
    T = 1 / f
    integ = Integrator(m, T / 100, rho_inf=1.0, tol=1e-10)
    s = integ.initial_state(us, 1e-3 * modal.shapes[0])
    P = m.point_matrix([(0.4, 0.01)])
    t, z = [], []
    for _ in range(500):
        s = integ.advance(s, T / 100)
        t.append(s.t)
        z.append((P @ m.full(s.u))[2])
    measured = period(np.array(t), np.array(z))
    assert abs(measured / T - 1 - (2 * np.pi / 100) ** 2 / 12) < 1e-3
