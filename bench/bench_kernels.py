"""Element kernel throughput: compiled kernels against the NumPy oracle, in one run.

    OMP_NUM_THREADS=1 python bench/bench_kernels.py        # single-thread figures
    python bench/bench_kernels.py --threads 2               # the kernels' OpenMP loop on 2 cores

Prints evaluations per second for batches of 1, 12 and 1000 elements, the flops per
element (generated operation counts plus the gather/scatter loops) and the achieved rate
as a fraction of single-thread DGEMM (NumPy matmul) measured in the same run.
"""
import argparse
import os
import sys
import time

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--threads", type=int, default=1, help="OpenMP threads of the kernels")
parser.add_argument("--seconds", type=float, default=0.5, help="time per measurement")
args = parser.parse_args()
os.environ["OMP_NUM_THREADS"] = str(args.threads)  # before the kernels' OpenMP runtime starts

import numpy as np  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

from ancf import testing as reference  # noqa: E402
from ancf.element import PlateElement, rigidities  # noqa: E402
from ancf.generated import plate_kernels  # noqa: E402

A, B, H, E, NU, GAUSS = 0.4 / 6, 0.1, 4e-4, 189e9, 0.3, 5


def rate(fn, seconds):
    """Calls per second of fn, best of three timed runs."""
    fn()
    n, t = 1, 0.0
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        t = time.perf_counter() - t0
        if t > seconds / 5:
            break
        n *= 2
    best = t
    for _ in range(2):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, time.perf_counter() - t0)
    return n / best


def flops_per_element(gauss):
    """Floating-point operations of one element evaluation as the kernel performs them."""
    ops = plate_kernels.OPERATIONS
    n = gauss
    contract = 2 * (3 * 4 * n * 3 * 4) + 2 * (16 * 3 * 3 * n)   # T along p2 and Q back along p2
    gather = 2 * 5 * 3 * 4                                       # q from T along p1
    scatter = 3 * 5 * 4 * 3                                      # S += w A g
    force = contract + n * n * (gather + scatter + ops["energy_gradient"])
    pairs = 6                                                    # (c, cc) with c <= cc
    tangent_point = (gather + scatter + ops["energy_hessian"] + 5 * 16   # N = A ⊗ B
                     + pairs * 5 * 16 * (2 * 5 + 1)                      # HB = w H N
                     + 16 * pairs * 16 * 2 * 5)                          # Kl += Nᵀ HB
    return force, contract + n * n * tangent_point


def main():
    D = rigidities(E, E, E / (2 * (1 + NU)), NU, H)
    compiled = PlateElement(A, B, H, D, gauss=GAUSS)
    oracle = reference.ReferencePlateElement(A, B, H, D, gauss=GAUSS)
    rng = np.random.default_rng(0)
    f_force, f_tangent = flops_per_element(GAUSS)
    with threadpool_limits(limits=1, user_api="blas"):  # the oracle and DGEMM on one core
        m = np.random.default_rng(1).standard_normal((1000, 1000))
        dgemm = 2 * 1000**3 * rate(lambda: m @ m, args.seconds)
        print(f"single-thread DGEMM (NumPy matmul, n=1000): {dgemm / 1e9:.1f} GFlop/s")
        print(f"flops per element ({GAUSS}x{GAUSS} Gauss): force {f_force}, force+tangent {f_tangent}")
        print(f"kernel threads: {args.threads}; oracle: NumPy with one BLAS thread\n")
        print("| batch | force: kernel/s | oracle/s | ratio | force+tangent: kernel/s | oracle/s | ratio "
              "| force vs tangent | kernel GFlop/s (F, F+K) | % DGEMM (F, F+K) |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for ne in (1, 12, 1000):
            e = np.tile(reference.flat_element(A, B), (ne, 1)) + 1e-3 * rng.standard_normal((ne, 48))
            Q, K = np.empty((ne, 48)), np.empty((ne, 48, 48))
            kf = ne * rate(lambda e=e, Q=Q: compiled.force(e, out=Q), args.seconds)
            kt = ne * rate(lambda e=e, Q=Q, K=K: compiled.force_tangent(e, out=(Q, K)), args.seconds)
            of = ne * rate(lambda e=e: oracle.force(e), args.seconds)
            ot = ne * rate(lambda e=e: oracle.force_tangent(e), args.seconds)
            gf, gt = kf * f_force / 1e9, kt * f_tangent / 1e9
            print(f"| {ne} | {kf:,.0f} | {of:,.0f} | {kf / of:.1f}x | {kt:,.0f} | {ot:,.0f} | {kt / ot:.1f}x "
                  f"| {kf / kt:.1f}x | {gf:.2f}, {gt:.2f} | {100 * gf * 1e9 / dgemm:.0f}%, {100 * gt * 1e9 / dgemm:.0f}% |")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
