"""Throughput of a 16-point sweep of short runs on the local Dask cluster against the same
runs one after another in this process, and the engine's per-task overhead.

    OMP_NUM_THREADS=1 python bench/bench_sweep.py [--points 16] [--t-end 0.4] [--workers N]

The points are free_plate with E from 150 to 230 GPa over --t-end seconds (no VTK, no
figures). Serial: ancf.study.run_case in a loop (what a worker does per task). Cluster: the
engine, started once (its start-up is reported apart); overhead per task: the cluster's wall
time beyond the runs' own time divided among the workers, and the round trip of an empty task.
"""
import argparse
import os
import tempfile
import time
from pathlib import Path

from ancf.case import read_case_data
from ancf.study import Engine, run_case, variant


def _noop(x):
    return x


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--points", type=int, default=16)
    p.add_argument("--t-end", type=float, default=0.4)
    p.add_argument("--workers", type=int, default=os.cpu_count())
    args = p.parse_args()
    data, source, title = read_case_data("free_plate")
    fixed = {"solver.t_end": args.t_end, "output.vtk_every": 0, "output.plot": False}
    cases = [variant(data, {"material.E": 150e9 + 80e9 * i / max(args.points - 1, 1), **fixed}, source)
             for i in range(args.points)]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        run_case(cases[0], tmp / "warm")                     # imports and first calls, as a worker's
        t0 = time.perf_counter()
        serial = [run_case(c, tmp / f"serial{i}") for i, c in enumerate(cases)]
        t_serial = time.perf_counter() - t0
        t0 = time.perf_counter()
        with Engine(workers=args.workers) as engine:
            t_start = time.perf_counter() - t0
            engine.client.gather(engine.client.map(run_case, cases[:args.workers],
                                                   [str(tmp / f"warm{i}") for i in range(args.workers)],
                                                   pure=False))
            t0 = time.perf_counter()
            results = engine.run([(c, tmp / f"dask{i}") for i, c in enumerate(cases)])
            t_cluster = time.perf_counter() - t0
            t0 = time.perf_counter()
            for _ in range(200):
                engine.client.submit(_noop, 1, pure=False).result()
            t_roundtrip = (time.perf_counter() - t0) / 200
            t0 = time.perf_counter()
            engine.client.gather(engine.client.map(_noop, range(1000), pure=False))
            t_batch = (time.perf_counter() - t0) / 1000
    assert all(r["status"] == "ok" for r in serial + results)
    own = sum(r["wall_time_s"] for r in results)
    overhead = (t_cluster * args.workers - own) / len(cases)
    print(f"{len(cases)} runs of free_plate over {args.t_end:g} s ({serial[0]['metrics']['steps']:.0f} steps), "
          f"{args.workers} workers, cluster start-up {t_start:.2f} s")
    print("| | wall s | runs/s | speed-up |")
    print("|---|---|---|---|")
    print(f"| serial (one process) | {t_serial:.2f} | {len(cases) / t_serial:.2f} | 1.00x |")
    print(f"| local cluster, {args.workers} workers | {t_cluster:.2f} | {len(cases) / t_cluster:.2f} | "
          f"{t_serial / t_cluster:.2f}x |")
    print(f"\nmean run time: serial {t_serial / len(cases):.3f} s, in a worker {own / len(cases):.3f} s; "
          f"overhead per task in the sweep {1e3 * overhead:.1f} ms; empty task: round trip "
          f"{1e3 * t_roundtrip:.2f} ms, in a batch of 1000 {1e3 * t_batch:.2f} ms")


if __name__ == "__main__":
    main()
