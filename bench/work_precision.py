"""Work against precision for the paper's loaded plate: fixed steps against error control.

    python bench/work_precision.py                       # dt = 4, 2, 1, 0.5 ms and three tol_time
    python bench/work_precision.py --t-end 0.5 --tols 1e-5,1e-6
    python bench/work_precision.py --repeat 5            # each run 5 times, interleaved, fastest kept

The error is the largest distance of the tip's history (output point 1, the middle of the
free edge) from that of a dt = 0.25 ms run, both interpolated on the reference's times; the
cost is the run's wall time (summary.json, no VTK, no figures), its step count and its
Newton iterations (the work, which does not vary between runs as the wall time does).
"""
import argparse
import csv
import dataclasses
import tempfile
from pathlib import Path

import numpy as np

from ancf.case import load_case
from ancf.commands import run


def tip_history(case, dt, tol_time=0.0, t_end=2.0):
    solver = dataclasses.replace(case.solver, dt=dt, t_end=t_end, tol_time=tol_time,
                                 dt_max=t_end / 20 if tol_time else 0.0)
    case = dataclasses.replace(case, solver=solver,
                               output=dataclasses.replace(case.output, vtk_every=0, plot=False))
    with tempfile.TemporaryDirectory() as out:
        summary = run(case, out, progress=False)
        with open(Path(out) / "points.csv", newline="") as fh:
            rows = np.array(list(csv.reader(fh))[1:], dtype=float)
    return rows[:, 0], rows[:, 1:4], summary


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="loaded_plate")
    ap.add_argument("--t-end", type=float, default=2.0)
    ap.add_argument("--dts", default="4e-3,2e-3,1e-3,5e-4")
    ap.add_argument("--tols", default="1e-5,3e-6,1e-6")
    ap.add_argument("--reference-dt", type=float, default=2.5e-4)
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs of each setting, one round of all settings after another; the fastest kept")
    args = ap.parse_args()
    case = load_case(args.case)
    t_ref, x_ref, s_ref = tip_history(case, args.reference_dt, t_end=args.t_end)
    print(f"reference: dt = {args.reference_dt:g} s, {s_ref['steps']} steps, {s_ref['wall_time_s']:.2f} s\n")
    swing = np.ptp(x_ref[:, 2])
    runs = [(f"dt = {float(dt) * 1e3:g} ms", float(dt), 0.0) for dt in args.dts.split(",")]
    runs += [(f"tol_time = {float(tol):g}", float(args.dts.split(",")[0]),
              float(tol)) for tol in args.tols.split(",")]
    walls, last = {name: [] for name, _, _ in runs}, {}
    for _ in range(max(1, args.repeat)):      # rounds of all settings: the VM's drift hits all alike
        for name, dt, tol in runs:
            last[name] = tip_history(case, dt, tol, args.t_end)
            walls[name].append(last[name][2]["wall_time_s"])
    print(f"| run | steps | rejected | Newton iterations | wall (s), fastest of {max(1, args.repeat)} "
          "| tip error (m) | error / tip swing |")
    print("|---|---|---|---|---|---|---|")
    for name, (t, x, s) in last.items():     # (a setting's history is the same in every run)
        on_ref = np.column_stack([np.interp(t_ref, t, x[:, c]) for c in range(3)])
        error = float(np.linalg.norm(on_ref - x_ref, axis=1).max())
        rejected = s.get("error_control", {}).get("rejected_steps", "")
        wall = min(walls[name])
        print(f"| {name} | {s['steps']} | {rejected} | {s['timing']['newton_iterations']} | {wall:.2f} | "
              f"{error:.2e} | {error / swing:.2%} |", flush=True)


if __name__ == "__main__":
    main()
