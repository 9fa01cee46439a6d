"""The loaded plate's two figures (displacements.png, trajectory.png), drawn from its run's
rows as `ancf run` draws them, against the same with savefig's dry run (as before
2026-12-24: the layout engine that tight_layout leaves kept); interleaved rounds, medians.

    python bench/bench_figures.py               # 8 rounds (1 min: the run, then the figures)
    python bench/bench_figures.py --rounds 16

The PNGs of the two ways are compared byte for byte.
"""
import argparse
import statistics
import tempfile
import time
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ancf import output  # noqa: E402
from ancf.case import load_case  # noqa: E402
from ancf.commands import run  # noqa: E402


def with_dry_run(fig, path, dpi):
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def figures(out, rows, title):
    """{name: a function that draws that figure into out}."""
    t, points, d, pos = rows
    return {"displacements": lambda: output.displacement_figure(out, title, points, t, d),
            "trajectory": lambda: output.trajectory_figure(out, title, points, pos)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=8)
    args = ap.parse_args()
    case = load_case("loaded_plate")
    with tempfile.TemporaryDirectory() as tmp:
        runs = Path(tmp) / "run"
        run(case, runs, progress=False)
        table = np.loadtxt(runs / "points.csv", delimiter=",", skiprows=1)
        t, pos = table[:, 0], table[:, 1:].reshape(len(table), -1, 3)
        points = [tuple(p) for p in case.output.points]
        rows = (t, points, pos - pos[0], pos)
        ways = {"dry run dropped (now)": output.save_figure, "with savefig's dry run (before)": with_dry_run}
        names = list(figures(tmp, rows, ""))
        times = {(way, name): [] for way in ways for name in names}
        pngs = {}
        for _ in range(args.rounds + 1):           # the first round warms the caches, not counted
            for way, save in ways.items():
                out = Path(tmp) / way.split()[0]
                out.mkdir(exist_ok=True)
                output.save_figure = save
                for name, draw in figures(out, rows, case.title or "").items():
                    t0 = time.perf_counter()
                    path = draw()
                    times[(way, name)].append(time.perf_counter() - t0)
                    pngs.setdefault(name, set()).add(Path(path).read_bytes())
        output.save_figure = ways["dry run dropped (now)"]
    print(f"{args.rounds} rounds, interleaved, after one to warm up; seconds a figure\n")
    print("| figure | dry run dropped (now): median | min | with savefig's dry run (before): median | min |")
    print("|---|---|---|---|---|")
    for name in names:
        cells = []
        for way in ways:
            ts = times[(way, name)][1:]
            cells += [f"{statistics.median(ts):.3f}", f"{min(ts):.3f}"]
        print(f"| {name}.png | " + " | ".join(cells) + " |")
    print("\nthe same PNG both ways, byte for byte:", all(len(v) == 1 for v in pngs.values()))


if __name__ == "__main__":
    main()
