"""This build's element kernels against another build's, in one process (same element ABI).

    OMP_NUM_THREADS=1 python bench/compare_kernels.py OTHER/generated/plate_kernels.cpython-311-x86_64-linux-gnu.so
    python bench/compare_kernels.py OTHER.so --rounds 30 --rules 6,3,10,2

On this VM two processes running the same code differ by up to 1.5× within minutes, so
before/after figures from separate runs say little below that. Here both builds run in
the same process, alternating round by round on the same 12 elements (the loaded plate's
size), and each keeps its fastest round: force, force + tangent and energy at each rule
(default: the 5 × 5 residual rule and the 4 × 4 rule of modified Newton's matrix), µs an
element, with the largest relative difference of their results.
"""
import argparse
import importlib.util
import time

import numpy as np

from ancf import testing as reference
from ancf.element import PlateElement, rigidities
from ancf.generated import plate_kernels
from ancf.kernels import PlateKernels

E, NU, H, A, B = 189e9, 0.3, 4e-4, 0.4 / 6, 0.2 / 2      # the paper's plate, 6 × 2 elements
BATCHES = (("force", 400), ("force + tangent", 20), ("energy", 400))


def load(path):
    """Another build of plate_kernels, as a module of its own (its init function's name)."""
    spec = importlib.util.spec_from_file_location("plate_kernels", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def call(k, what, e, el, P, Q, K, U):
    if what == "force":
        k.element_force(e, el.ta, el.wa, el.tb, el.wb, P, Q)
    elif what == "energy":
        k.element_energy(e, el.ta, el.wa, el.tb, el.wb, P, U)
    else:
        k.element_force_tangent(e, el.ta, el.wa, el.tb, el.wb, P, Q, K)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("other", help="the other build's plate_kernels extension (.so)")
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("--rules", default="5,4", help="Gauss points a side of each rule, comma-separated")
    args = ap.parse_args()
    builds = {"other": PlateKernels(load(args.other)), "this": PlateKernels(plate_kernels)}
    D = rigidities(E, E, E / (2 * (1 + NU)), NU, H)
    ne = 12
    e = np.tile(reference.flat_element(A, B), (ne, 1)) + 1e-3 * np.random.default_rng(0).standard_normal((ne, 48))
    print("| rule | kernel | other (µs/element) | this (µs/element) | other / this | max rel. difference |")
    print("|---|---|---|---|---|---|")
    for gauss in map(int, args.rules.split(",")):
        el = PlateElement(A, B, H, D, gauss=gauss)
        P = np.ascontiguousarray(el.params)
        out = {name: (np.empty((ne, 48)), np.empty((ne, 48, 48)), np.empty(ne)) for name in builds}
        best = {}
        for _ in range(args.rounds):
            for name, k in builds.items():
                for what, n in BATCHES:
                    t0 = time.perf_counter()
                    for _ in range(n):
                        call(k, what, e, el, P, *out[name])
                    t = (time.perf_counter() - t0) / n / ne * 1e6
                    best[name, what] = min(best.get((name, what), np.inf), t)
        for what, _ in BATCHES:
            results = []
            for name, k in builds.items():
                Q, K, U = out[name]
                call(k, what, e, el, P, Q, K, U)
                results.append(U.copy() if what == "energy" else np.concatenate(
                    [Q.ravel(), K.ravel()] if what != "force" else [Q.ravel()]))
            diff = np.abs(results[0] - results[1]).max() / np.abs(results[0]).max()
            print(f"| {gauss} × {gauss} | {what} | {best['other', what]:.2f} | {best['this', what]:.2f} | "
                  f"{best['other', what] / best['this', what]:.2f} | {diff:.1e} |", flush=True)


if __name__ == "__main__":
    main()
