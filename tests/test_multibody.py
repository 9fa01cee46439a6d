"""Rigid bodies and joints: Euler's equations, exact joint Jacobians, a tip mass on a strip."""
import numpy as np
import pytest
from signals import period

from ancf import kernels as mk
from ancf.dynamic import Integrator
from ancf.multibody import Mechanism, RigidBody
from ancf.testing import strip

rng = np.random.default_rng(11)


def G(p):
    e0, e1, e2, e3 = p
    return np.array([[-e1, e0, e3, -e2], [-e2, -e3, e0, e1], [-e3, e2, -e1, e0]])


def test_body_inertia_force_is_eulers_equations_in_euler_parameters():
    J = np.array([0.3, 0.5, 0.9])
    F, Fq, Fv, Fa = np.empty(4), np.empty((4, 4)), np.empty((4, 4)), np.empty((4, 4))
    for _ in range(5):
        p = rng.standard_normal(4)
        p /= np.linalg.norm(p)
        pd = rng.standard_normal(4)
        pd -= (pd @ p) * p                                     # tangent to pᵀp = 1
        pdd = rng.standard_normal(4)
        pdd -= (pdd @ p + pd @ pd) * p                         # and its second derivative
        mk.body_inertia(p, pd, pdd, J, F, Fq, Fv, Fa)
        w = 2 * G(p) @ pd                                      # body-frame angular velocity
        wd = 2 * G(p) @ pdd                                    # Ġ ṗ = 0
        torque = J * wd + np.cross(w, J * w)                   # Euler's equations
        # The generalized force of a body torque n' is 2 Gᵀ n'; what is left lies along p
        # (the normalisation constraint's reaction).
        rest = F - 2 * G(p).T @ torque
        assert np.linalg.norm(rest - (rest @ p) * p) < 1e-12 * np.linalg.norm(F)
        # Jacobians against finite differences.
        h = 1e-6
        for M, which in ((Fq, 0), (Fv, 1), (Fa, 2)):
            fd = np.empty((4, 4))
            for k in range(4):
                args = [p.copy(), pd.copy(), pdd.copy()]
                args[which][k] += h
                Fp = np.empty(4)
                mk.body_inertia(*args, J, Fp, np.empty((4, 4)), np.empty((4, 4)), np.empty((4, 4)))
                args[which][k] -= 2 * h
                Fm = np.empty(4)
                mk.body_inertia(*args, J, Fm, np.empty((4, 4)), np.empty((4, 4)), np.empty((4, 4)))
                fd[:, k] = (Fp - Fm) / (2 * h)
            assert np.abs(M - fd).max() < 1e-7 * max(1.0, np.abs(fd).max())


def strip_with_mass(joint="fixed", offset=(0.0, 0.0, 0.0), inertia=(1e-10, 1e-10, 1e-10), g=-1e-3, mass=0.26):
    plate = strip(gravity=(0, 0, g))
    body = RigidBody(mass, inertia, tuple(np.array([0.4, 0.01, 0.0]) + offset), (0.4, 0.01), joint, offset)
    return Mechanism(plate, [body])


@pytest.mark.parametrize("joint", ["fixed", "spherical", "revolute"])
def test_joint_jacobians_are_exact(joint):
    mech = strip_with_mass(joint, offset=(0.01, -0.005, 0.02))
    q0 = mech.q0()
    phi, _, _ = mech.constraints(q0)
    assert np.abs(phi).max() < 1e-15
    q = q0 + 1e-2 * rng.standard_normal(mech.n)
    _, J, _ = mech.constraints(q)
    h = 1e-7
    fd = np.array([(mech.constraints(q + h * e)[0] - mech.constraints(q - h * e)[0]) / (2 * h)
                   for e in np.eye(mech.n)]).T
    assert np.abs(J.toarray() - fd).max() < 1e-7 * np.abs(fd).max()


@pytest.mark.parametrize("joint", ["fixed", "spherical"])
def test_tip_mass_on_a_strip_vibrates_at_the_rayleigh_frequency(joint):
    mech = strip_with_mass(joint)
    EI = 189e9 * 0.02 * 4e-4**3 / 12
    m_strip = 7554 * 0.4 * 0.02 * 4e-4
    f = np.sqrt(3 * EI / 0.4**3 / (0.26 + 33 / 140 * m_strip)) / (2 * np.pi)
    T = 1 / f
    integ = Integrator(mech, T / 100, rho_inf=1.0, tol=1e-10)
    s = integ.initial_state()
    t, z, total, swing = [], [], [], 0.0
    for _ in range(600):
        s = integ.advance(s, T / 100)
        t.append(s.t)
        z.append(mech.body_positions(s.u)[0, 2])
        e = integ.energies(s)
        total.append(e["total"])
        swing = max(swing, e["strain"])
    measured = period(np.array(t), np.array(z))
    # Rayleigh with 33/140 of the strip's mass is within 1e-4 for a tip mass 11× the strip's.
    assert abs(measured / T - 1 - (2 * np.pi / 100) ** 2 / 12) < 1e-3
    assert np.abs(total).max() < 1e-3 * swing
    assert np.abs(mech.constraints(s.u)[0]).max() < 1e-10


def test_revolute_joint_keeps_its_axis_and_lets_the_body_swing_about_it():
    # Centre of mass 2 cm beyond the tip, on a hinge along the width axis y.
    mech = strip_with_mass("revolute", offset=(0.02, 0.0, 0.0), inertia=(1e-6, 1e-6, 1e-6), g=-9.81,
                           mass=0.05)
    integ = Integrator(mech, 1e-3, rho_inf=0.8)
    s = integ.initial_state()
    for _ in range(100):
        s = integ.advance(s, 1e-3)
    q = s.u
    x = mech.joint_coordinates(0, q)
    t1, t2 = x[3:6], x[6:9]
    a = t1 / np.linalg.norm(t1)
    b = t2 - (t1 @ t2) / (t1 @ t1) * t1
    b /= np.linalg.norm(b)
    Ai = np.c_[a, b, np.cross(a, b)]
    Aj = np.empty((3, 3))
    mk.body_frame(q[-4:].copy(), np.zeros(4), np.ones(3), Aj)
    R = Ai.T @ Aj                                              # relative rotation, plate frame
    assert np.abs(R @ [0, 1, 0] - [0, 1, 0]).max() < 1e-8      # the axis stays the axis
    # and the body turns freely about it: the plate's tip swings down and turns while the
    # 2 cm pendulum on it lags behind (no torque about the axis reaches it but its weight's)
    assert abs(np.arctan2(R[0, 2], R[0, 0])) > 0.1
    # the joint point rides with the body: the centre of mass stays 2 cm from it
    assert abs(np.linalg.norm(x[9:12] - x[:3]) - 0.02) < 1e-10


def test_spherical_joint_carries_an_offset_centre_of_mass_like_a_pendulum():
    mech = strip_with_mass("spherical", offset=(0.0, 0.0, -0.03), inertia=(1e-6, 1e-6, 1e-6), g=-9.81,
                           mass=0.05)
    integ = Integrator(mech, 1e-3, rho_inf=0.8)
    s = integ.initial_state()
    for _ in range(100):
        s = integ.advance(s, 1e-3)
    x = mech.joint_coordinates(0, s.u)
    assert abs(np.linalg.norm(x[9:12] - x[:3]) - 0.03) < 1e-10


def loaded_plate(n1=4, n2=2):
    import dataclasses

    from ancf.case import Mesh, load_case
    case = load_case("loaded_plate")
    return Mechanism.from_case(dataclasses.replace(case, mesh=Mesh(n1, n2)))


def test_static_equilibrium_carries_the_weight_through_the_joint():
    from ancf.solvers import solve_static
    mech = loaded_plate()
    r = solve_static(mech, load_steps=5)
    # The body's equation at rest: −m g − λ_f1 = 0, so the closure rows carry its weight.
    assert np.allclose(r.lam[:3], [0, 0, 0.26 * 9.81], rtol=1e-9, atol=1e-9)
    res = mech.residual(r.u, np.zeros(mech.n), np.zeros(mech.n), r.lam, 0.0, 0.0, False)
    assert np.linalg.norm(res.r) < 1e-7 * res.scale and np.abs(res.phi).max() < 1e-12


def test_modes_about_the_loaded_equilibrium_match_small_oscillations_about_it():
    from ancf.solvers import natural_modes, single_thread_blas, solve_static
    mech = loaded_plate()
    eq = solve_static(mech, load_steps=5)
    modal = natural_modes(mech, 1, eq.u, eq.lam)
    T = 1 / modal.frequencies_hz[0]
    assert abs(np.abs(mech.constraints(eq.u)[1] @ modal.shapes[0]).max()) < 1e-10
    integ = Integrator(mech, T / 100, rho_inf=1.0, tol=1e-10)
    s = integ.initial_state(eq.u, 1e-4 * modal.shapes[0] / np.abs(modal.shapes[0]).max())
    t, z = [], []
    with single_thread_blas():
        for _ in range(300):
            s = integ.advance(s, T / 100)
            t.append(s.t)
            z.append(mech.body_positions(s.u)[0, 2])
    assert abs(period(np.array(t), np.array(z)) / T - 1 - (2 * np.pi / 100) ** 2 / 12) < 2e-3


def cardan_matrix(a):
    c, s = np.cos(a), np.sin(a)
    Rx = np.array([[1, 0, 0], [0, c[0], -s[0]], [0, s[0], c[0]]])
    Ry = np.array([[c[1], 0, s[1]], [0, 1, 0], [-s[1], 0, c[1]]])
    Rz = np.array([[c[2], -s[2], 0], [s[2], c[2], 0], [0, 0, 1]])
    return Rx @ Ry @ Rz


def test_cardan_inertia_force_is_eulers_equations():
    J = np.array([0.3, 0.5, 0.9])
    a, ad, add = np.array([0.3, -0.5, 0.8]), np.array([0.7, 0.2, -1.1]), np.array([-0.4, 0.9, 0.3])

    def omega(t):                       # body-frame angular velocity along α(t), numerically
        h = 1e-6
        A = cardan_matrix(a + ad * t + add * t**2 / 2)
        Ad = (cardan_matrix(a + ad * (t + h) + add * (t + h) ** 2 / 2)
              - cardan_matrix(a + ad * (t - h) + add * (t - h) ** 2 / 2)) / (2 * h)
        W = A.T @ Ad
        return np.array([W[2, 1], W[0, 2], W[1, 0]])

    w = omega(0.0)
    wd = (omega(1e-4) - omega(-1e-4)) / 2e-4
    B = np.empty((3, 3))                # ∂ω'/∂α̇, column by column
    for k in range(3):
        h = 1e-6
        Ad = (cardan_matrix(a + h * np.eye(3)[k]) - cardan_matrix(a - h * np.eye(3)[k])) / (2 * h)
        W = cardan_matrix(a).T @ Ad
        B[:, k] = [W[2, 1], W[0, 2], W[1, 0]]
    expected = B.T @ (J * wd + np.cross(w, J * w))
    F = np.empty(3)
    mk.body_inertia_cardan(a, ad, add, J, F, np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3)))
    assert np.abs(F - expected).max() < 1e-6 * np.abs(expected).max()


def test_cardan_and_euler_parameter_bodies_move_alike():
    import dataclasses

    from ancf.case import Mesh, load_case
    from ancf.solvers import single_thread_blas
    case = load_case("loaded_plate")
    case = dataclasses.replace(case, mesh=Mesh(3, 2))
    final = {}
    for kind in ("euler-parameters", "cardan"):
        c = dataclasses.replace(case,
                                bodies=tuple(dataclasses.replace(b, orientation=kind) for b in case.bodies))
        mech = Mechanism.from_case(c)
        integ = Integrator(mech, 2e-3, 0.8, tol=1e-10)
        s = integ.initial_state()
        with single_thread_blas():
            for _ in range(60):
                s = integ.advance(s, 2e-3)
        final[kind] = mech.body_positions(s.u)[0]
    assert np.abs(final["cardan"] - final["euler-parameters"]).max() < 1e-6
    assert final["cardan"][2] < 0.0187 - 0.02           # and both have moved
