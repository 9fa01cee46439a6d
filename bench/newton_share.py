"""What stopping Newton at a share of each step's truncation error costs in accuracy and saves
in work: each case run with Newton to tol = 1e-8 at every step and with the default (no tol
given: ancf.case.Solver.truncation_share), against a run at dt/4.

    python bench/newton_share.py                       # the loaded plate at 2 and 1 ms, the two strips
    python bench/newton_share.py --runs loaded_plate:2e-3

The error is the largest distance of the tip's history (output point 1) from the dt/4 run's,
interpolated on its times; "moved" is the largest distance between the two histories.
"""
import argparse
import dataclasses
from pathlib import Path

import numpy as np
from work_precision import tip_history

from ancf.case import DEFAULT_TOL, load_case

BENCH = Path(__file__).parent / "cases"
RUNS = (f"loaded_plate:2e-3,loaded_plate:1e-3,{BENCH / 'strip_6x1.toml'}:1e-3,"
        f"{BENCH / 'strip_12x1_mass.toml'}:1e-3")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default=RUNS, help="comma-separated CASE:DT")
    args = ap.parse_args()
    print("| run | iterations | factorisations | error vs dt/4 (m): tol = 1e-8 → share | tip history moved (m) "
          "| moved / error |")
    print("|---|---|---|---|---|---|")
    references = {}
    for run in args.runs.split(","):
        name, dt = run.rsplit(":", 1)
        dt = float(dt)
        case = load_case(name)
        t_end = case.solver.t_end
        key = (name, dt / 4)
        if key not in references:
            references[key] = tip_history(case, dt / 4, t_end=t_end)[:2]
        t_ref, x_ref = references[key]
        out = {}
        for label, tol in (("exact", DEFAULT_TOL), ("share", None)):
            c = dataclasses.replace(case, solver=dataclasses.replace(case.solver, tol=tol))
            t, x, s = tip_history(c, dt, t_end=t_end)
            on_ref = np.column_stack([np.interp(t_ref, t, x[:, k]) for k in range(3)])
            out[label] = x, float(np.linalg.norm(on_ref - x_ref, axis=1).max()), s["timing"]
        (xe, ee, te), (xs, es, ts) = out["exact"], out["share"]
        moved = float(np.linalg.norm(xs - xe, axis=1).max())
        print(f"| {Path(name).stem}, dt = {dt * 1e3:g} ms, {t_end:g} s | {te['newton_iterations']:,} → "
              f"{ts['newton_iterations']:,} | {te['factorizations']:,} → {ts['factorizations']:,} | "
              f"{ee:.3e} → {es:.3e} | {moved:.2e} | {moved / ee:.1%} |", flush=True)


if __name__ == "__main__":
    main()
