"""Sparse direct solvers on the real Newton matrices of the free plate (issue 7, item 4).

    pip install cvxopt pypardiso qdldl cholespy    # the candidates beyond SciPy (not the bench extra)
    python bench/bench_sparse.py                   # meshes 32x16, 64x32, 128x64 (a few minutes)
    python bench/bench_sparse.py --meshes 32x16 --saddle 32x16

The matrix is S = β′M + K of the free plate (ν = 0.3, clamped at p1 = 0, flat), with
β′ = (1 − α_m)/(β dt² (1 − α_f)) for generalized-α, ρ∞ = 0.8, dt = 2 ms: symmetric positive
definite. --saddle adds the loaded plate's saddle point [S, s Φ_qᵀ; s Φ_q, 0] (the 0.26 kg
weight on a fixed joint: 7 more coordinates, 7 constraint rows), symmetric indefinite.

Per candidate and matrix, each in a fresh subprocess on one thread (MKL_NUM_THREADS,
OMP_NUM_THREADS, OPENBLAS_NUM_THREADS = 1, as the solver runs beside the element loop):
the first factorisation (ordering, symbolic analysis and numbers), a refactorisation of a
matrix of the same pattern with other values (only the numbers, where the library keeps its
analysis), one solve, the relative residual |Sx − b|/|b|, the factor's nonzeros where the
library tells them, and the peak resident memory above what was in use before the first
factorisation (VmHWM, reset there). A candidate that is missing, fails or takes more than --timeout
seconds says so in its row.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

CACHE = Path(tempfile.gettempdir()) / "ancf-bench-sparse"


def newton_matrix_of(case_name, n1, n2):
    """The Newton matrix of the case at its flat, resting state for a dt = 2 ms step."""
    import dataclasses

    from ancf.case import Damping, Mesh, load_case
    from ancf.dynamic import coefficients
    from ancf.solvers import newton_matrix
    from ancf.system import system_of
    case = load_case(case_name)
    case = dataclasses.replace(case, mesh=Mesh(n1, n2), damping=Damping())
    model = system_of(case)
    am, af, gamma, beta = coefficients("generalized-alpha", 0.8)
    dt = 2e-3
    bp, gp = (1 - am) / (beta * dt * dt * (1 - af)), gamma / (beta * dt)
    zero = np.zeros(model.n)
    res = model.residual(model.q0(), zero, zero, np.zeros(model.m), bp, gp, True)
    return sps.csr_matrix(newton_matrix(res, bp))


def cached_matrix(kind, mesh):
    path = CACHE / f"{kind}_{mesh}.npz"
    if not path.exists():
        CACHE.mkdir(exist_ok=True)
        n1, n2 = map(int, mesh.split("x"))
        sps.save_npz(path, newton_matrix_of("free_plate" if kind == "spd" else "loaded_plate", n1, n2))
    return sps.load_npz(path).tocsr()


# ------------------------------------------------------------ candidates
# Each takes the CSR matrix and returns (refactorise(A) -> solve, fill nnz or None); the
# first call of the returned factory is timed as the first factorisation, the second as the
# refactorisation of a matrix of the same pattern.

def banded(A):
    """DirectSolver's banded Cholesky, whatever the band (the runtime stops at BAND_FLOPS_LIMIT)."""
    import ancf.solvers
    ancf.solvers.BAND_FLOPS_LIMIT = np.inf       # this subprocess only
    s = ancf.solvers.DirectSolver(symmetric=True)
    s._analyse(A)
    return s.factorize, A.shape[0] * (s._band[0] + 1)


def superlu(permc, symmetric_mode):
    def make(A):
        fill = {}

        def fact(A):
            opts = dict(SymmetricMode=True) if symmetric_mode else {}
            lu = spla.splu(A.tocsc(), permc_spec=permc, diag_pivot_thresh=0.0 if symmetric_mode else 1.0,
                           options=opts)
            fill["nnz"] = lu.L.nnz + lu.U.nnz
            return lu.solve
        return fact, fill
    return make


def cholmod_cvxopt(A):
    """CHOLMOD (SuiteSparse) as bundled in CVXOPT's wheels, through ancf.sparse_cholesky."""
    from ancf.sparse_cholesky import SparseCholesky
    s = SparseCholesky(A)
    fill = {}

    def fact(A):
        from cvxopt import cholmod
        solve = s.factorize(A)
        factor = next(slot[0] for slot in s._slots if slot and slot[1]() is solve)
        fill["nnz"] = lambda: len(cholmod.getfactor(factor).V)    # counted after the timings
        return solve
    return fact, fill


def direct_solver(A):
    """ancf.solvers.DirectSolver as it is on this branch, its own choice for the matrix."""
    from ancf.solvers import DirectSolver
    s = DirectSolver(symmetric=A.diagonal().min() > 0)     # the saddle point has a zero block
    return s.factorize, {}


def upper_with_diagonal(A):
    """The upper triangle with every diagonal entry stored, zero or not (the saddle point's
    rows): PARDISO and QDLDL need them."""
    T = sps.triu(A, format="coo")
    n, diag = A.shape[0], np.arange(A.shape[0])
    U = sps.coo_matrix((np.r_[T.data, np.zeros(n)], (np.r_[T.row, diag], np.r_[T.col, diag])),
                       A.shape).tocsc()
    U.sort_indices()
    return U


def pardiso(mtype):
    """MKL PARDISO through pypardiso on the upper triangle: real symmetric positive definite
    (mtype 2) or indefinite (-2, Bunch-Kaufman pivoting in supernodes)."""
    return lambda A: _pardiso(A, mtype)


def _pardiso(A, mtype):
    # pypardiso's own factorize() redoes the analysis every time: its phases are called
    # directly here, 12 (analysis and numbers) first, then 22 (numbers only) and 33 (solve).
    import pypardiso
    p = pypardiso.PyPardisoSolver(mtype=mtype)
    fill = {}

    def fact(A):
        U = upper_with_diagonal(A).tocsr()
        p.set_phase(12 if "nnz" not in fill else 22)
        p._check_A(U)
        p._call_pardiso(U, np.zeros((A.shape[0], 1)))
        fill["nnz"] = int(p.get_iparm(18))

        def solve(b):
            p.set_phase(33)
            return p._call_pardiso(U, np.ascontiguousarray(b.reshape(-1, 1))).ravel()
        return solve
    return fact, fill


def qdldl_(A):
    import qdldl
    state, fill = {}, {}

    def fact(A):
        C = upper_with_diagonal(A)
        if "s" not in state:
            state["s"] = qdldl.Solver(C, upper=True)
        else:
            state["s"].update(C, upper=True)
        fill["nnz"] = lambda: state["s"].factors()[0].nnz + A.shape[0]    # after the timings
        return state["s"].solve
    return fact, fill


def cholespy_(A):
    import cholespy

    def fact(A):
        C = A.tocsc()
        s = cholespy.CholeskySolverD(A.shape[0], C.indptr.astype(np.int32), C.indices.astype(np.int32),
                                     C.data, cholespy.MatrixType.CSC)

        def solve(b):
            x = np.zeros_like(b)
            s.solve(np.ascontiguousarray(b), x)
            return x
        return solve
    return fact, {}


CANDIDATES = {
    "DirectSolver (this branch's choice)": direct_solver,
    "banded Cholesky (DirectSolver's, any band)": banded,
    "SuperLU, COLAMD (DirectSolver's before)": superlu("COLAMD", False),
    "SuperLU, MMD_AT_PLUS_A, symmetric mode, diagonal pivots": superlu("MMD_AT_PLUS_A", True),
    "CHOLMOD (cvxopt, ancf.sparse_cholesky)": cholmod_cvxopt,
    "PARDISO SPD (pypardiso, MKL)": pardiso(2),
    "PARDISO symmetric indefinite (pypardiso, MKL)": pardiso(-2),
    "QDLDL (qdldl)": qdldl_,
    "CHOLMOD (cholespy)": cholespy_,
}


def status_mb(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1]) / 1024


def reset_peak():
    """Restart the peak-RSS count here (ru_maxrss would carry the parent's over exec)."""
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")


def measure(name, kind, mesh):
    A = cached_matrix(kind, mesh)
    rng = np.random.default_rng(1)
    b = rng.standard_normal(A.shape[0])
    A.sort_indices()
    # Same pattern, other numbers, same inertia: D A D with a positive diagonal D.
    rows = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
    d = 1 + 0.01 * np.sin(0.37 * np.arange(A.shape[0]))
    A2 = sps.csr_matrix((A.data * d[rows] * d[A.indices], A.indices, A.indptr), A.shape)
    base = status_mb("VmRSS")
    reset_peak()
    t0 = time.perf_counter()
    fact, fill = CANDIDATES[name](A)
    solve = fact(A)
    t1 = time.perf_counter()
    solve = fact(A2)
    t2 = time.perf_counter()
    x = solve(b)
    t3 = time.perf_counter()
    peak = status_mb("VmHWM")
    fill = fill if isinstance(fill, dict) else {"nnz": fill}
    nnz = fill.get("nnz")
    fill["nnz"] = nnz() if callable(nnz) else nnz
    return {"first_s": t1 - t0, "refactor_s": t2 - t1, "solve_s": t3 - t2,
            "residual": float(np.linalg.norm(A2 @ x - b) / np.linalg.norm(b)),
            "fill": fill.get("nnz"), "peak_mb": peak - base, "n": A.shape[0], "nnz": A.nnz}


def in_subprocess(name, kind, mesh, timeout):
    env = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    try:
        p = subprocess.run([sys.executable, __file__, "--worker", json.dumps([name, kind, mesh])],
                           env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"error": f"more than {timeout:g} s"}
    if p.returncode:
        last = (p.stderr.strip().splitlines() or ["killed"])[-1]
        return {"error": last[:80]}
    return json.loads(p.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--meshes", default="32x16,64x32,128x64")
    ap.add_argument("--saddle", default="32x16,64x32",
                    help="meshes for the loaded plate's saddle point ('' for none)")
    ap.add_argument("--only", default="", help="comma-separated substrings of candidate names")
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        print(json.dumps(measure(*json.loads(args.worker))))
        return
    names = [n for n in CANDIDATES if not args.only or any(s in n for s in args.only.split(","))]
    jobs = [("spd", m) for m in args.meshes.split(",") if m] + [("saddle",
                                                                 m) for m in args.saddle.split(",") if m]
    print("| matrix | unknowns | nnz(S) | solver | first factorisation (s) | refactorisation (s) | solve (ms) | "
          "rel. residual | factor nnz | peak memory (MB) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for kind, mesh in jobs:
        A = cached_matrix(kind, mesh)
        label = f"{'free plate' if kind == 'spd' else 'loaded plate, saddle point'} {mesh}"
        for name in names:
            r = in_subprocess(name, kind, mesh, args.timeout)
            if "error" in r:
                print(f"| {label} | {A.shape[0]} | {A.nnz:,} | {name} | – | – | – | {r['error']} | – | – |",
                      flush=True)
                continue
            fill = f"{r['fill']:,}" if r["fill"] else "–"
            print(f"| {label} | {r['n']} | {r['nnz']:,} | {name} | {r['first_s']:.3f} | {r['refactor_s']:.3f} | "
                  f"{1e3 * r['solve_s']:.2f} | {r['residual']:.1e} | {fill} | {r['peak_mb']:.0f} |",
                  flush=True)


if __name__ == "__main__":
    main()
