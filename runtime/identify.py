"""Identification from experiments (sect. 4.1 and 5.3): damping from decaying amplitudes,
Young's modulus from a clamped strip's first frequency.

The damping law is the one-degree-of-freedom oscillator ë + ω0² e + β1 ė + β2 ė|ė| = 0,
whose Van der Pol amplitude is A(t) = 3πβ1A0 e^(−β1t/2) / (8ω0β2A0(1 − e^(−β1t/2)) + 3πβ1).
The plate's air-drag coefficients follow from eq. 36, α1 = β1 μ, α2 = β2 μ / r with
r = ∫S³/∫S² = 876/1183 (the paper's 0.74), derived in ancf.derive.van_der_pol.

Table I's α1 = 0.53, α2 = 3.61 from β1 = 0.17, β2 = 0.85 imply μ ≈ 3.1 kg/m²; Table II's
plate (ρ h = 7554 · 0.0004) has μ = 3.02 kg/m². `drag_coefficients` uses the μ it is given.
"""
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from ancf.generated import DRAG_RATIO

CANTILEVER_BETA = (1.8751, 4.6941)   # roots of cos β cosh β = −1 (the paper: 1.875, 4.694)


def van_der_pol_amplitude(t, A0, omega0, beta1, beta2):
    """A(t) of the oscillator with linear (β1) and quadratic (β2) damping."""
    t = np.asarray(t, dtype=float)
    decay = np.exp(-beta1 * t / 2)
    if beta1 == 0:
        return A0 / (1 + 4 * omega0 * beta2 * A0 * t / (3 * np.pi))
    return 3 * np.pi * beta1 * A0 * decay / (8 * omega0 * beta2 * A0 * (1 - decay) + 3 * np.pi * beta1)


@dataclass
class DampingFit:
    beta1: float          # 1/s
    beta2: float          # 1/m
    A0: float
    omega0: float
    rms: float            # root-mean-square misfit of the amplitudes


def peaks(t, z):
    """(t_k, A_k): the maxima of |z − z̄| of a decaying oscillation, one per half period."""
    t, z = np.asarray(t, float), np.asarray(z, float)
    if t.shape != z.shape or t.ndim != 1 or len(t) < 5:
        raise ValueError(f"peaks: t and z must be 1-d of the same length >= 5, got {t.shape} and {z.shape}")
    c = z - z[len(z) // 2:].mean()
    a = np.abs(c)
    i = np.flatnonzero((a[1:-1] >= a[:-2]) & (a[1:-1] > a[2:]) & (np.sign(c[1:-1]) != 0)) + 1
    # keep one maximum per lobe (between sign changes)
    keep, lobe = [], None
    for k in i:
        s = np.sign(c[k])
        if keep and s == lobe:
            if a[k] > a[keep[-1]]:
                keep[-1] = k
            continue
        keep.append(k)
        lobe = s
    keep = np.array(keep, dtype=int)
    return t[keep], a[keep]


def fit_damping(t_peaks, amplitudes, omega0, A0=None):
    """(β1, β2) ≥ 0 by least squares of the Van der Pol amplitude law to measured peaks."""
    t = np.asarray(t_peaks, float)
    A = np.asarray(amplitudes, float)
    if t.shape != A.shape or len(t) < 3:
        raise ValueError(f"fit_damping: need at least 3 peaks with their times, got {t.shape} and {A.shape}")
    if not omega0 > 0:
        raise ValueError(f"fit_damping: omega0 = {omega0}: must be positive (rad/s)")
    t = t - t[0]
    A0 = float(A[0] if A0 is None else A0)
    # Start from the log-decrement of the first and last peaks, shared between the terms.
    rate = max(np.log(A[0] / A[-1]) / max(t[-1], 1e-300), 1e-6)

    def misfit(x):
        return van_der_pol_amplitude(t, A0, omega0, x[0], x[1]) - A

    best = None
    for x0 in ((rate, 0.0), (rate, 3 * np.pi * rate / (8 * omega0 * A0)),
               (1e-3, 3 * np.pi * rate / (4 * omega0 * A0))):
        sol = least_squares(misfit, x0, bounds=([0.0, 0.0], [np.inf, np.inf]), x_scale="jac")
        if best is None or sol.cost < best.cost:
            best = sol
    return DampingFit(float(best.x[0]), float(best.x[1]), A0, float(omega0),
                      float(np.sqrt(np.mean(best.fun**2))))


def drag_coefficients(beta1, beta2, mu):
    """(α1, α2) of the plate's quadratic air drag from the 1-d.o.f. (β1, β2), eq. 36."""
    return beta1 * mu, beta2 * mu / DRAG_RATIO


def youngs_modulus(frequency_hz, length, thickness, density, mode=1):
    """E from a clamped strip's natural frequency, eq. 37: ω_k = β_k² √(EJ/(ρAl⁴)), J/A = h²/12."""
    if mode not in (1, 2):
        raise ValueError(f"mode = {mode}: eq. 37 gives β for modes 1 and 2")
    omega = 2 * np.pi * frequency_hz
    beta = CANTILEVER_BETA[mode - 1]
    return 12 * density * length**4 * omega**2 / (beta**4 * thickness**2)
