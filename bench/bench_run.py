"""The bundled loaded plate through `ancf run`, each run a fresh process, as a user runs it.

    python bench/bench_run.py                 # 10 interleaved rounds of each variant (3 min)
    python bench/bench_run.py --rounds 20
    python bench/bench_run.py --busy 2 --rounds 3   # beside two busy loops: the figure process (5 min)
    python bench/bench_run.py --api --rounds 16     # through the Python API, ancf.run(case) (3 min)
    python bench/bench_run.py --rounds 40 --only defaults --only "plot = false"   # some variants only

Variants: the defaults (figures and VTK frames every 10 steps), figures off, figures and
frames off; figures off with the VTK writer forked from the run itself (as before
2026-12-21: `ancf.workers.WriterProcess` replaced by one that is never there), and with a
message to the writer for each frame (ancf.output.FRAMES_A_MESSAGE = 1, as before); and the
defaults with the VTK writer forked before the command's imports, beside the figure process
(as before 2026-12-24: it then imported NumPy, SciPy and the model's modules itself), with
the interpreter's own exit (sys.exit, as before 2026-12-24: its teardown of every module),
with the figure process's import at nice 19 only (as before 2026-12-25: not in the idle
scheduling class as well), with a batch's frames sent by the rule for single frames (as
before 2026-12-25: partly with the next batch's), and with the run's end as before 2026-12-25's
afternoon (the last batches as long as the others, the VTK writer's exit waited for).

With --busy N, N busy loops run beside (other programs on the cores), and the variants are
the defaults and the figure process as before 2026-12-24's evening: all of it at nice 19
(its drawing too), and waited for however long its import takes.

With --api each run calls ancf.run(case) in a fresh Python, where NumPy's BLAS has a thread
a core (`ancf run` sets one before NumPy loads). The variants are the defaults, and with the
figures' import at nice 19 only; figures off; figures off with BLAS limited to one thread
only around the steps (as before 2026-12-25: the initial accelerations and the forks on
two threads); and figures off with one BLAS thread from the environment
(OPENBLAS_NUM_THREADS=1, as `ancf run`).

Otherwise each run calls ancf.cli.console, as the `ancf` command does. Each run's
`wall_time_s` (its summary: the steps, rows and frames, not the imports before nor the
figures after) and the process's whole wall time; medians and minima over the rounds, and
the simulated 2 s over the median (faster than real time).
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ancf.case import load_case

LATE = ("import ancf.workers as w\n"
        "class Gone(w.WriterProcess):\n"
        "    def __init__(self):\n"
        "        self._conn = self._process = None\n"
        "w.WriterProcess = Gone\n")


ONE = "import ancf.output\nancf.output.FRAMES_A_MESSAGE = 1\n"

TEARDOWN = "import sys\nimport ancf.cli\nancf.cli.console = lambda argv: sys.exit(ancf.cli.main(argv))\n"

EARLY = ("import ancf.workers as w\n"
         "_figures, _writer = w.FigureProcess(), w.WriterProcess()\n"
         "w.FigureProcess, w.WriterProcess = (lambda: _figures), (lambda: _writer)\n")


def after_imports(code):
    """A prelude that runs `code` once `ancf run` has made its imports (when it forks its VTK
    writer): importing ancf.output or ancf.commands in the prelude itself would load NumPy
    before the command says one BLAS thread, and fork the figure process from a large one."""
    body = "".join(f"        {line}\n" for line in code.splitlines())
    return ("import ancf.workers as _w\n"
            "class _Writer(_w.WriterProcess):\n"
            "    def __init__(self):\n"
            "        super().__init__()\n"
            f"{body}"
            "_w.WriterProcess = _Writer\n")


# a batch's frames sent by the rule for single frames, as before 2026-12-25 (partly with the next batch's)
SINGLE_RULE = after_imports("import ancf.output as o\n"
                            "def frames(self, states):\n"
                            "    for t, u, v in states:\n"
                            "        self.vtk.write(t, self.model.full(u), v, u)\n"
                            "o.Recorder.frames = frames\n")

# the figure process's import at nice 19 only, as before 2026-12-25 (not in the idle class)
NICE_ONLY = "import os\ndel os.SCHED_IDLE\n"

NICE = (NICE_ONLY + "import multiprocessing\n"
        "import ancf.workers as w\n"
        "w.FIGURE_IMPORT_WAIT_S = None\n"
        "_in_child = w.in_child\n"
        "def in_child(end):\n"
        "    _in_child(end)\n"
        "    if multiprocessing.current_process().name == 'ancf-figures':\n"
        "        os.nice(19)\n"
        "w.in_child = in_child\n")


# the run's end as before 2026-12-25's afternoon: the last batches as long as the others, and
# the VTK writer's exit waited for after its last answer (bench_end.py takes back each alone)
FULL_LAST = after_imports("import ancf.commands as c\nc.Batches.SHORTER_LAST = False\n")
JOIN_WRITER = after_imports("import ancf.output as o\n"
                            "_close = o.VTKSeries.close\n"
                            "def close(self, _close=_close):\n"
                            "    process = self._process\n"
                            "    _close(self)\n"
                            "    if process is not None:\n"
                            "        process.join()\n"
                            "o.VTKSeries.close = close\n")
END_AS_BEFORE = FULL_LAST + JOIN_WRITER

# simulate as before 2026-12-25: BLAS on one thread only around the steps' loop
# (simulate's limit, ancf.solvers.on_one_blas_thread, taken off; one put around the loop)
AROUND_THE_STEPS = ("import contextlib\n"
                    "import ancf.commands as c\n"
                    "import ancf.solvers as s\n"
                    "_limit, _signals = s.single_thread_blas, c.step_signals\n"
                    "@contextlib.contextmanager\n"
                    "def step_signals():\n"
                    "    with _limit(), _signals() as stop:\n"
                    "        yield stop\n"
                    "s.single_thread_blas, c.step_signals = contextlib.nullcontext, step_signals\n")


def api_variants(folder):
    text = Path(load_case("loaded_plate").source).read_text()
    defaults, no_plot = folder / "defaults.toml", folder / "no_plot.toml"
    defaults.write_text(text)
    no_plot.write_text(text.replace("[output]\n", "[output]\nplot = false\n"))
    one = "import os\nos.environ['OPENBLAS_NUM_THREADS'] = os.environ['MKL_NUM_THREADS'] = '1'\n"
    return {"Python API, defaults": (defaults, API),
            "Python API, defaults, the figures' import at nice 19 only (as before)": (defaults, NICE_ONLY + API),
            "Python API, plot = false": (no_plot, API),
            "Python API, plot = false, BLAS on one thread only around the steps (as before)":
                (no_plot, AROUND_THE_STEPS + API),
            "Python API, plot = false, OPENBLAS_NUM_THREADS=1 (as `ancf run`)": (no_plot, one + API)}


def busy_variants(folder):
    path = folder / "defaults.toml"
    path.write_text(Path(load_case("loaded_plate").source).read_text())
    return {"defaults": (path, ""), "defaults, the figure process at nice 19 throughout, waited for": (path, NICE)}


def variants(folder):
    text = Path(load_case("loaded_plate").source).read_text()
    cases = {}
    for name, extra in (("defaults", ""), ("plot = false", "plot = false\n"),
                        ("plot = false, vtk_every = 0", "plot = false\nvtk_every = 0\n")):
        path = folder / f"{len(cases)}.toml"
        path.write_text(text.replace("[output]\n", "[output]\n" + extra))
        cases[name] = (path, "")
    cases["plot = false, writer forked from the run"] = (cases["plot = false"][0], LATE)
    cases["plot = false, a message a frame"] = (cases["plot = false"][0], ONE)
    cases["defaults, writer forked before the imports"] = (cases["defaults"][0], EARLY)
    cases["defaults, the interpreter's teardown at exit"] = (cases["defaults"][0], TEARDOWN)
    cases["defaults, the figures' import at nice 19 only"] = (cases["defaults"][0], NICE_ONLY)
    cases["defaults, a batch's frames by the single-frame rule"] = (cases["defaults"][0], SINGLE_RULE)
    cases["defaults, the last batches as long as the others, the writer's exit waited for"] = (
        cases["defaults"][0], END_AS_BEFORE)
    return cases


API = "import ancf\nancf.run(ancf.load_case(__PATH__), __OUT__, progress=False)\n"     # (a prelude's last line)


def run_once(path, prelude, out, stderr=None):
    """(the run's wall_time_s, the whole process's wall time) of one run in a fresh process;
    `stderr`: a list that gets the lines the process wrote there."""
    if prelude.endswith(API):
        code = prelude.replace("__PATH__", repr(str(path))).replace("__OUT__", repr(str(out)))
    else:
        code = prelude + f"from ancf.cli import console\nconsole(['run', {str(path)!r}, '--quiet', '--out', {str(out)!r}])\n"
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", code], check=True, stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL if stderr is None else subprocess.PIPE, text=True)
    whole = time.perf_counter() - t0
    if stderr is not None:
        stderr.extend(done.stderr.splitlines())
    return json.loads((out / "summary.json").read_text())["wall_time_s"], whole


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=10)
    which = ap.add_mutually_exclusive_group()
    which.add_argument("--busy", type=int, default=0, help="busy loops beside the runs")
    which.add_argument("--api", action="store_true", help="through the Python API, ancf.run(case)")
    ap.add_argument("--only", action="append", default=[], help="a variant to run (repeated: several; all by default)")
    args = ap.parse_args()
    loops = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(args.busy)]
    try:
        with tempfile.TemporaryDirectory() as tmp:
            folder = Path(tmp)
            cases = (busy_variants(folder) if args.busy else api_variants(folder) if args.api
                     else variants(folder))
            if args.only:
                wanted = args.only
                unknown = [name for name in wanted if name not in cases]
                if unknown:
                    ap.error(f"--only: no variant {unknown[0]!r}; the variants: {', '.join(map(repr, cases))}")
                cases = {name: cases[name] for name in wanted}
            times = {name: [] for name in cases}
            for _ in range(args.rounds):
                for name, (path, prelude) in cases.items():
                    times[name].append(run_once(path, prelude, folder / "out"))
    finally:
        for loop in loops:
            loop.kill()
    beside = f", {args.busy} busy loops beside" if args.busy else ""
    print(f"{args.rounds} rounds, interleaved{beside}; wall_time_s of the summary and the whole process (s)\n")
    print("| variant | wall_time_s median | min | × real time (median) | whole process median |")
    print("|---|---|---|---|---|")
    for name, runs in times.items():
        walls = [w for w, _ in runs]
        med = statistics.median(walls)
        print(f"| {name} | {med:.3f} | {min(walls):.3f} | {2.0 / med:.1f}× | "
              f"{statistics.median([p for _, p in runs]):.2f} |")


if __name__ == "__main__":
    main()
