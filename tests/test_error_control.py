"""Error-controlled steps ([solver] tol_time) on a vibration whose solution is known."""
import numpy as np
import pytest

from ancf.dynamic import Integrator, StepControl
from ancf.solvers import natural_modes, single_thread_blas
from ancf.testing import strip


def modal_run(tol, periods=1.0):
    # A clamped strip vibrating in its first mode, 10 µm at the tip, without gravity: the
    # linear solution is q0 + A φ cos ωt. ρ∞ = 0.9 damps the membrane modes that round-off
    # and the (tiny) nonlinearity excite, which the estimate would otherwise see.
    m = strip(gravity=(0, 0, 0))
    mode = natural_modes(m, 1)
    omega, phi = 2 * np.pi * mode.frequencies_hz[0], mode.shapes[0]
    P = m.point_matrix([(0.4, 0.01)])
    tip = lambda u: (P @ m.full(u))[2]  # noqa: E731
    A = 1e-5 / abs(tip(m.q0() + phi) - tip(m.q0()))
    integ = Integrator(m, 1e-4, rho_inf=0.9, tol=1e-12)
    control = StepControl(tol, 1.0)
    s = integ.initial_state(m.q0() + A * phi)
    t_end = periods * 2 * np.pi / omega
    h, steps, worst = 1e-4, 0, 0.0
    with single_thread_blas():
        while s.t < t_end:
            s, h = control.step(integ, s, min(h, t_end - s.t))
            steps += 1
            exact = tip(m.q0() + A * phi * np.cos(omega * s.t))
            worst = max(worst, abs(tip(s.u) - exact))
    return worst, steps, control, m.length


@pytest.mark.parametrize("tol", [1e-7, 1e-8])
def test_error_control_meets_its_tolerance_on_a_known_solution(tol):
    worst, steps, control, length = modal_run(tol)
    # Each step's local error is kept within tol·length, so the error of the tip against
    # the exact vibration stays within the sum of the steps' allowances.
    assert worst <= steps * tol * length
    assert control.rejected <= 2


def test_a_tighter_tolerance_costs_steps_as_the_third_order_estimate_says():
    _, n1, _, _ = modal_run(1e-7)
    _, n2, _, _ = modal_run(1e-8)
    # The local error is O(h³), so h ∝ tol^(1/3): ten times tighter is 10^(1/3) = 2.15 times
    # the steps (the first hundred-odd steps ramp up from dt = 0.1 ms alike in both).
    assert 1.7 < n2 / n1 < 2.7


def test_a_case_with_tol_time_runs_under_error_control(tmp_path):
    import json

    from ancf import parse_case, run
    from ancf.case import CaseError
    data = {"plate": {"length": 0.4, "width": 0.02, "thickness": 4e-4},
            "material": {"density": 7554, "E": 189e9, "nu": 0.0}, "mesh": {"n1": 2, "n2": 1},
            "boundary": [{"edge": "p1=0", "type": "clamped"}],
            "solver": {"dt": 1e-3, "t_end": 0.05, "tol_time": 1e-6},
            "output": {"points": [[0.4, 0.01]], "vtk_every": 0, "plot": False}}
    summary = run(parse_case(data), tmp_path, progress=False)
    assert summary["status"] == "ok" and summary["t"] == pytest.approx(0.05, abs=1e-12)
    assert json.loads((tmp_path / "summary.json").read_text())["error_control"]["tol_time"] == 1e-6
    data["solver"] = {"dt": 1e-3, "t_end": 0.05, "dt_max": 1e-2}
    with pytest.raises(CaseError, match="dt_max"):
        parse_case(data)


def test_the_newton_tolerance_follows_tol_time(tmp_path):
    from ancf import parse_case, run
    from ancf.case import Solver
    assert Solver().step_tol == 1e-8 and Solver(tol_time=1e-5).step_tol == pytest.approx(1e-6)
    assert Solver(tol_time=1e-5, tol=1e-10).step_tol == 1e-10     # an explicit tol is kept
    assert Solver(tol_time=1e-10).step_tol == pytest.approx(1e-11)  # and tighter ones follow
    data = {"plate": {"length": 0.4, "width": 0.02, "thickness": 4e-4},
            "material": {"density": 7554, "E": 189e9, "nu": 0.0}, "mesh": {"n1": 4, "n2": 1},
            "boundary": [{"edge": "p1=0", "type": "clamped"}],
            "solver": {"dt": 1e-3, "t_end": 0.1, "tol_time": 1e-5},
            "output": {"points": [[0.4, 0.01]], "vtk_every": 0, "plot": False}}
    loose = run(parse_case(data), tmp_path / "loose", progress=False)
    data["solver"]["tol"] = 1e-9
    tight = run(parse_case(data), tmp_path / "tight", progress=False)
    assert loose["error_control"]["newton_tol"] == pytest.approx(1e-6)
    assert tight["error_control"]["newton_tol"] == 1e-9
    # Fewer iterations, and the tip where the tight run has it within Newton's share of the
    # local error over the steps (their controllers, seeing estimates a Newton error apart,
    # take 72 and 71 steps).
    assert loose["timing"]["newton_iterations"] < 0.8 * tight["timing"]["newton_iterations"]
    assert abs(loose["steps"] - tight["steps"]) <= 2
    z = [s["points"][0]["position"][2] for s in (loose, tight)]
    assert abs(z[0] - z[1]) <= tight["steps"] * 0.1 * 1e-5 * 0.4
    assert abs(z[0] - z[1]) > 0     # (the two runs did differ)
