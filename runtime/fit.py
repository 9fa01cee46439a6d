"""`ancf fit`: case parameters by nonlinear least squares of a simulated history against a
measured one (scipy.optimize.least_squares); every residual is a simulation on the engine,
and the forward-difference Jacobian's columns run together, in parallel.

The parameters are fitted relative to the case's values (x = θ/θ0, so E and α share one
scale) and keep their sign. Standard errors come from the covariance s² (JᵀJ)⁻¹ at the
optimum, s² = |r|²/(m − n): they are right for independent noise of equal variance.
"""
import csv
import json
import math
import time
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from ancf.case import CaseError, read_case_data
from ancf.study import Engine, case_hash, get_key, variant

# Relative forward-difference step. A simulated history carries the Newton tolerance's noise
# (about 1e-6 m on the plates here, from the modified Newton's refresh decisions): a 1e-4 step
# makes late-time derivatives mostly noise, a 1 % step keeps that under ~2 %.
STEP = 1e-2
XTOL = 1e-5   # relative change of the parameters that ends the fit (the noise floor is ~1e-6)


class FitError(RuntimeError):
    """A simulation the fit needed failed; the message says which parameters."""


def read_measured(path, t_col, column, window=None):
    """(t, y) from a CSV with header, within the window [t0, t1]."""
    try:
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
    except OSError as err:
        raise CaseError(f"--data {path}: cannot read it: {err.strerror or err}") from None
    if not rows:
        raise CaseError(f"--data {path}: empty")
    header = [h.strip() for h in rows[0]]
    for name, what in ((t_col, "--t"), (column, "--column")):
        if name not in header:
            raise CaseError(f"--data {path}: no column {name!r} ({what}); it has {', '.join(header)}")
    try:
        data = np.array([[float(r[header.index(t_col)]),
                          float(r[header.index(column)])] for r in rows[1:] if r])
    except (ValueError, IndexError) as err:
        raise CaseError(f"--data {path}: a row is not numbers: {err}") from None
    if window:
        data = data[(data[:, 0] >= window[0]) & (data[:, 0] <= window[1])]
    if len(data) < 3 or not np.all(np.isfinite(data)):
        raise CaseError(f"--data {path}: needs at least 3 finite samples"
                        + (f" in the window {window[0]:g} ... {window[1]:g} s" if window else ""))
    if np.any(np.diff(data[:, 0]) <= 0):
        raise CaseError(f"--data {path}: the times in {t_col!r} must increase")
    return data[:, 0], data[:, 1]


class Problem:
    """The fit's simulations: case(θ) for parameter values θ, run through the engine."""

    def __init__(self, source, params, t, y, column, out):
        self.data, self.source, self.title = read_case_data(source)
        self.params, self.t, self.y, self.column, self.out = list(params), t, y, column, Path(out)
        if not self.params or len(set(self.params)) != len(self.params):
            raise CaseError(f"--params {','.join(self.params)}: give each key once")
        self.theta0 = np.array([self._start(k) for k in self.params])
        if len(t) <= len(self.params):
            raise CaseError(f"--data: {len(t)} samples cannot determine {len(self.params)} parameters")
        base = self.case(self.theta0)
        dt = base.solver.dt
        # Simulate up to the last measured time (a whole number of steps), and nothing else.
        self.fixed = {"solver.t_end": max(math.ceil(t[-1] / dt - 1e-9) * dt, dt), "output.every": 1,
                      "output.vtk_every": 0, "output.plot": False}
        base = self.case(self.theta0)
        n_points = len(base.output.points)
        allowed = [f"{c}{i}" for i in range(1, n_points + 1) for c in "xyz"]
        if column not in allowed:
            raise CaseError(f"--column {column!r}: the case's output points give {', '.join(allowed)}")
        self.case(self.theta0 * (1 + STEP))    # the perturbed points are valid too
        self.simulations = self.reused = 0     # runs used, and those found done in DIR/runs

    def _start(self, key):
        try:
            value = get_key(self.data, key)
        except CaseError:
            raise CaseError(f"--params {key}: the case has no value for it to start from; set one "
                            "in the case file") from None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or value == 0:
            raise CaseError(f"--params {key} = {value!r}: the start must be a non-zero number")
        return float(value)

    def case(self, theta):
        values = {k: float(v) for k, v in zip(self.params, theta)}
        values.update(getattr(self, "fixed", {}))
        return variant(self.data, values, self.source, self.title)

    def simulate(self, engine, thetas):
        """The simulated column on the measured times for each θ (simulations in parallel)."""
        cases = [self.case(th) for th in thetas]
        jobs = [(c, self.out / "runs" / case_hash(c), (self.column,)) for c in cases]
        results = engine.run(jobs)
        out = []
        for th, r in zip(thetas, results):
            if r["status"] != "ok":
                what = ", ".join(f"{k} = {v:.6g}" for k, v in zip(self.params, th))
                raise FitError(f"the simulation with {what} failed: {r['error']}")
            self.simulations += 1
            self.reused += bool(r["reused"])
            s = r["series"]
            out.append(np.interp(self.t, s["t"], s[self.column]))
        return out


def fit(source, data, t_col, column, params, out="out", window=None, scheduler=None, workers=None,
        progress=True, max_nfev=40, problem=None):
    """Fit; writes DIR/fit.json and DIR/fit.png, returns the fit.json dict."""
    t, y = read_measured(data, t_col, column, window) if problem is None else (problem.t, problem.y)
    prob = problem or Problem(source, params, t, y, column, out)
    theta0, cache = prob.theta0, {}
    t_start = time.perf_counter()
    with Engine(scheduler, workers) as engine:
        def residual(x):
            key = tuple(x)
            if key not in cache:
                cache[key] = prob.simulate(engine, [theta0 * x])[0] - y
                if progress:
                    rms = np.sqrt(np.mean(cache[key] ** 2))
                    print("fit: " + ", ".join(f"{k} = {v:.6g}" for k, v in zip(prob.params, theta0 * x))
                          + f": rms {rms:.4g}", flush=True)
            return cache[key]

        def jacobian(x):
            r0 = residual(x)
            h = STEP * np.maximum(np.abs(x), 1e-2)
            shifted = [x + h[j] * np.eye(len(x))[j] for j in range(len(x))]
            sims = prob.simulate(engine, [theta0 * s for s in shifted])     # one column each, together
            return np.column_stack([(s - y - r0) / h[j] for j, s in enumerate(sims)])

        lower = np.where(theta0 > 0, 0.0, -np.inf)
        upper = np.where(theta0 > 0, np.inf, 0.0)
        sol = least_squares(residual, np.ones(len(theta0)), jac=jacobian, bounds=(lower, upper),
                            method="trf", x_scale="jac", xtol=XTOL, max_nfev=max_nfev)
        initial = residual(np.ones(len(theta0))) + y
        fitted = residual(sol.x) + y
    theta = theta0 * sol.x
    m, n = len(y), len(theta)
    J = sol.jac / theta0                       # d r / d θ
    s2 = 2 * sol.cost / max(m - n, 1)
    try:
        cov = np.linalg.inv(J.T @ J) * s2
        stderr = np.sqrt(np.abs(np.diag(cov)))
    except np.linalg.LinAlgError:
        stderr = np.full(n, math.inf)
    result = {"params": dict(zip(prob.params, theta.tolist())),
              "stderr": dict(zip(prob.params, stderr.tolist())),
              "initial": dict(zip(prob.params, theta0.tolist())), "cost": float(sol.cost),
              "rms": float(np.sqrt(2 * sol.cost / m)), "n_simulations": prob.simulations,
              "reused": prob.reused,
              "nfev": int(sol.nfev), "njev": int(sol.njev or 0), "status": int(sol.status),
              "message": sol.message,
              "case": str(source), "data": str(data), "column": column, "samples": m,
              "window": list(window) if window else None, "wall_time_s": time.perf_counter() - t_start}
    Path(out).mkdir(parents=True, exist_ok=True)
    (Path(out) / "fit.json").write_text(json.dumps(result, indent=2) + "\n")
    _figure(Path(out) / "fit.png", t, y, initial, fitted, column, result)
    return result


def _figure(path, t, y, initial, fitted, column, result):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ancf.output import save_figure
    fig, (ax, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5), gridspec_kw={"height_ratios": (3, 1)})
    ax.plot(t, y, ".", ms=2.5, color="0.3", label="measured")
    ax.plot(t, initial, "--", lw=1, color="tab:orange", label="start")
    ax.plot(t, fitted, lw=1.3, color="tab:blue", label="fitted")
    ax.set_ylabel(f"{column} (m)")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    ax.set_title(", ".join(f"{k} = {v:.4g} ± {result['stderr'][k]:.2g}" for k, v in result["params"].items()),
                 fontsize=9)
    ax2.plot(t, fitted - y, lw=0.8, color="tab:red")
    ax2.set_ylabel("fitted − measured")
    ax2.set_xlabel("t (s)")
    ax2.grid(True, alpha=0.3)
    save_figure(fig, path, 100)
