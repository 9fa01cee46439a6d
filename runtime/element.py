"""Python face of the compiled plate kernels: Gauss tables, shape checks, allocation."""
import numpy as np

from ancf import kernels as _k

N_DOF = 48
MAX_GAUSS = _k.MAX_GAUSS   # Gauss points per side that the element loop holds (the spec's)


def _array(name, x, trailing):
    """x as C-contiguous float64 with the given trailing shape, or one clear error."""
    x = np.asarray(x)
    if x.dtype != np.float64:
        raise TypeError(f"{name}: expected float64 values, got dtype {x.dtype}")
    if x.shape[x.ndim - len(trailing):] != tuple(trailing) or x.ndim < len(trailing):
        raise ValueError(f"{name}: expected shape (..., {', '.join(map(str, trailing))}), got {x.shape}")
    return np.ascontiguousarray(x)


def beam_table(points, length):
    """t[o, g, k] = d^o s_k/dp^o at the points (the generated Hermite functions)."""
    p = np.ascontiguousarray(points, dtype=float)
    t = np.empty((len(p), 3, 4))
    _k.hermite_many(p, float(length), t)
    return np.ascontiguousarray(t.transpose(1, 0, 2))


def gauss_rule(n, length):
    """Gauss–Legendre points and weights on [0, length]."""
    if not 1 <= n <= MAX_GAUSS:
        raise ValueError(f"gauss = {n}: expected an integer from 1 to {MAX_GAUSS}")
    x, w = np.polynomial.legendre.leggauss(n)
    return (x + 1) * length / 2, w * length / 2


def rigidities(E11, E22, G12, nu12, h):
    """(D11, D22, D12, D1122) from the generated closed form."""
    out = np.empty(4)
    _k.rigidities(float(E11), float(E22), float(G12), float(nu12), float(h), out)
    return out


def shape_functions(p1, p2, a, b, order=(0, 0)):
    """The 16 products ∂^(o1+o2) S_ij / ∂p1^o1 ∂p2^o2 at one point (Kronecker order)."""
    ta, tb = np.empty((3, 4)), np.empty((3, 4))
    _k.hermite(float(p1), float(a), ta)
    _k.hermite(float(p2), float(b), tb)
    return np.outer(ta[order[0]], tb[order[1]]).ravel()


class PlateElement:
    """Kernels of a batch of equal a × b × h elements of one material.

    `rigidities` is (D11, D22, D12, D1122); `gauss` the points per direction.
    """

    def __init__(self, a, b, h, rigidities, gauss=5):
        if min(a, b, h) <= 0:
            raise ValueError(f"element sizes must be positive, got a={a}, b={b}, h={h}")
        self.a, self.b, self.h, self.gauss = float(a), float(b), float(h), int(gauss)
        self.params = np.array([*np.asarray(rigidities, dtype=float), h], dtype=float)
        if self.params.shape != (5,):
            raise ValueError(f"rigidities: expected (D11, D22, D12, D1122), got {rigidities!r}")
        pa, self.wa = gauss_rule(self.gauss, self.a)
        pb, self.wb = gauss_rule(self.gauss, self.b)
        self.ta, self.tb = beam_table(pa, self.a), beam_table(pb, self.b)

    def _batch(self, e):
        e = _array("e", e, (N_DOF,))
        return e.reshape(-1, N_DOF)

    def energy(self, e):
        e = self._batch(e)
        U = np.empty(len(e))
        _k.element_energy(e, self.ta, self.wa, self.tb, self.wb, self.params, U)
        return U

    def force(self, e, out=None):
        e = self._batch(e)
        Q = np.empty((len(e), N_DOF)) if out is None else out
        _k.element_force(e, self.ta, self.wa, self.tb, self.wb, self.params, Q)
        return Q

    def force_tangent(self, e, out=None):
        e = self._batch(e)
        Q, K = (np.empty((len(e), N_DOF)), np.empty((len(e), N_DOF, N_DOF))) if out is None else out
        _k.element_force_tangent(e, self.ta, self.wa, self.tb, self.wb, self.params, Q, K)
        return Q, K

    def mass(self, mu):
        """Element mass matrix μ M̂_a ⊗ M̂_b ⊗ I3 (48 × 48)."""
        m = np.empty((16, 16))
        _k.mass16(self.a, self.b, float(mu), m)
        return np.kron(m, np.eye(3))

    def load(self):
        """S̄ = ∫∫ S dP (16): gravity is μ S̄ ⊗ g, the element's mean velocity S̄ ė / (ab)."""
        s = np.empty(16)
        _k.load16(self.a, self.b, s)
        return s

    def gravity(self, mu, g):
        return np.kron(self.load(), float(mu) * np.asarray(g, dtype=float))
