"""What tests and benchmarks share (ancf.testing): the independent NumPy oracle of the
element, used as test oracle and benchmark baseline, the Kirchhoff (BFS) stiffness it is
checked against, a rotation matrix, and the cantilever strip the dynamics tests run.

The 48-coordinate ANCF thin plate element of Yoo et al. (2004): strain energy, elastic
force and tangent stiffness, written by hand in plain, vectorised NumPy (no SymPy, no
Python loop over elements or Gauss points). It is deliberately independent of the
SymPy derivation in ``derive/`` and the generated Cython kernels so that it can check them.

Conventions (DESIGN.md, sections 2 and 3)
-----------------------------------------
* Element ``a x b`` (lengths along p1, p2), thickness ``h``. Cubic Hermite functions on
  ``[0, l]``, ``xi = p / l``::

      s1 = 1 - 3 xi^2 + 2 xi^3        s2 = l (xi - 2 xi^2 + xi^3)
      s3 = 3 xi^2 - 2 xi^3            s4 = l (xi^3 - xi^2)

  ``S_ij = s_i(p1, a) s_j(p2, b)`` in Kronecker order ``k = 4 (i-1) + (j-1)``;
  ``r = sum_k S_k e_k`` with ``e[3k + c]`` the component ``c`` of the k-th nodal vector.
* Local vectors at a point: ``q = (r_1, r_2, r_11, r_12, r_22)``, flattened as
  ``q[3d + c]``.
* Green strain ``eps11 = (r_1.r_1 - 1)/2``, ``eps22 = (r_2.r_2 - 1)/2``,
  ``eps12 = r_1.r_2 / 2``; normal ``n = r_1 x r_2``; curvature
  ``kap_ij = r_ij.n / |n|^p`` with ``p = 3`` (``"cubed"``, the paper) or ``p = 1``
  (``"unit"``).
* Energy density per unit area, with ``C = [[D11, D1122, 0], [D1122, D22, 0], [0, 0, 2 D12]]``
  acting on ``(x11, x22, x12)``::

      W = (6 / h^2) eps^T C eps + (1/2) kap^T C kap

* Element energy ``U = int_0^a int_0^b W dp2 dp1`` by an ``n x n`` Gauss-Legendre rule,
  force ``Q = dU/de``, tangent ``K = dQ/de``.

Derivatives of W (by hand)
--------------------------
With ``u = r_1``, ``v = r_2``, ``w_al = r_al`` (al = 11, 22, 12), ``g = n.n``,
``f(g) = g^(-p/2)``, ``m_al = w_al.n``, ``kap_al = f m_al``::

    dn/du = -[v]x,  dn/dv = [u]x
    dm_al:  d/du = v x w_al,  d/dv = w_al x u,  d/dw_al = n
    dg:     d/du = 2 ((v.v) u - (u.v) v),  d/dv = 2 ((u.u) v - (u.v) u)
    d kap_al = f dm_al + m_al f' dg,        f' = -(p/2) f/g,  f'' = (p/2)(p/2+1) f/g^2

    d2 m_al: (w_al,u) = -[v]x, (w_al,v) = [u]x, (u,v) = -[w_al]x  (+ transposes)
    d2 g:    (u,u) = 2 (v.v) I - 2 v v^T,  (v,v) = 2 (u.u) I - 2 u u^T,
             (u,v) = 4 u v^T - 2 v u^T - 2 (u.v) I  (+ transpose)

so, with ``sig = (12/h^2) C eps`` and ``mu = C kap``::

    dW   = (12/h^2) J_eps^T C eps + J_kap^T C kap
    d2W  = (12/h^2) J_eps^T C J_eps + J_kap^T C J_kap
           + sig11 I_uu + sig22 I_vv + (sig12/2) (I_uv + I_vu)
           + sum_al mu_al [f d2m_al + f' (dm_al dg^T + dg dm_al^T)
                           + m_al f'' dg dg^T + m_al f' d2g]

The element force is ``sum_pts w B^T dW`` and the tangent ``sum_pts w B^T d2W B`` with
``B = N (x) I3`` (``N`` is 5 x 16); the Kronecker structure is used directly (batched
matrix products on the 16 x 3 nodal layout), ``B`` itself is never formed in the kernels.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "ReferencePlateElement",
    "bfs_bending_stiffness",
    "rotation",
    "strip",
    "energy_density",
    "energy_density_gradient",
    "energy_density_hessian",
    "rigidities",
    "rigidities_orthotropic",
    "flat_element",
    "hermite",
]

_NORMALIZATION_POWER = {"cubed": 3, "unit": 1}

# (block index in q of r_al) for al = 11, 22, 12 -- the order of the rows of C
_CURVATURE_BLOCKS = (2, 4, 3)


# --------------------------------------------------------------------------------------
# material
# --------------------------------------------------------------------------------------
def rigidities(E, nu, h):
    """Isotropic plate rigidities ``(D11, D22, D12, D1122)``.

    ``D11 = D22 = E h^3 / (12 (1 - nu^2))``, ``D12 = G h^3 / 6`` with
    ``G = E / (2 (1 + nu))``, ``D1122 = nu D11``.
    """
    E, nu, h = float(E), float(nu), float(h)
    if not (E > 0 and h > 0 and -1.0 < nu < 0.5):
        raise ValueError(f"rigidities: need E > 0, h > 0, -1 < nu < 0.5; got E={E}, nu={nu}, h={h}")
    D = E * h**3 / (12.0 * (1.0 - nu * nu))
    G = E / (2.0 * (1.0 + nu))
    return (D, D, G * h**3 / 6.0, nu * D)


def rigidities_orthotropic(E11, E22, G12, nu12, h):
    """Orthotropic plate rigidities ``(D11, D22, D12, D1122)``.

    ``nu21 = nu12 E22 / E11`` (so that ``E11 nu21 = E22 nu12``),
    ``D11 = E11 h^3 / (12 (1 - nu12 nu21))``, ``D22 = E22 h^3 / (12 (1 - nu12 nu21))``,
    ``D12 = G12 h^3 / 6``, ``D1122 = (D11 nu21 + D22 nu12) / 2``.
    """
    E11, E22, G12, nu12, h = map(float, (E11, E22, G12, nu12, h))
    if not (E11 > 0 and E22 > 0 and G12 > 0 and h > 0):
        raise ValueError("rigidities_orthotropic: need E11, E22, G12, h > 0")
    nu21 = nu12 * E22 / E11
    den = 1.0 - nu12 * nu21
    if not den > 0:
        raise ValueError(f"rigidities_orthotropic: need nu12*nu21 < 1; got {nu12 * nu21}")
    D11 = E11 * h**3 / (12.0 * den)
    D22 = E22 * h**3 / (12.0 * den)
    return (D11, D22, G12 * h**3 / 6.0, 0.5 * (D11 * nu21 + D22 * nu12))


def _check_rigidities(D):
    try:
        D = tuple(float(x) for x in D)
    except TypeError:
        raise ValueError("rigidities must be a sequence (D11, D22, D12, D1122)") from None
    if len(D) != 4 or not all(np.isfinite(D)):
        raise ValueError(f"rigidities must be 4 finite numbers (D11, D22, D12, D1122); got {D}")
    return D


def _check_h(h):
    h = float(h)
    if not (np.isfinite(h) and h > 0):
        raise ValueError(f"thickness h must be a positive number; got {h}")
    return h


def _power(normalization):
    try:
        return _NORMALIZATION_POWER[normalization]
    except (KeyError, TypeError):
        raise ValueError(
            f"normalization must be one of {sorted(_NORMALIZATION_POWER)}; got {normalization!r}"
        ) from None


def _check_array(x, trailing, name, exact_ndim=None):
    """Accept only float64 arrays whose trailing shape is ``trailing``."""
    x = np.asarray(x)
    if exact_ndim is not None:
        expected = "(n, " + ", ".join(map(str, trailing)) + ")"
    else:
        expected = "(..., " + ", ".join(map(str, trailing)) + ")"
    if x.dtype != np.float64:
        raise ValueError(f"{name} must be a float64 array of shape {expected}; got dtype {x.dtype}")
    nt = len(trailing)
    bad_ndim = x.ndim < nt if exact_ndim is None else x.ndim != exact_ndim
    if bad_ndim or tuple(x.shape[x.ndim - nt:]) != tuple(trailing):
        raise ValueError(f"{name} must have shape {expected}; got {x.shape}")
    return x


# --------------------------------------------------------------------------------------
# small vector helpers (all act on the last axis)
# --------------------------------------------------------------------------------------
def _dot(x, y):
    return np.einsum("...i,...i->...", x, y)


def _skew(x):
    """``[x]x`` with ``[x]x y = x cross y``; shape (..., 3, 3)."""
    S = np.zeros(x.shape[:-1] + (3, 3))
    S[..., 0, 1] = -x[..., 2]
    S[..., 0, 2] = x[..., 1]
    S[..., 1, 0] = x[..., 2]
    S[..., 1, 2] = -x[..., 0]
    S[..., 2, 0] = -x[..., 1]
    S[..., 2, 1] = x[..., 0]
    return S


_I3 = np.eye(3)


def _material_matrix(D):
    D11, D22, D12, D1122 = D
    return np.array([[D11, D1122, 0.0], [D1122, D22, 0.0], [0.0, 0.0, 2.0 * D12]])


# --------------------------------------------------------------------------------------
# energy density and its derivatives
# --------------------------------------------------------------------------------------
def _strain_measures(Q, p):
    """Strains, curvatures and their Jacobians at points; Q is (n, 5, 3).

    Returns a dict with eps (n,3), kap (n,3), J_eps (n,3,5,3), J_kap (n,3,5,3) and the
    intermediate quantities the Hessian needs.
    """
    u, v = Q[:, 0], Q[:, 1]
    w = Q[:, _CURVATURE_BLOCKS, :]  # (n, 3, 3): w[:, al] = r_al, al = 11, 22, 12
    uu, vv, uv = _dot(u, u), _dot(v, v), _dot(u, v)
    eps = np.stack([0.5 * (uu - 1.0), 0.5 * (vv - 1.0), 0.5 * uv], axis=-1)

    n = np.cross(u, v)
    g = _dot(n, n)
    if p == 3:
        f = 1.0 / (g * np.sqrt(g))
    else:
        f = 1.0 / np.sqrt(g)
    fp = -0.5 * p * f / g
    fpp = 0.5 * p * (0.5 * p + 1.0) * f / (g * g)
    m = np.einsum("nai,ni->na", w, n)  # (n, 3)
    kap = f[:, None] * m

    npts = Q.shape[0]
    J_eps = np.zeros((npts, 3, 5, 3))
    J_eps[:, 0, 0] = u
    J_eps[:, 1, 1] = v
    J_eps[:, 2, 0] = 0.5 * v
    J_eps[:, 2, 1] = 0.5 * u

    dg = np.zeros((npts, 5, 3))
    dg[:, 0] = 2.0 * (vv[:, None] * u - uv[:, None] * v)
    dg[:, 1] = 2.0 * (uu[:, None] * v - uv[:, None] * u)

    dm = np.zeros((npts, 3, 5, 3))  # dm[:, al] = d m_al / dq
    dm[:, :, 0] = np.cross(v[:, None, :], w)
    dm[:, :, 1] = np.cross(w, u[:, None, :])
    for al, blk in enumerate(_CURVATURE_BLOCKS):  # 3 fixed slots, not a loop over points
        dm[:, al, blk] = n

    J_kap = f[:, None, None, None] * dm + (fp[:, None] * m)[:, :, None, None] * dg[:, None]
    return dict(u=u, v=v, w=w, uu=uu, vv=vv, uv=uv, n=n, f=f, fp=fp, fpp=fpp, m=m,
                eps=eps, kap=kap, J_eps=J_eps, J_kap=J_kap, dg=dg, dm=dm)


def _prepare(q, rigidities, h, normalization):
    q = _check_array(q, (15,), "q")
    D = _check_rigidities(rigidities)
    h = _check_h(h)
    p = _power(normalization)
    lead = q.shape[:-1]
    Q = q.reshape(-1, 5, 3)
    return Q, lead, _material_matrix(D), h, p


def _density(s, C, h):
    eps, kap = s["eps"], s["kap"]
    return (6.0 / h**2) * np.einsum("na,ab,nb->n", eps, C, eps) + 0.5 * np.einsum(
        "na,ab,nb->n", kap, C, kap
    )


def _gradient(s, C, h):
    sig = (12.0 / h**2) * s["eps"] @ C  # C symmetric
    mu = s["kap"] @ C
    G = np.einsum("na,naki->nki", sig, s["J_eps"]) + np.einsum("na,naki->nki", mu, s["J_kap"])
    return G.reshape(-1, 15), sig, mu


def _hessian(s, C, h):
    npts = s["eps"].shape[0]
    G, sig, mu = _gradient(s, C, h)
    Je = s["J_eps"].reshape(npts, 3, 15)
    Jk = s["J_kap"].reshape(npts, 3, 15)
    # Gauss-Newton parts
    H = (12.0 / h**2) * np.matmul(Je.transpose(0, 2, 1), np.matmul(C, Je))
    H += np.matmul(Jk.transpose(0, 2, 1), np.matmul(C, Jk))
    H4 = H.reshape(npts, 5, 3, 5, 3)

    # membrane second derivatives
    H4[:, 0, :, 0, :] += sig[:, 0, None, None] * _I3
    H4[:, 1, :, 1, :] += sig[:, 1, None, None] * _I3
    half = 0.5 * sig[:, 2, None, None] * _I3
    H4[:, 0, :, 1, :] += half
    H4[:, 1, :, 0, :] += half

    # bending second derivatives
    u, v, w, f, fp, fpp, m = (s[k] for k in ("u", "v", "w", "f", "fp", "fpp", "m"))
    uu, vv, uv, dg, dm = s["uu"], s["vv"], s["uv"], s["dg"], s["dm"]
    muf = mu * f[:, None]  # (n, 3)
    Sv, Su = _skew(v), _skew(u)
    for al, blk in enumerate(_CURVATURE_BLOCKS):  # three fixed blocks
        c = muf[:, al, None, None]
        H4[:, blk, :, 0, :] -= c * Sv
        H4[:, 0, :, blk, :] += c * Sv
        H4[:, blk, :, 1, :] += c * Su
        H4[:, 1, :, blk, :] -= c * Su
    Sw = _skew(np.einsum("na,nai->ni", mu, w))  # [sum mu_al w_al]x
    H4[:, 0, :, 1, :] -= f[:, None, None] * Sw
    H4[:, 1, :, 0, :] += f[:, None, None] * Sw

    Mbar = np.einsum("na,na->n", mu, m)
    dM = np.einsum("na,naki->nki", mu, dm).reshape(npts, 15)
    dgf = dg.reshape(npts, 15)
    H += fp[:, None, None] * (dM[:, :, None] * dgf[:, None, :] + dgf[:, :, None] * dM[:, None, :])
    H += (Mbar * fpp)[:, None, None] * (dgf[:, :, None] * dgf[:, None, :])
    c = (Mbar * fp)[:, None, None]
    H4[:, 0, :, 0, :] += c * (2.0 * vv[:, None, None] * _I3 - 2.0 * v[:, :, None] * v[:, None, :])
    H4[:, 1, :, 1, :] += c * (2.0 * uu[:, None, None] * _I3 - 2.0 * u[:, :, None] * u[:, None, :])
    Huv = c * (4.0 * u[:, :, None] * v[:, None, :] - 2.0 * v[:, :, None] * u[:, None, :]
               - 2.0 * uv[:, None, None] * _I3)
    H4[:, 0, :, 1, :] += Huv
    H4[:, 1, :, 0, :] += Huv.transpose(0, 2, 1)
    return G, H


def energy_density(q, rigidities, h, normalization="cubed"):
    """Strain energy per unit area W(q); q is (..., 15), returns (...)."""
    Q, lead, C, h, p = _prepare(q, rigidities, h, normalization)
    return _density(_strain_measures(Q, p), C, h).reshape(lead)


def energy_density_gradient(q, rigidities, h, normalization="cubed"):
    """dW/dq; q is (..., 15), returns (..., 15)."""
    Q, lead, C, h, p = _prepare(q, rigidities, h, normalization)
    return _gradient(_strain_measures(Q, p), C, h)[0].reshape(lead + (15,))


def energy_density_hessian(q, rigidities, h, normalization="cubed"):
    """d2W/dq2; q is (..., 15), returns (..., 15, 15)."""
    Q, lead, C, h, p = _prepare(q, rigidities, h, normalization)
    return _hessian(_strain_measures(Q, p), C, h)[1].reshape(lead + (15, 15))


# --------------------------------------------------------------------------------------
# shape functions and the element
# --------------------------------------------------------------------------------------
def hermite(p, l):
    """Cubic Hermite functions on [0, l] and their first two derivatives at points p.

    Returns three arrays of shape (len(p), 4): s, ds/dp, d2s/dp2 (columns s1..s4).
    """
    p = np.asarray(p, dtype=np.float64)
    x = p / l
    s = np.stack([1 - 3 * x**2 + 2 * x**3, l * (x - 2 * x**2 + x**3),
                  3 * x**2 - 2 * x**3, l * (x**3 - x**2)], axis=-1)
    ds = np.stack([(-6 * x + 6 * x**2) / l, 1 - 4 * x + 3 * x**2,
                   (6 * x - 6 * x**2) / l, 3 * x**2 - 2 * x], axis=-1)
    d2s = np.stack([(-6 + 12 * x) / l**2, (-4 + 6 * x) / l,
                    (6 - 12 * x) / l**2, (6 * x - 2) / l], axis=-1)
    return s, ds, d2s


def flat_element(a, b, origin=(0.0, 0.0)):
    """Nodal vector (48,) of the undeformed flat element r0 = (p1, p2, 0) + origin."""
    a, b = float(a), float(b)
    x0, y0 = (float(o) for o in origin)
    e = np.zeros((4, 4, 3))
    node1 = {0: 0.0, 2: a}  # value functions s1 (p=0), s3 (p=l)
    node2 = {0: 0.0, 2: b}
    for i in (0, 2):
        for j in (0, 2):
            e[i, j] = (x0 + node1[i], y0 + node2[j], 0.0)
        for j in (1, 3):
            e[i, j] = (0.0, 1.0, 0.0)  # d/dp2
    for i in (1, 3):
        for j in (0, 2):
            e[i, j] = (1.0, 0.0, 0.0)  # d/dp1
    return e.reshape(48)


class ReferencePlateElement:
    """Plain NumPy ANCF thin plate element (48 coordinates), vectorised over elements and
    Gauss points.

    Parameters
    ----------
    a, b : element lengths along p1, p2
    h : thickness
    rigidities : (D11, D22, D12, D1122), e.g. from :func:`rigidities`
    gauss : number of Gauss-Legendre points per direction
    normalization : ``"cubed"`` (kappa = r_ij.n/|n|^3, the paper) or ``"unit"`` (|n|)
    chunk : elements per batch inside ``force_tangent`` (bounds the memory of the
        per-point Hessians; the work in a batch is fully vectorised)

    Attributes
    ----------
    points : (npts, 2) Gauss points (p1, p2), point index = i1 * gauss + i2
    weights : (npts,) quadrature weights (including the a b / 4 Jacobian)
    N : (npts, 5, 16) shape-function derivatives giving q = (N (x) I3) e
    """

    def __init__(self, a, b, h, rigidities, gauss=5, normalization="cubed", chunk=256):
        self.a, self.b = float(a), float(b)
        if not (self.a > 0 and self.b > 0):
            raise ValueError(f"element lengths must be positive; got a={a}, b={b}")
        self.h = _check_h(h)
        self.rigidities = _check_rigidities(rigidities)
        self.normalization = normalization
        self._p = _power(normalization)
        # gauss: points along each side, or (along p1, along p2)
        sides = tuple(gauss) if isinstance(gauss, (tuple, list)) else (gauss, gauss)
        if len(sides) != 2 or any(int(n) != n or n < 1 for n in sides):
            raise ValueError(f"gauss must be a positive integer or a pair of them; got {gauss}")
        n1, n2 = self.gauss = tuple(int(n) for n in sides)
        if int(chunk) != chunk or chunk < 1:
            raise ValueError(f"chunk must be a positive integer; got {chunk}")
        self.chunk = int(chunk)
        self._C = _material_matrix(self.rigidities)

        xg1, wg1 = np.polynomial.legendre.leggauss(n1)
        xg2, wg2 = np.polynomial.legendre.leggauss(n2)
        p1 = 0.5 * self.a * (xg1 + 1.0)
        p2 = 0.5 * self.b * (xg2 + 1.0)
        sa, dsa, d2sa = hermite(p1, self.a)
        sb, dsb, d2sb = hermite(p2, self.b)

        def kron(A, B):  # (n1,4),(n2,4) -> (n1*n2, 16), point (i1,i2), function (i,j)
            return np.einsum("ik,jl->ijkl", A, B).reshape(n1 * n2, 16)

        self.N = np.ascontiguousarray(np.stack(
            [kron(dsa, sb), kron(sa, dsb), kron(d2sa, sb), kron(dsa, dsb), kron(sa, d2sb)],
            axis=1))  # (npts, 5, 16)
        self.points = np.stack(np.meshgrid(p1, p2, indexing="ij"), axis=-1).reshape(-1, 2)
        self.weights = (0.25 * self.a * self.b * np.outer(wg1, wg2)).reshape(-1)
        self.npts = n1 * n2
        self._Nflat = self.N.reshape(self.npts * 5, 16)              # rows (pt, d)
        self._NwT = (self.weights[:, None, None] * self.N).reshape(-1, 16).T.copy()  # (16, pts*5)

    # B = N (x) I3, only for inspection / tests; the kernels below use N directly
    @property
    def B(self):
        """(npts, 15, 48) operator with q = B e at every Gauss point."""
        return np.einsum("pdk,ij->pdikj", self.N, _I3).reshape(self.npts, 15, 48)

    def _check_e(self, e):
        return _check_array(e, (48,), "e", exact_ndim=2)

    def local_vectors(self, e):
        """q = B e at every Gauss point: (ne, 48) -> (ne, npts, 15)."""
        e = self._check_e(e)
        ne = e.shape[0]
        q = np.matmul(self._Nflat, e.reshape(ne, 16, 3))  # (ne, npts*5, 3)
        return q.reshape(ne, self.npts, 15)

    def _measures(self, e):
        q = self.local_vectors(e)
        ne = q.shape[0]
        return ne, _strain_measures(q.reshape(ne * self.npts, 5, 3), self._p)

    def energy(self, e):
        """Element strain energy: (ne, 48) -> (ne,)."""
        ne, s = self._measures(e)
        W = _density(s, self._C, self.h).reshape(ne, self.npts)
        return W @ self.weights

    def _scatter_force(self, G, ne):
        # Q[e, k, c] = sum_{pt,d} w N[pt,d,k] G[e,pt,d,c]
        return np.matmul(self._NwT, G.reshape(ne, self.npts * 5, 3)).reshape(ne, 48)

    def force(self, e):
        """Elastic force Q = dU/de: (ne, 48) -> (ne, 48)."""
        ne, s = self._measures(e)
        G = _gradient(s, self._C, self.h)[0]
        return self._scatter_force(G, ne)

    def force_tangent(self, e):
        """Force and tangent K = dQ/de: (ne, 48) -> (ne, 48), (ne, 48, 48)."""
        e = self._check_e(e)
        ne = e.shape[0]
        Qf = np.empty((ne, 48))
        K = np.empty((ne, 48, 48))
        for start in range(0, ne, self.chunk):  # batches of elements, bounded memory
            stop = min(start + self.chunk, ne)
            Qf[start:stop], K[start:stop] = self._force_tangent_batch(e[start:stop])
        return Qf, K

    def _force_tangent_batch(self, e):
        ne, s = self._measures(e)
        G, H = _hessian(s, self._C, self.h)
        npt = self.npts
        Qf = self._scatter_force(G, ne)
        # K[e,(k,c),(l,g)] = sum_pt w sum_{d,f} N[pt,d,k] H[e,pt,(d,c),(f,g)] N[pt,f,l]
        Nw = self.weights[:, None, None] * self.N                       # (npt, 5, 16)
        H = H.reshape(ne, npt, 5, 45)
        T = np.matmul(Nw.transpose(0, 2, 1), H)                          # (ne, npt, 16, 45)
        T = T.reshape(ne, npt, 48, 5, 3).transpose(0, 2, 4, 1, 3)        # (ne, 48, 3, npt, 5)
        K = np.matmul(T.reshape(ne, 144, npt * 5), self._Nflat)          # (ne, 144, 16)
        K = K.reshape(ne, 48, 3, 16).transpose(0, 1, 3, 2).reshape(ne, 48, 48)
        return Qf, K


def bfs_bending_stiffness(a, b, E, nu, h, ng=6):
    """Kirchhoff plate stiffness int B^T D B with B = (w_11, w_22, 2 w_12), built from
    power-basis polynomials (numpy.polynomial), integrated by an ng x ng Gauss rule."""
    P = np.polynomial.Polynomial

    def basis(l):
        x = P([0, 1 / l])
        return [1 - 3 * x**2 + 2 * x**3, l * (x - 2 * x**2 + x**3),
                3 * x**2 - 2 * x**3, l * (x**3 - x**2)]

    fa, fb = basis(a), basis(b)
    xg, wg = np.polynomial.legendre.leggauss(ng)
    p1, p2 = 0.5 * a * (xg + 1), 0.5 * b * (xg + 1)
    def ev(fs, p, k):       # (4, ng)
        return np.array([f.deriv(k)(p) if k else f(p) for f in fs])
    w11 = np.einsum("ix,jy->xyij", ev(fa, p1, 2), ev(fb, p2, 0)).reshape(ng, ng, 16)
    w22 = np.einsum("ix,jy->xyij", ev(fa, p1, 0), ev(fb, p2, 2)).reshape(ng, ng, 16)
    w12 = np.einsum("ix,jy->xyij", ev(fa, p1, 1), ev(fb, p2, 1)).reshape(ng, ng, 16)
    Bk = np.stack([w11, w22, 2 * w12], axis=2)  # (ng, ng, 3, 16)
    Dm = E * h**3 / (12 * (1 - nu**2)) * np.array([[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu) / 2]])
    wts = 0.25 * a * b * np.outer(wg, wg)
    return np.einsum("xy,xyak,ab,xybl->kl", wts, Bk, Dm, Bk)


def rotation(axis, angle):
    """The rotation by `angle` (rad) about `axis` (any length), by Rodrigues' formula."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def strip(n1=4, gravity=(0.0, 0.0, -1e-3), damping=None):
    """The paper's steel strip (Table II: 0.4 m × 0.02 m × 0.4 mm, ρ = 7554 kg/m³, E = 189 GPa,
    ν = 0) clamped at p1 = 0, in n1 × 1 elements: the cantilever of the dynamics tests."""
    from ancf.model import PlateModel  # the compiled kernels: not needed by the oracle above
    return PlateModel(0.4, 0.02, 4e-4, n1, 1, 7554, 189e9, nu12=0.0, boundaries=[("p1=0", "clamped")],
                      gravity=gravity, damping=damping)
