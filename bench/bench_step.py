"""Cost of one dynamic step, split into its parts, from 6 × 2 to 128 × 64.

    python bench/bench_step.py                  # free plate, all meshes, both Newton variants
    python bench/bench_step.py --meshes 6x2     # one mesh
    python bench/bench_step.py --case loaded_plate --meshes 6x2,16x8   # with the weight and drag
    python bench/bench_step.py --python         # the Python reference step too (full Newton)
    python bench/bench_step.py --refresh-cost   # a new Newton matrix's cost in plain iterates
    python bench/bench_step.py --refresh-iterates 6,16 --rounds 5   # the stepper's price of one, compared

Per step, from the compiled step's own clocks: element kernels (force, and tangent where the
Newton matrix is refreshed), the rest of assembly (gather, scatter, damping, joints),
factorisation, triangular solves, and what remains (Python around the step); Newton
iterations and factorisations per step; the Newton matrix's storage. The plate drops from
flat under gravity (the paper's 0.4 × 0.2 × 0.0004 m plate, dt = 2 ms, ρ∞ = 0.8), so the
steps are those of a large motion; peak memory is the process's (ru_maxrss) after the mesh.
Newton's tolerance is the case's, as `ancf run` takes it (no tol given: a share of each step's
truncation error); --exact-tol: Newton to tol = 1e-8 in every step, as before 2026-12-18.
"""
import argparse
import dataclasses
import resource
import statistics
import time

import numpy as np
from threadpoolctl import threadpool_info

from ancf.case import Damping, Mesh, load_case
from ancf.dynamic import Integrator
from ancf.solvers import single_thread_blas
from ancf.stepper import Stepper
from ancf.system import system_of


def integrator(case_name, n1, n2, newton, compiled=True, exact_tol=False):
    case = load_case(case_name)
    case = dataclasses.replace(case, mesh=Mesh(n1, n2), damping=Damping()) if case_name == "free_plate" \
        else dataclasses.replace(case, mesh=Mesh(n1, n2))
    model = system_of(case)
    share, cap = (0.0, 0.0) if exact_tol else case.solver.truncation_share
    return Integrator(model, 2e-3, 0.8, newton=newton, tol=case.solver.step_tol, compiled=compiled,
                      newton_share=share, newton_cap=cap)


def timed_steps(integ, steps):
    """(the last state, wall time, the compiled step's kernel time) of `steps` steps of 2 ms
    after two warm-up steps (the first factorisation, caches); integ.timing counts from there."""
    st, s = integ._stepper, integ.initial_state()
    with single_thread_blas():
        for _ in range(2):
            s = integ.advance(s, 2e-3)
        integ.timing.__init__()
        k0 = st.t_kernels if st else 0.0
        t0 = time.perf_counter()
        for _ in range(steps):
            s = integ.advance(s, 2e-3)
        wall = time.perf_counter() - t0
    return s, wall, (st.t_kernels - k0) if st else float("nan")


def measure(case_name, n1, n2, newton, steps, compiled=True, exact_tol=False, refresh_iterates=None):
    integ = integrator(case_name, n1, n2, newton, compiled, exact_tol)
    model, st = integ.model, integ._stepper
    if refresh_iterates is not None:
        st = integ._stepper = Stepper({**model.step_layout(), "refresh_iterates": refresh_iterates})
    _, wall, kernels = timed_steps(integ, steps)
    t = integ.timing
    per = lambda x: 1e3 * x / t.steps  # noqa: E731
    return {"mesh": f"{n1}x{n2}", "dofs": model.n + model.m,
            "newton": newton + ("" if compiled else " (Python)"),
            "storage": st.storage if st else "-", "step_ms": 1e3 * wall / t.steps,
            "kernel_ms": per(kernels), "assembly_ms": per(t.assembly - kernels) if st else per(t.assembly),
            "factor_ms": per(t.factorization), "solve_ms": per(t.solve), "python_ms": per(t.python()),
            "iterations": t.iterations / t.steps, "factorizations": t.factorizations / t.steps,
            "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def best_of(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def refresh_cost(case_name, n1, n2, steps):
    """What a new Newton matrix costs in plain iterates, as modified Newton meets them in this
    mesh's steps: an iterate is a residual and a solve; a refresh, the residual's extra for
    the tangent (modified Newton's Gauss rule) and its scatter, and the factorisation. Solves
    and factorisations from the steps' clocks, residuals timed at the last step's state
    (fastest of several)."""
    integ = integrator(case_name, n1, n2, "modified")
    st = integ._stepper
    s, _, _ = timed_steps(integ, steps)
    t = integ.timing
    solve, factor = t.solve / t.iterations, t.factorization / max(t.factorizations, 1)
    with single_thread_blas():
        q, v, acc = (np.ascontiguousarray(x, dtype=float) for x in (s.u, s.v, s.acc))
        lam = np.ascontiguousarray(s.lam if len(s.lam) else np.zeros(1), dtype=float)
        repeat = max(3, int(2e4 / (n1 * n2)))
        plain = best_of(lambda: st.residual(q, v, acc, lam), repeat)
        tangent = best_of(lambda: st.residual(q, v, acc, lam, 1.0, True, 1e5, 1e3, False), repeat)
    iterate, refresh = plain + solve, tangent - plain + factor
    return {"storage": st.storage, "residual": plain, "solve": solve, "tangent": tangent - plain, "factor": factor,
            "ratio": refresh / iterate, "refresh_iterates": st.refresh_iterates}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--meshes", default="6x2,12x4,16x8,32x16,64x32")
    ap.add_argument("--steps", type=int, default=0, help="steps per mesh (default: by size)")
    ap.add_argument("--case", default="free_plate", help="bundled case (default free_plate, undamped)")
    ap.add_argument("--newton", default="full,modified")
    ap.add_argument("--python", action="store_true", help="also time the Python reference step (full Newton)")
    ap.add_argument("--exact-tol", action="store_true", help="Newton to tol = 1e-8 in every step")
    ap.add_argument("--refresh-cost", action="store_true",
                    help="what a new Newton matrix costs in plain iterates (modified Newton), per mesh")
    ap.add_argument("--refresh-iterates", default="",
                    help="comma-separated values of the stepper's refresh_iterates to compare (modified Newton)")
    ap.add_argument("--rounds", type=int, default=1, help="interleaved rounds (median step time)")
    args = ap.parse_args()
    if args.refresh_cost:
        return print_refresh_costs(args)
    if args.refresh_iterates:
        return print_refresh_sweep(args)
    blas = [i["internal_api"] for i in threadpool_info() if i["user_api"] == "blas"]
    print(f"BLAS: {blas} (one thread in the step); element kernels on OMP_NUM_THREADS (default all) cores\n")
    print("| mesh | unknowns | Newton | storage | step (ms) | kernels | rest of assembly | factorisation | solve | "
          "Python | iterations/step | factorisations/step | peak RSS (MB) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for mesh in args.meshes.split(","):
        n1, n2 = map(int, mesh.split("x"))
        steps = steps_of(args, n1, n2)
        runs = [(newton,
                 True) for newton in args.newton.split(",")] + ([("full", False)] if args.python else [])
        for newton, compiled in runs:
            r = measure(args.case, n1, n2, newton, steps, compiled, args.exact_tol)
            print(f"| {r['mesh']} | {r['dofs']} | {r['newton']} | {r['storage']} | {r['step_ms']:.2f} | "
                  f"{r['kernel_ms']:.2f} | {r['assembly_ms']:.2f} | {r['factor_ms']:.2f} | {r['solve_ms']:.2f} | "
                  f"{r['python_ms']:.2f} | {r['iterations']:.1f} | {r['factorizations']:.2f} | {r['rss_mb']:.0f} |",
                  flush=True)


def steps_of(args, n1, n2):
    return args.steps or max(3, int(4e4 / (n1 * n2 * 12)))


def print_refresh_costs(args):
    print("| mesh | storage | residual (µs) | solve | a refresh's tangent and scatter | factorisation | "
          "refresh / iterate | the stepper's refresh_iterates |")
    print("|---|---|---|---|---|---|---|---|")
    for mesh in args.meshes.split(","):
        n1, n2 = map(int, mesh.split("x"))
        c = refresh_cost(args.case, n1, n2, steps_of(args, n1, n2))
        print(f"| {mesh} | {c['storage']} | {1e6 * c['residual']:.1f} | {1e6 * c['solve']:.1f} | "
              f"{1e6 * c['tangent']:.1f} | {1e6 * c['factor']:.1f} | {c['ratio']:.1f} | {c['refresh_iterates']:g} |",
              flush=True)


def print_refresh_sweep(args):
    values = [float(x) for x in args.refresh_iterates.split(",")]
    print(f"modified Newton; step: median of {args.rounds} interleaved round(s)\n")
    print("| mesh | refresh_iterates | step (ms) | fastest | iterations/step | factorisations/step |")
    print("|---|---|---|---|---|---|")
    for mesh in args.meshes.split(","):
        n1, n2 = map(int, mesh.split("x"))
        runs = {value: [] for value in values}
        for _ in range(args.rounds):
            for value in values:
                runs[value].append(measure(args.case, n1, n2, "modified", steps_of(args, n1, n2),
                                           refresh_iterates=value))
        for value, rs in runs.items():
            times = [r["step_ms"] for r in rs]
            print(f"| {mesh} | {value:g} | {statistics.median(times):.2f} | {min(times):.2f} | "
                  f"{rs[0]['iterations']:.2f} | {rs[0]['factorizations']:.3f} |", flush=True)


if __name__ == "__main__":
    main()
