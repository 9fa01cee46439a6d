"""Implicit time integration: generalized-α for constrained mechanical systems
(Arnold & Brüls 2007), with HHT-α as its α_m = 0 member.

Equilibrium is enforced at t_{n+1}: M q̈ + Q_e(u) + Q_d(v) = F, with the acceleration-like
variable a carrying the numerical damping. ρ∞ = 1 is the trapezoidal rule.
"""
import time
from dataclasses import dataclass, field

import numpy as np

from ancf.solvers import DirectSolver, SimulationError, factorize

METHODS = ("generalized-alpha", "hht-alpha")


def coefficients(method, rho_inf):
    """(α_m, α_f, γ, β) for a spectral radius ρ∞ at infinite frequency."""
    if method == "generalized-alpha":
        if not 0.0 <= rho_inf <= 1.0:
            raise ValueError(f"rho_inf = {rho_inf}: generalized-alpha needs 0 <= rho_inf <= 1")
        am, af = (2 * rho_inf - 1) / (rho_inf + 1), rho_inf / (rho_inf + 1)
    elif method == "hht-alpha":
        if not 0.5 <= rho_inf <= 1.0:
            raise ValueError(f"rho_inf = {rho_inf}: hht-alpha needs 0.5 <= rho_inf <= 1")
        am, af = 0.0, (1 - rho_inf) / (1 + rho_inf)
    else:
        raise ValueError(f"method {method!r}: expected one of {', '.join(METHODS)}")
    # (1-α_m) a_{n+1} + α_m a_n = (1-α_f) q̈_{n+1} + α_f q̈_n: α_f weighs the old q̈.
    gamma = 0.5 + af - am
    return am, af, gamma, 0.25 * (gamma + 0.5) ** 2


@dataclass
class Timing:
    """Wall time spent in each part of the steps (s)."""
    assembly: float = 0.0
    factorization: float = 0.0
    solve: float = 0.0
    total: float = 0.0
    steps: int = 0
    iterations: int = 0
    factorizations: int = 0

    def python(self):
        return self.total - self.assembly - self.factorization - self.solve


@dataclass
class State:
    t: float
    u: np.ndarray
    v: np.ndarray
    acc: np.ndarray       # q̈
    a: np.ndarray         # the acceleration-like variable of generalized-α
    dissipated: float = 0.0
    damping_power: float = 0.0


@dataclass
class Integrator:
    model: object
    dt: float
    rho_inf: float = 0.8
    method: str = "generalized-alpha"
    newton: str = "full"          # full | modified (reuse the factorisation)
    tol: float = 1e-8
    max_iter: int = 30
    timing: Timing = field(default_factory=Timing)

    def __post_init__(self):
        if not self.dt > 0:
            raise ValueError(f"dt = {self.dt}: must be positive")
        if self.newton not in ("full", "modified"):
            raise ValueError(f"newton = {self.newton!r}: expected full or modified")
        self.am, self.af, self.gamma, self.beta = coefficients(self.method, self.rho_inf)
        self._solve = None
        self._length = max(self.model.mesh.a, self.model.mesh.b)
        self._solver = DirectSolver(symmetric=self.model.damping.model != "quadratic-mass")

    def initial_state(self, u=None, v=None, t=0.0):
        """The state at t with the acceleration that satisfies the equations of motion."""
        m = self.model
        u = m.u0() if u is None else np.array(u, dtype=float)
        v = np.zeros(m.n) if v is None else np.array(v, dtype=float)
        Qd, _ = m.damping_force(v, jacobian=False)
        acc = factorize(m.M)(m.F - m.internal_force(u) - Qd)
        return State(t, u, v, acc, acc.copy(), 0.0, float(Qd @ v))

    def energies(self, s):
        """Kinetic, strain, external (dead-load potential) and dissipated energy, and their sum."""
        m = self.model
        T = 0.5 * float(s.v @ (m.M @ s.v))
        U = m.strain_energy(s.u)
        V = -float(m.F @ (s.u - m.u0()))
        return {"kinetic": T, "strain": U, "external": V, "dissipated": s.dissipated,
                "total": T + U + V + s.dissipated}

    def step(self, s, h):
        """One step of size h from state s; returns the new state or raises SimulationError."""
        m, am, af, gamma, beta = self.model, self.am, self.af, self.gamma, self.beta
        t0 = time.perf_counter()
        acc = s.acc.copy()
        a = (af * s.acc - am * s.a + (1 - af) * acc) / (1 - am)
        u = s.u + h * s.v + h * h * ((0.5 - beta) * s.a + beta * a)
        v = s.v + h * ((1 - gamma) * s.a + gamma * a)
        bp = (1 - am) / (beta * h * h * (1 - af))   # ∂q̈/∂u
        gp = gamma / (beta * h)                     # ∂v/∂u
        full = self.newton == "full"
        res, scale, previous = np.inf, 1.0, np.inf
        for it in range(1, self.max_iter + 1):
            ta = time.perf_counter()
            need_tangent = full or self._solve is None
            if need_tangent:
                Q, K = m.internal_force_tangent(u)
            else:
                Q = m.internal_force(u)
            Qd, C = m.damping_force(v, jacobian=need_tangent)
            Macc = m.M @ acc
            r = Macc + Q + Qd - m.F
            tb = time.perf_counter()
            self.timing.assembly += tb - ta
            res = float(np.linalg.norm(r))
            scale = max(float(np.linalg.norm(m.F)), float(np.linalg.norm(Q)), float(np.linalg.norm(Macc)), 1e-300)
            if not np.isfinite(res):
                break
            if res <= self.tol * scale:
                return self._accept(s, h, u, v, acc, a, it - 1, t0, Qd)
            if need_tangent:
                S = (bp * m.M + gp * C + K) if C is not None else (bp * m.M + K)
                self._solve = self._solver.factorize(S)
                self.timing.factorizations += 1
                self.timing.factorization += time.perf_counter() - tb
                tb = time.perf_counter()
            du = -self._solve(r)
            self.timing.solve += time.perf_counter() - tb
            u = u + du
            v = v + gp * du
            acc = acc + bp * du
            a = a + (1 - af) / (1 - am) * bp * du
            if float(np.linalg.norm(du)) <= self.tol * self._length:
                # The residual of a stiff plate has a round-off floor far above tol·|F|; an
                # increment this small (tol times the plate's size) is converged all the same.
                return self._accept(s, h, u, v, acc, a, it, t0)
            if not full and (it % 8 == 0 or res >= previous):
                self._solve = None      # modified Newton converging slowly: refresh the tangent
            previous = res
        self.timing.total += time.perf_counter() - t0
        self._solve = None
        raise SimulationError(
            f"Newton did not converge in step t = {s.t:.6g} -> {s.t + h:.6g} s: residual {res:.3e} "
            f"after {self.max_iter} iterations (tolerance {self.tol * scale:.3e})")

    def _accept(self, s, h, u, v, acc, a, iterations, t0, Qd=None):
        if Qd is None:
            Qd, _ = self.model.damping_force(v, jacobian=False)
        power = float(Qd @ v)
        self.timing.iterations += iterations
        self.timing.steps += 1
        self.timing.total += time.perf_counter() - t0
        return State(s.t + h, u, v, acc, a, s.dissipated + 0.5 * h * (s.damping_power + power), power)

    def advance(self, s, h, depth=0):
        """A step of h, halved (up to three times) where Newton fails."""
        try:
            return self.step(s, h)
        except SimulationError as err:
            if depth >= 3:
                raise SimulationError(
                    f"{err}; halving the step to {h:.3g} s did not help: try a smaller [solver] dt, "
                    f"a larger max_iter, rho_inf < 1 for more numerical damping, or newton = \"full\"") from None
            mid = self.advance(s, h / 2, depth + 1)
            return self.advance(mid, h / 2, depth + 1)
