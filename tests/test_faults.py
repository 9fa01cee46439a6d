"""Faults around real runs, through the command line: signals, shared and unusable output
folders, a full disk, warnings, many output points, generate without SymPy."""
import csv
import dataclasses
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import tomllib

import ancf.output
import ancf.workers
from ancf.case import load_case, parse_case
from ancf.cli import main
from ancf.commands import run

FREE = Path(load_case("free_plate").source).read_text()


def case_file(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def long_run(tmp_path):
    """A 100 s run (50 000 steps) in a subprocess, returned once it has written 30 rows."""
    path = case_file(tmp_path, "long.toml", FREE.replace("t_end = 1.0", "t_end = 100.0"))
    out = tmp_path / "o"
    env = dict(os.environ, OMP_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, "-m", "ancf.cli", "run", str(path), "--out", str(out),
                             "--quiet"],
                            stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 60
    while not ((out / "points.csv").is_file() and len((out / "points.csv").read_text().splitlines()) > 30):
        assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read() if proc.poll() else "slow"
        time.sleep(0.1)
    return proc, path, out


def rows(path):
    return list(csv.reader(Path(path).read_text().splitlines()))


def assert_stopped_cleanly(proc, out, signum):
    err = proc.communicate(timeout=60)[1]
    assert proc.returncode == 128 + signum and "Traceback" not in err
    name = signal.Signals(signum).name
    assert err.strip().splitlines() == [err.strip()] and f"interrupted by {name} at t = " in err
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "interrupted" and s["signal"] == name and 0 < s["t"] < 100
    points, energies = rows(out / "points.csv"), rows(out / "energies.csv")
    # complete to the last step: a row per step from t = 0, every row whole, the last at the summary's t
    assert len(points) == len(energies) == s["steps"] + 2
    assert all(len(r) == 4 for r in points[1:]) and all(len(r) == 6 for r in energies[1:])
    assert abs(float(points[-1][0]) - s["t"]) < 1e-9 and float(energies[-1][0]) == float(points[-1][0])
    assert [float(v) for v in points[-1][1:]] == pytest.approx(s["points"][0]["position"], abs=1e-11)
    assert (out / "displacements.png").stat().st_size > 10_000 and (out / "trajectory.png").is_file()
    assert not [p for p in os.listdir(out) if p.endswith(".tmp")]


def test_sigint_ends_a_run_at_a_step_boundary(tmp_path):
    proc, _, out = long_run(tmp_path)
    proc.send_signal(signal.SIGINT)
    assert_stopped_cleanly(proc, out, signal.SIGINT)


def test_sigterm_and_a_second_run_into_the_same_folder(tmp_path, capsys):
    proc, path, out = long_run(tmp_path)
    # the folder is in use: a second run is refused before it does anything
    before = (out / "points.csv").read_text()
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err == f"ancf run: output folder {out} is in use by another ancf run (pid {proc.pid}); " \
                  "wait for it to finish or choose another --out\n"
    assert (out / "points.csv").read_text().startswith(before)
    proc.send_signal(signal.SIGTERM)
    assert_stopped_cleanly(proc, out, signal.SIGTERM)
    # the lock went with the process
    short = case_file(tmp_path, "short.toml", FREE.replace("t_end = 1.0", "t_end = 0.01"))
    assert main(["run", str(short), "--out", str(out), "--quiet"]) == 0
    assert json.loads((out / "summary.json").read_text())["status"] == "ok"


def test_interrupt_outside_the_steps_still_leaves_a_summary(tmp_path, monkeypatch):
    import ancf.commands

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(ancf.commands, "solve_static", interrupted)
    assert main(["static", "free_plate", "--out", str(tmp_path / "s"), "--quiet"]) == 130
    s = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert s["status"] == "interrupted" and s["signal"] == "SIGINT" and s["command"] == "static"


def test_unusable_output_folders_are_refused_before_any_work(tmp_path, capsys, monkeypatch):
    import ancf.system
    monkeypatch.setattr(ancf.system, "system_of", lambda case: pytest.fail("solved before checking --out"))
    afile = tmp_path / "afile"
    afile.write_text("x")
    for out, message in ((afile, f"output folder {afile} is a file, not a folder"),
                         (afile / "sub", f"output folder {afile / 'sub'} is under {afile}, which is a file"),
                         ("/proc/ancf-test", "cannot create the output folder /proc/ancf-test: ")):
        assert main(["static", "free_plate", "--out", str(out), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"ancf static: {message}") and err.count("\n") == 1, err
    assert afile.read_text() == "x"


def test_an_immutable_output_folder(tmp_path, capsys):
    out = tmp_path / "frozen"
    out.mkdir()
    if shutil.which("chattr") is None or subprocess.run(["chattr", "+i", str(out)],
                                                        capture_output=True).returncode:
        pytest.skip("chattr +i is not available here (needs root on a file system with attributes)")
    try:
        assert main(["static", "free_plate", "--out", str(out), "--quiet"]) == 2
        assert capsys.readouterr().err.startswith(f"ancf static: cannot write in the output folder {out}: ")
    finally:
        subprocess.run(["chattr", "-i", str(out)], check=True)


def test_a_full_disk_is_reported_with_the_path_and_a_summary(tmp_path):
    out = tmp_path / "o"

    def small_files():   # every file this process writes stops at 20 kB: a full disk, for it
        resource.setrlimit(resource.RLIMIT_FSIZE, (20_000, 20_000))
    done = subprocess.run([sys.executable, "-m", "ancf.cli", "run", "free_plate", "--out", str(out),
                           "--quiet"],
                          preexec_fn=small_files, capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert done.stderr.startswith(f"ancf run: writing the results in {out} failed at t = ")
    assert done.stderr.strip().endswith("File too large") and done.stderr.count("\n") == 1
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "failed" and "File too large" in s["error"] and s["t"] < 1.0


def test_warnings_are_said_once_in_words_and_kept_in_the_summary(tmp_path, capsys):
    path = case_file(tmp_path, "cjk.toml", FREE.replace('title = "Free clamped plate"', 'title = "薄板の試験"')
                     .replace("t_end = 1.0", "t_end = 0.004"))
    assert main(["run", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 0
    err = capsys.readouterr().err
    assert err == "ancf run: warning: the title has characters the plot's font lacks; they show as empty " \
                  "boxes in the figures (UserWarning, 20 times)\n"
    (w,) = json.loads((tmp_path / "o" / "summary.json").read_text())["warnings"]
    assert w["category"] == "UserWarning" and "missing from font" in w["message"] and w["count"] == 20


def test_a_singular_static_problem_warns_in_words(tmp_path, capsys):
    # a weight on a spherical joint has no static stiffness about it: LAPACK warns, Newton fails
    text = Path(load_case("loaded_plate").source).read_text().replace('joint = "fixed"', 'joint = "spherical"')
    path = case_file(tmp_path, "sph.toml", text + "\n").resolve()
    assert main(["static", str(path), "--out", str(tmp_path / "s"), "--quiet"]) == 1
    warning, error = capsys.readouterr().err.splitlines()
    assert warning.startswith("ancf static: warning: a linear solve met a singular or ill-conditioned matrix")
    assert "(LinAlgWarning, " in warning and "Newton did not converge" in error
    s = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert s["status"] == "failed" and s["warnings"][0]["category"] == "LinAlgWarning"


def test_many_output_points_plot_quickly_and_say_what_is_drawn(tmp_path):
    points = ", ".join(f"[{0.4 * i / 99:.6f}, {0.2 * j / 19:.6f}]" for i in range(100) for j in range(20))
    text = FREE.replace("t_end = 1.0", "t_end = 0.004").replace("points = [[0.4, 0.1]]",
                                                                f"points = [{points}]")
    t0 = time.perf_counter()
    assert main(["run", str(case_file(tmp_path, "many.toml", text)), "--out", str(tmp_path / "o"),
                 "--quiet"]) == 0
    assert time.perf_counter() - t0 < 20
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert len(s["points"]) == 2000 and s["plot"] == {"points": 2000, "points_drawn": 10, "samples": 3,
                                                       "samples_drawn": 3}
    assert len(rows(tmp_path / "o" / "points.csv")[0]) == 1 + 3 * 2000


def test_generate_without_the_derivation_extras(capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "sympy", None)    # `import sympy` now fails, as without it
    monkeypatch.setitem(sys.modules, "jinja2", None)
    assert main(["generate", "--check"]) == 2
    assert "pip install 'ancf[derive]'" in capsys.readouterr().err


def test_summary_is_replaced_whole(tmp_path):
    from ancf.output import write_summary
    path = write_summary(tmp_path, {"status": "ok"})
    write_summary(tmp_path, {"status": "failed"})
    assert json.loads(path.read_text()) == {"status": "failed"}
    assert sorted(os.listdir(tmp_path)) == ["summary.json"]
    assert path.stat().st_mode & 0o777 == 0o666 & ~_umask()


def _umask():
    old = os.umask(0)
    os.umask(old)
    return old


# ----------------------------------------------------------------------------- the figures

SHORT = FREE.replace("t_end = 1.0", "t_end = 0.02")
REAL = {name: getattr(ancf.output, name) for name in ("displacement_figure", "trajectory_figure")}


def displacements_where(out, *args):
    """The figure, noting the drawing process's id (module level: it goes through the pipe)."""
    (Path(out) / "drawn_by_displacements").write_text(str(os.getpid()))
    return REAL["displacement_figure"](out, *args)


def trajectory_where(out, *args):
    (Path(out) / "drawn_by_trajectory").write_text(str(os.getpid()))
    return REAL["trajectory_figure"](out, *args)


def note_where(monkeypatch):
    monkeypatch.setattr(ancf.output, "displacement_figure", displacements_where)
    monkeypatch.setattr(ancf.output, "trajectory_figure", trajectory_where)


def patient_figures(monkeypatch):
    """The figure process given a minute for its import (not FIGURE_IMPORT_WAIT_S): on a
    loaded machine, or with Matplotlib's font cache to build, it may take more than 1 s, and
    the figures would be drawn in line."""
    monkeypatch.setattr(ancf.workers, "FIGURE_IMPORT_WAIT_S", 60.0)


def drawn_by(out):
    return [int((out / f"drawn_by_{name}").read_text()) for name in ("displacements", "trajectory")]


def test_the_figures_are_drawn_by_processes_of_their_own_as_in_line(tmp_path, monkeypatch):
    # Matplotlib's import (1 s) runs in a process beside the steps, which then draws the two
    # figures side by side (one in a fork of itself); where there is no fork they are drawn
    # in line, the same to the byte.
    patient_figures(monkeypatch)
    note_where(monkeypatch)
    run(parse_case(tomllib.loads(SHORT)), tmp_path / "p", progress=False)
    monkeypatch.setattr(ancf.workers, "can_fork", lambda: False)
    run(parse_case(tomllib.loads(SHORT)), tmp_path / "l", progress=False)
    a, b = drawn_by(tmp_path / "p")
    assert os.getpid() not in (a, b) and a != b
    assert drawn_by(tmp_path / "l") == [os.getpid()] * 2
    for name in ("displacements.png", "trajectory.png"):
        assert (tmp_path / "p" / name).read_bytes() == (tmp_path / "l" / name).read_bytes(), name


def test_a_figure_that_cannot_be_written_is_reported_from_the_figure_process(tmp_path, monkeypatch):
    import matplotlib.figure

    def full(self, path, *args, **kw):
        raise OSError(28, "No space left on device", str(path))
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", full)
    s = run(parse_case(tomllib.loads(SHORT)), tmp_path / "o", progress=False)
    assert s["status"] == "ok" and s["plot_error"] == (f"the figures in {tmp_path / 'o'} could not be written: "
                                                       f"{tmp_path / 'o' / 'displacements.png'}: No space left on device")


def test_the_figures_are_drawn_in_line_when_their_process_is_gone(tmp_path, monkeypatch):
    real_init = ancf.workers.FigureProcess.__init__

    def killed(self, model=None):
        real_init(self, model)
        os.kill(self._process.pid, signal.SIGKILL)
        self._process.join()
    monkeypatch.setattr(ancf.workers.FigureProcess, "__init__", killed)
    note_where(monkeypatch)
    s = run(parse_case(tomllib.loads(SHORT)), tmp_path / "o", progress=False)
    assert s["status"] == "ok" and "plot_error" not in s
    assert drawn_by(tmp_path / "o") == [os.getpid()] * 2
    assert (tmp_path / "o" / "displacements.png").stat().st_size > 10_000


def where_and_how_nice():
    """(process, nice value, scheduling class) of the calling thread."""
    return os.getpid(), os.nice(0), os.sched_getscheduler(0) if hasattr(os, "sched_getscheduler") else None


def test_the_figures_are_drawn_in_line_when_their_process_has_not_imported_in_time(monkeypatch):
    # On cores that other programs keep busy the import at nice 19 hardly moves (the loaded
    # plate's command took 72 s beside two busy loops): FIGURE_IMPORT_WAIT_S after the figures
    # are wanted they are drawn in line, and the process, still importing, is ended at once.
    monkeypatch.setattr(ancf.workers, "_import_for_figures", lambda: time.sleep(60))
    monkeypatch.setattr(ancf.workers, "FIGURE_IMPORT_WAIT_S", 0.3)
    figures = ancf.workers.FigureProcess()
    process = figures._process
    t0 = time.perf_counter()
    assert figures.draw([(where_and_how_nice, ())] * 2) == [where_and_how_nice()] * 2
    assert time.perf_counter() - t0 < 10
    assert not process.is_alive() and figure_processes() == []


@pytest.mark.skipif(sys.platform != "linux", reason="a thread's own priority is Linux's")
def test_the_figure_process_imports_at_idle_priority_and_draws_at_the_commands(monkeypatch):
    # The import runs beside the steps and takes what they leave (nice 19, the idle class: the
    # VTK writer is woken on its core, not the steps'); the figures are drawn after the run,
    # which waits for them, so they keep the command's priority.
    import threading
    patient_figures(monkeypatch)
    seen = []
    importer = threading.Thread(target=lambda: (ancf.workers._import_for_figures(),
                                                seen.append((os.nice(0), os.sched_getscheduler(0)))))
    importer.start()
    importer.join()
    assert seen == [(min(19, os.nice(0) + 19), os.SCHED_IDLE)]
    figures = ancf.workers.FigureProcess()
    (a, *how_a), (b, *how_b) = figures.draw([(where_and_how_nice, ())] * 2)
    assert os.getpid() not in (a, b) and a != b
    assert how_a == how_b == list(where_and_how_nice()[1:])


def test_a_run_has_blas_on_one_thread_from_its_start_through_its_forks(tmp_path, monkeypatch):
    # With two BLAS threads, the initial accelerations' dense factorisation, and a change of
    # the thread count after a fork (OpenBLAS ends its workers at a fork and starts them at
    # the next), each left a worker spinning ~0.1 s on the other core beside the VTK writer:
    # the loaded plate through the Python API took 0.46 s, now 0.38 s (bench_run.py --api).
    # Checked here: BLAS has one thread when the initial state is computed and when each
    # process is forked (the child inherits it).
    threadpoolctl = pytest.importorskip("threadpoolctl")
    from ancf import dynamic
    for name in ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        monkeypatch.delenv(name, raising=False)

    def blas_threads():
        return max(i["num_threads"] for i in threadpoolctl.threadpool_info() if i["user_api"] == "blas")
    seen = []

    def noting(label, function):
        def noted(*args, **kwargs):
            seen.append((label, blas_threads()))
            return function(*args, **kwargs)
        return noted
    monkeypatch.setattr(dynamic.Integrator, "initial_state", noting("initial state", dynamic.Integrator.initial_state))
    monkeypatch.setattr(ancf.workers, "fork", noting("fork", ancf.workers.fork))
    case = load_case("loaded_plate")
    case = dataclasses.replace(case, solver=dataclasses.replace(case.solver, t_end=0.02),
                               output=dataclasses.replace(case.output, vtk_every=5))
    with threadpoolctl.threadpool_limits(limits=2, user_api="blas"):
        if blas_threads() < 2:
            pytest.skip("BLAS has one thread here")
        summary = run(case, tmp_path / "o", progress=False)
        assert blas_threads() == 2          # (given back after the run)
    assert summary["status"] == "ok" and len(list((tmp_path / "o" / "vtk").glob("plate_*.vtu"))) == 3
    assert sorted(seen) == [("fork", 1), ("fork", 1), ("initial state", 1)]     # figures, VTK writer


def figure_processes():
    return [p for p in ancf.workers.multiprocessing.active_children() if p.name == "ancf-figures"]


def test_ancf_run_forks_its_figure_process_first_and_draws_through_it(tmp_path, monkeypatch):
    # The command line forks the figure process before it reads the case (so before NumPy,
    # SciPy and the model), and the run draws through that one: no second process is made.
    real_init, made = ancf.workers.FigureProcess.__init__, []

    def noted(self, model=None):
        made.append(model)
        real_init(self, model)
    monkeypatch.setattr(ancf.workers.FigureProcess, "__init__", noted)
    patient_figures(monkeypatch)
    note_where(monkeypatch)
    assert main(["run", str(case_file(tmp_path, "short.toml", SHORT)), "--out", str(tmp_path / "o"),
                 "--quiet"]) == 0
    assert made == [None]
    a, b = drawn_by(tmp_path / "o")
    assert os.getpid() not in (a, b) and a != b
    assert figure_processes() == []


def test_a_run_without_figures_ends_the_figure_process_at_once(tmp_path, monkeypatch):
    # [output] plot = false: the process forked by the command line is ended when the run
    # starts (not left importing Matplotlib beside the steps), and nothing is drawn.
    ended = []
    real_close = ancf.workers.FigureProcess.close

    def close(self, wait=False):
        if self._process is not None:
            ended.append((tmp_path / "o" / "points.csv").exists())
        real_close(self, wait)
    monkeypatch.setattr(ancf.workers.FigureProcess, "close", close)
    text = SHORT.replace("[output]", "[output]\nplot = false")
    assert "plot = false" in text
    assert main(["run", str(case_file(tmp_path, "quiet.toml", text)), "--out", str(tmp_path / "o"),
                 "--quiet"]) == 0
    assert ended == [False]         # (before the first row)
    assert not (tmp_path / "o" / "displacements.png").exists()
    assert figure_processes() == []


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupt_while_the_figures_are_drawn_keeps_the_run(tmp_path, monkeypatch, signum):
    # The steps are over when the figures are drawn: Ctrl-C (or SIGTERM) then leaves the run's
    # own summary (status ok, with its results), says that the figures were not drawn, and
    # exits as interrupted. (It used to leave "interrupted before any result was computed".)
    def interrupted(self, jobs):
        err = KeyboardInterrupt()
        err.signum = signum
        raise err
    monkeypatch.setattr(ancf.workers.FigureProcess, "draw", interrupted)
    out = tmp_path / "o"
    assert main(["run", str(case_file(tmp_path, "short.toml", SHORT)), "--out", str(out), "--quiet"]) == 128 + signum
    s = json.loads((out / "summary.json").read_text())
    name = signal.Signals(signum).name
    assert s["status"] == "ok" and s["plot_error"] == f"the figures in {out} were not drawn: interrupted by {name}"
    assert s["t"] == pytest.approx(0.02) and len((out / "points.csv").read_text().splitlines()) == s["steps"] + 2
    assert not (out / "displacements.png").exists()

