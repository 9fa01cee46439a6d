"""Whole runs with fixed steps in compiled batches (ancf.commands.Batches, the default) against
the same runs one step at a time, interleaved so that the machine's drift hits both alike.

    OMP_NUM_THREADS=1 python bench/bench_batches.py                  # 4 runs, 7 rounds
    OMP_NUM_THREADS=1 python bench/bench_batches.py --rounds 11 --vtk   # with the cases' VTK frames

wall_time_s from summary.json (figures off; VTK off unless --vtk), median of the rounds;
the work (steps, Newton iterations) is the same both ways and is checked to be.
"""
import argparse
import dataclasses
import statistics
import tempfile
from pathlib import Path

from ancf import dynamic
from ancf.case import load_case
from ancf.commands import run

BENCH = Path(__file__).parent / "cases"
# (case, [solver] overrides): the last is error-controlled
CASES = (("loaded_plate", {}), (str(BENCH / "strip_6x1.toml"), {}), (str(BENCH / "strip_12x1_mass.toml"), {}),
         ("loaded_plate", {"tol_time": 1e-5, "dt_max": 0.1}))
BATCHES = dynamic.Integrator.batches


def one(case, batched):
    dynamic.Integrator.batches = BATCHES if batched else property(lambda self: False)
    try:
        with tempfile.TemporaryDirectory() as out:
            s = run(case, out, progress=False)
    finally:
        dynamic.Integrator.batches = BATCHES
    return s["wall_time_s"], (s["steps"], s["timing"]["newton_iterations"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--vtk", action="store_true", help="keep the cases' VTK frames")
    args = ap.parse_args()
    print("| case | steps | one step at a time (s) | in batches (s) | ratio |")
    print("|---|---|---|---|---|")
    for name, solver in CASES:
        case = load_case(name)
        o = case.output
        case = dataclasses.replace(case, solver=dataclasses.replace(case.solver, **solver),
                                   output=dataclasses.replace(o, plot=False, vtk_every=o.vtk_every if args.vtk else 0))
        walls = {True: [], False: []}
        work = set()
        for _ in range(args.rounds):
            for batched in (False, True):
                wall, w = one(case, batched)
                walls[batched].append(wall)
                work.add(w)
        if len(work) != 1:
            raise SystemExit(f"{name}: the work differs between the two ways: {work}")
        single, batched = statistics.median(walls[False]), statistics.median(walls[True])
        label = Path(name).stem + "".join(f", {k} = {v:g}" for k, v in solver.items())
        print(f"| {label} | {work.pop()[0]:,} | {single:.3f} | {batched:.3f} | {batched / single:.2f}× |", flush=True)


if __name__ == "__main__":
    main()
