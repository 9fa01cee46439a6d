"""Implicit time integration: generalized-α for constrained mechanical systems
(Arnold & Brüls 2007), with HHT-α as its α_m = 0 member.

Equilibrium is enforced at t_{n+1}: M q̈ + f(q, v) + Φ_qᵀ λ = 0, Φ(q) = 0 (index 3), with
the acceleration-like variable a carrying the numerical damping. ρ∞ = 1 is the
trapezoidal rule. The system (a PlateModel, or a Mechanism with bodies and joints) gives
the residual and its Newton matrix; the constraint rows are scaled by β′ so that the
saddle-point matrix stays balanced for any step.
"""
import time
from dataclasses import dataclass, field

import numpy as np

from ancf.solvers import DirectSolver, SimulationError, newton_matrix
from ancf.stepper import CONVERGED, NOT_FINITE, REJECTED, SINGULAR


def _failure(kind, s, h, detail):
    """The SimulationError of a step that failed: where, why, and what to look at."""
    where = f"step t = {s.t:.6g} -> {s.t + h:.6g} s"
    if kind == "singular":
        return SimulationError(f"the Newton matrix is singular in {where} ({detail}); check the boundary "
                               "conditions and joints (a body needs its joint to hold it)")
    if kind == "not finite":
        return SimulationError(f"Newton diverged in {where}: the residual is not finite at iteration "
                               f"{detail}")
    res_norm, max_iter, tol, cons = detail
    return SimulationError(f"Newton did not converge in {where}: residual {res_norm:.3e} after {max_iter} "
                           f"iterations (tolerance {tol:.3e}"
                           + (f"; constraint violation {cons:.3e} m" if cons else "") + ")")

METHODS = ("generalized-alpha", "hht-alpha")
NEWTON = ("full", "modified")
# A reused Newton matrix is refreshed once an increment shrinks by less than this factor.
MAX_RATE = 0.7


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
    u: np.ndarray         # coordinates q
    v: np.ndarray
    acc: np.ndarray       # q̈
    a: np.ndarray         # the acceleration-like variable of generalized-α
    lam: np.ndarray       # Lagrange multipliers
    dissipated: float = 0.0
    damping_power: float = 0.0
    scale: float = 1e-300  # force scale of this (converged) state, for the next step's test
    error: float = 0.0     # local error estimate of the step that led here (error control only)
    h_next: float = 0.0    # the step error control chose to take next (0: none)


@dataclass
class Integrator:
    model: object
    dt: float
    rho_inf: float = 0.8
    method: str = "generalized-alpha"
    newton: str = "modified"      # modified: reuse the factorisation while it contracts; full: fresh each
    tol: float = 1e-8
    max_iter: int = 30
    # > 0: Newton stops at this share of the step's truncation error, not at tol, but never
    # further than newton_cap·length from the step's solution nor nearer than tol·length
    newton_share: float = 0.0
    newton_cap: float = 0.0
    compiled: bool = True         # the compiled step (ancf.stepper); False: the Python reference
    timing: Timing = field(default_factory=Timing)

    def __post_init__(self):
        if not self.dt > 0:
            raise ValueError(f"dt = {self.dt}: must be positive")
        if self.newton not in NEWTON:
            raise ValueError(f"newton = {self.newton!r}: expected one of {', '.join(NEWTON)}")
        self.am, self.af, self.gamma, self.beta = coefficients(self.method, self.rho_inf)
        self._length = self.model.length
        self._weights = self.model.increment_weights()
        self._solver = DirectSolver(symmetric=self.model.symmetric and self.model.m == 0)
        self._stepper = None
        if not self.compiled and self.newton != "full":
            raise ValueError("the Python reference step is full Newton: compiled=False needs newton='full'")
        if self.compiled:
            from ancf.stepper import Stepper
            self._stepper = Stepper(self.model.step_layout())

    def initial_state(self, u=None, v=None, t=0.0):
        """The state at t with the accelerations and multipliers the equations require."""
        m = self.model
        u = m.q0() if u is None else np.array(u, dtype=float)
        v = np.zeros(m.n) if v is None else np.array(v, dtype=float)
        acc, lam, power = m.initial_acceleration(u, v)
        scale = m.residual(u, v, acc, lam, 0.0, 0.0, tangent=False).scale
        return State(t, u, v, acc, acc.copy(), lam, 0.0, power, scale)

    def energies(self, s):
        """Kinetic, strain, external (dead-load potential) and dissipated energy, and their sum."""
        e = self.model.energies(s.u, s.v, self._stepper)
        e["dissipated"] = s.dissipated
        e["total"] = e["kinetic"] + e["strain"] + e["external"] + s.dissipated
        return e

    def newton_factors(self, h):
        """(β′, γ′) = (∂q̈/∂q, ∂v/∂q) of a step of h: its Newton matrix is β′M + γ′C + K."""
        return (1 - self.am) / (self.beta * h * h * (1 - self.af)), self.gamma / (self.beta * h)

    def step(self, s, h):
        """One step of size h from state s; returns the new state or raises SimulationError."""
        if self._stepper is not None:
            return self._compiled_step(s, h)
        return self._reference_step(s, h)

    def _reference_step(self, s, h):
        """The step in Python with full Newton: the reference the compiled step is tested against."""
        m, am, af, gamma, beta = self.model, self.am, self.af, self.gamma, self.beta
        t0 = time.perf_counter()
        n = m.n
        acc, lam = s.acc.copy(), s.lam.copy()
        a = (af * s.acc - am * s.a + (1 - af) * acc) / (1 - am)
        u = s.u + h * s.v + h * h * ((0.5 - beta) * s.a + beta * a)
        v = s.v + h * ((1 - gamma) * s.a + gamma * a)
        bp, gp = self.newton_factors(h)
        res_norm, scale, cons, finite = np.inf, 1.0, 0.0, True
        tol = self.tol
        for it in range(1, self.max_iter + 1):
            ta = time.perf_counter()
            res = m.residual(u, v, acc, lam, bp, gp, True)
            tb = time.perf_counter()
            self.timing.assembly += tb - ta
            res_norm = float(np.linalg.norm(res.r))
            cons = float(np.linalg.norm(res.phi)) if len(res.phi) else 0.0
            # The scale comes from the last converged state and the applied loads, not from
            # this iterate, whose own internal forces could be anything.
            scale = max(s.scale, res.external)
            if not (np.isfinite(res_norm) and np.isfinite(cons)):
                finite = False
                break
            if res_norm <= tol * scale and cons <= tol * self._length:
                return self._accept(s, h, u, v, acc, a, lam, it - 1, t0, res.power, res.scale)
            try:
                solve = self._solver.factorize(newton_matrix(res, bp))
            except (RuntimeError, np.linalg.LinAlgError) as err:
                raise _failure("singular", s, h, err) from None
            self.timing.factorizations += 1
            self.timing.factorization += time.perf_counter() - tb
            tb = time.perf_counter()
            rhs = np.concatenate([res.r, bp * res.phi]) if len(res.phi) else res.r
            sol = -solve(rhs)
            self.timing.solve += time.perf_counter() - tb
            du = sol[:n]
            u = u + du
            v = v + gp * du
            acc = acc + bp * du
            a = a + (1 - af) / (1 - am) * bp * du
            if len(res.phi):
                lam = lam + bp * sol[n:]
            tol = self._newton_tol(h, acc, s.acc)
            # The residual of a stiff plate has a round-off floor far above tol·|F|; an
            # increment this small (tol times the plate's size, in metres) is converged all the same.
            limit = tol * self._length
            if float(np.linalg.norm(self._weights * du)) <= limit and cons <= limit:
                return self._accept(s, h, u, v, acc, a, lam, it, t0, None, res.scale)
        self.timing.total += time.perf_counter() - t0
        if not finite:
            raise _failure("not finite", s, h, it)
        raise _failure("not converged", s, h, (res_norm, self.max_iter, self.tol * scale, cons))

    def _newton_tol(self, h, acc, acc0):
        """Newton's relative tolerance at an iterate with accelerations acc, as the compiled step
        takes it: tol, or newton_share of the step's truncation error h²|β − 1/6||Δq̈| (Zienkiewicz
        & Xie's estimate, in the metres of the convergence test) within [tol, newton_cap]."""
        if not self.newton_share > 0:
            return self.tol
        estimate = abs(self.beta - 1 / 6) * h * h * float(np.linalg.norm(self._weights * (acc - acc0)))
        return max(self.tol, min(self.newton_share * estimate / self._length, max(self.newton_cap, self.tol)))

    def _compiled_step(self, s, h):
        st, t0 = self._stepper, time.perf_counter()
        before = self._counters()
        n, m = len(s.u), len(s.lam)
        block = np.empty(4 * n + m)         # (one allocation: five cost a tenth of a small plate's step)
        new = [block[:n], block[n:2 * n], block[2 * n:3 * n], block[3 * n:4 * n], block[4 * n:]]
        outcome, it = st.step(s.u, s.v, s.acc, s.a, s.lam, *new, h, self.am, self.af, self.gamma, self.beta,
                              self.newton == "full", self.tol, self.max_iter, self._length, s.scale, MAX_RATE,
                              self.newton_share, self.newton_cap)
        self._add_timing(before)
        if outcome == CONVERGED:
            u, v, acc, a, lam = new
            return self._accept(s, h, u, v, acc, a, lam, it, t0, st.power, st.scale)
        self.timing.total += time.perf_counter() - t0
        raise self._outcome_error(outcome, it, s, h)

    def _counters(self):
        st = self._stepper
        return st.t_assembly, st.t_factor, st.t_solve, st.factorizations

    def _add_timing(self, before):
        st, tm = self._stepper, self.timing
        tm.assembly += st.t_assembly - before[0]
        tm.factorization += st.t_factor - before[1]
        tm.solve += st.t_solve - before[2]
        tm.factorizations += st.factorizations - before[3]

    def _outcome_error(self, outcome, it, s, h):
        """The SimulationError of a compiled step from s that ended with `outcome`."""
        st = self._stepper
        if outcome == SINGULAR:
            return _failure("singular", s, h, f"{st.storage} factorisation failed")
        if outcome == NOT_FINITE:
            return _failure("not finite", s, h, it)
        return _failure("not converged", s, h,
                        (st.res_norm, self.max_iter, self.tol * max(s.scale, st.external), st.cons))

    @property
    def batches(self):
        """Whether steps() can run several steps in compiled code (the compiled step)."""
        return self._stepper is not None

    def steps(self, s, h, count, first, every, rows, points, control=None, states=None,
              frame_every=0, row_steps=None):
        """Up to `count` steps of h from s in compiled code (ancf.stepper.Stepper.steps), with the
        output rows of steps first, first + 1, … that are multiples of `every` or of
        `frame_every` in `rows`; points: the output points' map (ancf.output.Recorder.point_map).

        control: StepControl.batch's, for error-controlled steps (h the first one's try; the
        batch ends at its t_end). states: each row's u and v are put there too (for fields and
        VTK frames); row_steps: each row's step number.

        Returns (the last converged state, steps done, rows written, the SimulationError of the
        step that failed or None, and with control, the next step's h and the error of a step
        the controller must redo, or None): advance(state, h, failed=error) halves a failed
        step, StepControl.step(..., failed=, error=) takes either.
        """
        st, t0 = self._stepper, time.perf_counter()
        before = self._counters()
        n, m = len(s.u), len(s.lam)
        work = np.empty((2, 4 * n + m))
        work[0] = np.concatenate((s.u, s.v, s.acc, s.a, s.lam))
        done, outcome, cur, written, t, dissipated, power, scale, iterations, it, h, error = st.steps(
            work, count, s.t, h, first, every, rows, s.dissipated, s.damping_power, s.scale,
            self.am, self.af, self.gamma, self.beta, self.newton == "full", self.tol, self.max_iter,
            self._length, MAX_RATE, self.newton_share, self.newton_cap, *points, control=control,
            states=states, frame_every=frame_every, row_steps=row_steps)
        self._add_timing(before)
        tm = self.timing
        # (a step the controller redoes counts, as it does one step at a time)
        tm.iterations += iterations + (it if outcome == REJECTED else 0)
        tm.steps += done + (outcome == REJECTED)
        tm.total += time.perf_counter() - t0
        x = work[cur]
        new = s if not done else State(t, x[:n], x[n:2 * n], x[2 * n:3 * n], x[3 * n:4 * n], x[4 * n:],
                                       dissipated, power, scale)
        if control is not None and done:
            new.h_next = h
        tried = h if control is None else min(h, control[0] - new.t)     # the step that failed
        failed = None if outcome in (CONVERGED, REJECTED) else self._outcome_error(outcome, it, new, tried)
        if control is None:
            return new, done, written, failed
        return new, done, written, failed, h, error if outcome == REJECTED else None

    def _accept(self, s, h, u, v, acc, a, lam, iterations, t0, power, scale):
        if power is None:
            power = self.model.damping_power(v)
        self.timing.iterations += iterations
        self.timing.steps += 1
        self.timing.total += time.perf_counter() - t0
        return State(s.t + h, u, v, acc, a, lam, s.dissipated + 0.5 * h * (s.damping_power + power), power,
                     scale)

    def advance(self, s, h, depth=0, failed=None):
        """A step of h, halved (up to three times) where Newton fails (failed: the SimulationError
        of a try of this step already made, ancf.dynamic.Integrator.steps).

        Run loops of steps inside `ancf.solvers.single_thread_blas()` (as `ancf.simulate`
        does): a multi-threaded BLAS waiting beside the kernels' OpenMP threads slows both.
        """
        try:
            if failed is not None:
                raise failed
            return self.step(s, h)
        except SimulationError as err:
            if depth >= 3:
                raise SimulationError(
                    f"{err}; halving the step to {h:.3g} s did not help: try a smaller [solver] dt, "
                    "a larger max_iter, rho_inf < 1 for more numerical damping, or newton = \"full\""
                    ) from None
            mid = self.advance(s, h / 2, depth + 1)
            return self.advance(mid, h / 2, depth + 1)


# The step-size controller: safety factor, growth limit, estimates it looks back on, and
# how far above target a step may land before it is redone.
SAFETY, MAX_GROWTH, HISTORY, REDO = 0.8, 1.5, 5, 2.0


@dataclass
class StepControl:
    """Error-controlled step sizes for generalized-α (an option; fixed steps are the default).

    The local error of the positions is estimated as h²·|β − 1/6|·max|q̈_{n+1} − q̈_n| over the
    position coordinates (Zienkiewicz & Xie's estimate for Newmark); tol·length is its target.
    The estimate is noisy (numerically damped high frequencies), so h follows the
    (target/error)^(1/3) rule from the largest of the last few estimates: it shrinks as soon
    as one is above target, grows (by 25 % or more; each new h costs a factorisation) only
    when all are well below it, and a step more than twice above target is redone.

    step() takes one step; compiled batches (Integrator.steps with batch()) estimate the error
    as step() does and call accept() after each step, and leave a step to redo to step().
    """
    tol: float
    h_max: float
    h_min: float = 1e-12
    rejected: int = 0
    recent: list = field(default_factory=list)
    positions: np.ndarray = field(default=None, repr=False)   # of the model, found at the first step
    limit: float = 0.0          # tol × the model's length (m)
    weight: float = 0.0         # |β − 1/6| of the integrator

    def prepare(self, integ):
        """What the controller needs of the model, found at its first step."""
        if self.positions is None:
            self.positions = np.asarray(integ.model.position_coordinates(), dtype=np.int_)
            self.limit, self.weight = self.tol * integ.model.length, abs(integ.beta - 1 / 6)

    def step(self, integ, s, h, failed=None, error=None):
        """(the accepted state, the next step size) from s with a first try of h. A first try
        already made (Integrator.steps) is given by its SimulationError (`failed`) or, where its
        error was too large, by that `error`."""
        self.prepare(integ)
        limit, positions, weight = self.limit, self.positions, self.weight
        while True:
            if error is None:
                new = integ.advance(s, h, failed=failed)
                failed = None
                error = h * h * weight * float(np.abs(new.acc[positions] - s.acc[positions]).max(initial=0.0))
            if error <= REDO * limit:
                break
            self.rejected += 1
            self.recent.clear()
            h *= max(0.2, SAFETY * (limit / error) ** (1 / 3))
            if h < self.h_min:
                raise SimulationError(f"error control: the step fell below {self.h_min:g} s at t = "
                                      f"{s.t:.6g} s (local error {error:.3e} m against {limit:.3e} m); "
                                      "raise [solver] tol_time")
            error = None
        new.error = error
        h = self.accept(error, h)
        new.h_next = h          # kept in checkpoints, so that a resumed run goes on with it
        return new, h

    def accept(self, error, h):
        """The next step size after a step of h accepted with this error (at most REDO·limit)."""
        limit = self.limit
        self.recent = (self.recent + [error])[-HISTORY:]
        factor = SAFETY * (limit / max(max(self.recent), 1e-300)) ** (1 / 3)
        if error > limit:
            h *= max(0.5, factor)
            self.recent.clear()
        elif factor > 1.25 and len(self.recent) == HISTORY:
            h = min(h * min(factor, MAX_GROWTH), self.h_max)
            self.recent.clear()
        return h

    def batch(self, integ, t_end):
        """Integrator.steps' `control` for error-controlled steps up to t_end."""
        self.prepare(integ)
        return t_end, self.accept, self.positions, self.weight, REDO * self.limit
