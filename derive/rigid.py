"""Rigid bodies in Euler parameters, and the joints that attach them to the plate (sect. 3).

A body's coordinates are its centre of mass r_j and either Euler parameters p (with
pᵀp = 1, the default: no singularity) or the paper's Cardan angles α (singular at α2 = ±90°).
The plate side of a joint enters through its position r_i and slopes τ1, τ2 at the
attachment point; its frame A_i is Gram–Schmidt on the slopes, exactly (the paper
approximates A_i ≈ [τ1 τ2 τ3] only to differentiate it; here SymPy differentiates the
exact frame).
"""
import sympy as sp


def rotation(p):
    """A(p) of unit Euler parameters p = (e0, e1, e2, e3), body to global."""
    e0, e1, e2, e3 = p
    return sp.Matrix([
        [e0**2 + e1**2 - e2**2 - e3**2, 2 * (e1 * e2 - e0 * e3), 2 * (e1 * e3 + e0 * e2)],
        [2 * (e1 * e2 + e0 * e3), e0**2 - e1**2 + e2**2 - e3**2, 2 * (e2 * e3 - e0 * e1)],
        [2 * (e1 * e3 - e0 * e2), 2 * (e2 * e3 + e0 * e1), e0**2 - e1**2 - e2**2 + e3**2]])


def cardan_rotation(a):
    """A(α) = R_x(α1) R_y(α2) R_z(α3) of Cardan angles (sect. 3.3), body to global."""
    c1, c2, c3 = (sp.cos(x) for x in a)
    s1, s2, s3 = (sp.sin(x) for x in a)
    Rx = sp.Matrix([[1, 0, 0], [0, c1, -s1], [0, s1, c1]])
    Ry = sp.Matrix([[c2, 0, s2], [0, 1, 0], [-s2, 0, c2]])
    Rz = sp.Matrix([[c3, -s3, 0], [s3, c3, 0], [0, 0, 1]])
    return Rx * Ry * Rz


def body_angular_velocity(A, q, qd):
    """ω' = vee(Aᵀ Ȧ), the body-frame angular velocity of any parametrisation A(q)."""
    Adot = sum((sp.diff(A, x) * v for x, v in zip(q, qd)), sp.zeros(3, 3))
    W = A.T * Adot
    return sp.Matrix([W[2, 1], W[0, 2], W[1, 0]])


def body_G(p):
    """G(p): the body-frame angular velocity is ω' = 2 G ṗ."""
    e0, e1, e2, e3 = p
    return sp.Matrix([[-e1, e0, e3, -e2], [-e2, -e3, e0, e1], [-e3, e2, -e1, e0]])


def rotational_inertia_force(p, pd, pdd, J, T=None):
    """d/dt ∂T/∂ṗ − ∂T/∂p of T = ½ ω'ᵀ J ω' (J principal, body frame), by Lagrange;
    T defaults to the Euler-parameter energy, any other T(p, ṗ) may be given."""
    T = rotational_kinetic_energy(p, pd, J) if T is None else T
    n = len(p)
    dT_dpd = [sp.diff(T, v) for v in pd]
    # d/dt of a function of (p, ṗ): chain rule with ṗ and p̈.
    ddt = [sum(sp.diff(f, p[k]) * pd[k] + sp.diff(f, pd[k]) * pdd[k] for k in range(n)) for f in dT_dpd]
    return [ddt[i] - sp.diff(T, p[i]) for i in range(n)]


def cardan_kinetic_energy(a, ad, J):
    """½ ω'ᵀ J ω' with ω' from the Cardan angles' rotation matrix."""
    w = body_angular_velocity(cardan_rotation(a), a, ad)
    return sp.Rational(1, 2) * sum(J[k] * w[k] ** 2 for k in range(3))


def rotational_kinetic_energy(p, pd, J):
    """½ ω'ᵀ J ω' with ω' = 2 G(p) ṗ."""
    w = 2 * body_G(p) * sp.Matrix(pd)
    return sp.Rational(1, 2) * sum(J[k] * w[k] ** 2 for k in range(3))


def plate_frame(t1, t2):
    """A_i = [τ1*, τ2*, τ3*] normalised, τ2* = τ2 − (τ1ᵀτ2/τ1ᵀτ1) τ1, τ3* = τ1 × τ2."""
    a = t1 / sp.sqrt(t1.dot(t1))
    s = t2 - t1.dot(t2) / t1.dot(t1) * t1
    b = s / sp.sqrt(s.dot(s))
    return sp.Matrix.hstack(a, b, a.cross(b))


# The rows of joint_constraints each joint uses: plate-frame closure 0-2, orientation 3-5,
# revolute pair 6-7, body-frame closure 8-10.
JOINT_ROW_GROUPS = {"fixed": (0, 1, 2, 3, 4, 5), "spherical": (8, 9, 10), "revolute": (8, 9, 10, 6, 7)}


def joint_constraints(ri, t1, t2, rj, Aj, offset, c1, c2, axis):
    """The eleven joint rows: closure in the plate frame f1 (3), orientation f2 (3, eq. 27),
    the revolute pair (2), and closure in the body frame (3).

    f1 = r_i + A_i r_ij − r_j (the paper's, for a fixed joint, where A_i = A_j);
    f2 = the axial vector of A_i A_jᵀ (A_ij = I); revolute: c_kᵀ (A_iᵀ A_j) a = 0, k = 1, 2,
    with c1, c2 ⊥ a in the plate frame; body-frame closure r_i + A_j r_ij − r_j, where the
    joint point is carried by the body, as a spherical or revolute joint needs.
    Fixed = f1 + f2, spherical = body closure, revolute = body closure + the revolute pair.
    """
    Ai = plate_frame(t1, t2)
    f1 = ri + Ai * offset - rj
    P = Ai * Aj.T
    f2 = [(P[2, 1] - P[1, 2]) / 2, (P[0, 2] - P[2, 0]) / 2, (P[1, 0] - P[0, 1]) / 2]
    R = Ai.T * Aj
    rev = [c1.dot(R * axis), c2.dot(R * axis)]
    body = ri + Aj * offset - rj
    return list(f1) + f2 + rev + list(body)
