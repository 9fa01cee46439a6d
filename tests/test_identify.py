"""Identification: damping from a decay, Young's modulus from the strip's frequency."""
import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from ancf.derive import van_der_pol
from ancf.identify import drag_coefficients, fit_damping, peaks, van_der_pol_amplitude, youngs_modulus


def test_auxiliary_problem_constants_are_the_papers():
    assert van_der_pol.mass_coefficient() == sp.Rational(104, 405)
    assert van_der_pol.cubic_coefficient() == sp.Rational(2336, 12285)
    assert abs(float(van_der_pol.drag_ratio()) - 0.74) < 1e-3


def test_table_two_frequency_gives_189_gpa():
    E = youngs_modulus(2.02, 0.4, 4e-4, 7554)
    assert abs(E / 189e9 - 1) < 5e-3


def test_table_one_alphas_imply_a_surface_density_of_about_3_1():
    a1, a2 = drag_coefficients(0.17, 0.85, 3.02)            # Table II's μ = ρh
    assert abs(a1 - 0.513) < 1e-3 and abs(a2 - 3.47) < 1e-2  # not quite Table I's 0.53, 3.61
    a1, a2 = drag_coefficients(0.17, 0.85, 3.13)
    assert abs(a1 / 0.53 - 1) < 0.01 and abs(a2 / 3.61 - 1) < 0.01


def decay(beta1, beta2, omega0, A0, t_end):
    rhs = lambda t, y: [y[1], -omega0**2 * y[0] - beta1 * y[1] - beta2 * y[1] * abs(y[1])]  # noqa: E731
    t = np.linspace(0, t_end, 40001)
    sol = solve_ivp(rhs, (0, t_end), [A0, 0.0], t_eval=t, rtol=1e-10, atol=1e-12, method="DOP853")
    return sol.t, sol.y[0]


@pytest.mark.parametrize("beta1,beta2", [(0.17, 0.85), (0.3, 0.0), (0.02, 2.0)])
def test_fit_recovers_the_damping_of_a_simulated_decay(beta1, beta2):
    omega0, A0 = 2 * np.pi * 2.0, 0.1
    t, z = decay(beta1, beta2, omega0, A0, 20.0)
    tp, Ap = peaks(t, z)
    assert len(tp) > 70
    fit = fit_damping(tp, Ap, omega0)
    assert abs(fit.beta1 - beta1) < 0.03 * max(beta1, 0.1)
    assert abs(fit.beta2 - beta2) < 0.05 * max(beta2, 0.2)
    assert fit.rms < 0.01 * A0


def test_amplitude_law_limits():
    t = np.linspace(0, 5, 11)
    lin = van_der_pol_amplitude(t, 0.1, 10.0, 0.4, 0.0)
    assert np.allclose(lin, 0.1 * np.exp(-0.2 * t), rtol=1e-13)
    quad = van_der_pol_amplitude(t, 0.1, 10.0, 0.0, 1.0)
    assert np.allclose(quad, 0.1 / (1 + 4 * 10.0 * 0.1 * t / (3 * np.pi)), rtol=1e-13)
    assert np.allclose(van_der_pol_amplitude(t, 0.1, 10.0, 1e-9, 1.0), quad, rtol=1e-6)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="need at least 3 peaks"):
        fit_damping([0.0, 1.0], [1.0, 0.5], 10.0)
    with pytest.raises(ValueError, match="omega0 = -1"):
        fit_damping([0.0, 1.0, 2.0], [1.0, 0.5, 0.3], -1)
