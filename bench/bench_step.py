"""Cost of one dynamic step of the free plate, split into its parts, from 6 × 2 to 64 × 32.

    python bench/bench_step.py                  # all meshes, both Newton variants
    python bench/bench_step.py --meshes 6x2     # one mesh
    python bench/bench_step.py --case loaded_plate --meshes 6x2,16x8   # with the weight

Per step: element kernels (force + tangent, or force only), scattering into the sparse
system, factorisation, triangular solves, and the Python that remains. The plate drops
from flat under gravity (the paper's 0.4 × 0.2 × 0.0004 m plate, dt = 2 ms, ρ∞ = 0.8);
with --case loaded_plate it carries the weight and the air drag of Table I.
"""
import argparse
import dataclasses
import time

from threadpoolctl import threadpool_info

from ancf.case import Damping, Mesh, load_case
from ancf.commands import system_of
from ancf.dynamic import Integrator
from ancf.solvers import single_thread_blas


class CountingModel:
    """Times the element kernels inside the plate's force and tangent calls."""

    def __init__(self, model):
        self.model, self.kernel = model, 0.0
        el = model.element
        for name in ("force", "force_tangent"):
            inner = getattr(el, name)

            def timed(*a, _inner=inner, **k):
                t = time.perf_counter()
                out = _inner(*a, **k)
                self.kernel += time.perf_counter() - t
                return out
            setattr(el, name, timed)


def measure(case_name, n1, n2, newton, steps):
    case = load_case(case_name)
    case = dataclasses.replace(case, mesh=Mesh(n1, n2), damping=Damping()) if case_name == "free_plate" \
        else dataclasses.replace(case, mesh=Mesh(n1, n2))
    model = system_of(case)
    counter = CountingModel(getattr(model, "plate", model))
    integ = Integrator(model, 2e-3, 0.8, newton=newton)
    s = integ.initial_state()
    with single_thread_blas():
        s = integ.advance(s, 2e-3)             # warm-up: first factorisation, caches
        integ.timing.__init__()
        counter.kernel = 0.0
        for _ in range(steps):
            s = integ.advance(s, 2e-3)
    t = integ.timing
    per = lambda x: 1e3 * x / t.steps  # noqa: E731
    return {"mesh": f"{n1}x{n2}", "dofs": model.n + model.m, "newton": newton, "step_ms": per(t.total),
            "kernel_ms": per(counter.kernel), "scatter_ms": per(t.assembly - counter.kernel),
            "factor_ms": per(t.factorization), "solve_ms": per(t.solve), "python_ms": per(t.python()),
            "iterations": t.iterations / t.steps, "factorizations": t.factorizations / t.steps}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--meshes", default="6x2,12x4,16x8,32x16,64x32")
    ap.add_argument("--steps", type=int, default=0, help="steps per mesh (default: by size)")
    ap.add_argument("--case", default="free_plate", help="bundled case (default free_plate, undamped)")
    ap.add_argument("--newton", default="full,modified", help="Newton variants to time (default both)")
    args = ap.parse_args()
    blas = [i["internal_api"] for i in threadpool_info() if i["user_api"] == "blas"]
    print(f"BLAS: {blas}; element kernels on OMP_NUM_THREADS (default all) cores\n")
    print("| mesh | unknowns | Newton | step (ms) | kernels | scatter | factorisation | solve | Python | iterations/step | factorisations/step |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for mesh in args.meshes.split(","):
        n1, n2 = map(int, mesh.split("x"))
        steps = args.steps or max(3, int(2e4 / (n1 * n2 * 12)))
        for newton in args.newton.split(","):
            r = measure(args.case, n1, n2, newton, steps)
            print(f"| {r['mesh']} | {r['dofs']} | {newton} | {r['step_ms']:.2f} | {r['kernel_ms']:.2f} | "
                  f"{r['scatter_ms']:.2f} | {r['factor_ms']:.2f} | {r['solve_ms']:.2f} | {r['python_ms']:.2f} | "
                  f"{r['iterations']:.1f} | {r['factorizations']:.2f} |", flush=True)


if __name__ == "__main__":
    main()
