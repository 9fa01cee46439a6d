"""What the end of the loaded plate's run waits for: its last VTK frames and its writer.

    python bench/bench_end.py                 # 14 interleaved rounds of 4 variants (1 min)
    python bench/bench_end.py --rounds 30
    python bench/bench_end.py --plot          # at defaults: the figures drawn after the run

Each run is `ancf run` of the bundled loaded plate with plot = false in a fresh process, with
`VTKSeries.close` timed (from the last batch's end: the frames still to write, the writer's
last answer, and the writer's exit where it is waited for). Variants: as now; the last
batches as long as the others (`Batches.SHORTER_LAST = False`, as before 2026-12-25's
afternoon); the writer's exit waited for (as before); both as before. Medians and minima of
the wait, of the run's wall_time_s and of the whole process (which still reaps the writer at
its exit: with --plot, while the figures are drawn).
"""
import argparse
import statistics
import tempfile
from pathlib import Path

from bench_run import FULL_LAST, JOIN_WRITER, after_imports, run_once

from ancf.case import load_case

TIMED_CLOSE = after_imports("import sys, time\n"
                            "import ancf.output as o\n"
                            "_close = o.VTKSeries.close\n"
                            "def close(self, _close=_close):\n"
                            "    t0 = time.perf_counter()\n"
                            "    _close(self)\n"
                            "    sys.stderr.write(f'CLOSE {time.perf_counter() - t0}\\n')\n"
                            "o.VTKSeries.close = close\n")
VARIANTS = {"as now": "", "the last batches as long as the others": FULL_LAST,
            "the writer's exit waited for": JOIN_WRITER, "both as before": FULL_LAST + JOIN_WRITER}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=14)
    ap.add_argument("--plot", action="store_true", help="the case's figures too (its defaults)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        case = folder / "loaded_plate.toml"
        text = Path(load_case("loaded_plate").source).read_text()
        case.write_text(text if args.plot else text.replace("[output]\n", "[output]\nplot = false\n"))
        results = {name: [] for name in VARIANTS}
        for _ in range(args.rounds):
            for name, prelude in VARIANTS.items():
                lines = []      # (the close timed last, so that it times the whole of each variant's)
                wall, whole = run_once(case, prelude + TIMED_CLOSE, folder / "out", stderr=lines)
                wait = [float(line.split()[1]) for line in lines if line.startswith("CLOSE")]
                results[name].append((wait[0], wall, whole))
    print(f"{args.rounds} rounds, interleaved; the loaded plate, {'defaults' if args.plot else 'plot = false'}\n")
    print("| variant | the end's wait (ms), median | min | wall_time_s median | min | whole process (s), median |")
    print("|---|---|---|---|---|---|")
    for name, runs in results.items():
        waits, walls, wholes = [1e3 * r[0] for r in runs], [r[1] for r in runs], [r[2] for r in runs]
        print(f"| {name} | {statistics.median(waits):.1f} | {min(waits):.1f} | {statistics.median(walls):.3f} | "
              f"{min(walls):.3f} | {statistics.median(wholes):.3f} |")


if __name__ == "__main__":
    main()
