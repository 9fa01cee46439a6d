"""The work behind `ancf run | static | modes`, for the command line and for Python."""
import contextlib
import math
import signal
import time
from pathlib import Path

import numpy as np

from ancf import resume, system
from ancf.dynamic import Integrator, StepControl
from ancf.guard import Interrupted, describe, signal_name, step_signals
from ancf.output import (
    FRAMES_A_MESSAGE,
    Recorder,
    VTKSeries,
    body_records,
    component_plot,
    point_records,
    write_summary,
)
from ancf.solvers import SimulationError, natural_modes, on_one_blas_thread, single_thread_blas, solve_static
from ancf.workers import FigureProcess


def _base_summary(case, command):
    return {"command": command, "case": case.source, "title": case.title}


@contextlib.contextmanager
def _summary_on_failure(case, command, out):
    """A command that fails still leaves DIR/summary.json, saying where and why."""
    try:
        yield
    except (SimulationError, OSError) as err:
        summary = _base_summary(case, command)
        summary.update(status="failed", error=str(err) if isinstance(err, SimulationError) else
                       f"writing the results failed: {describe(err)}")
        with contextlib.suppress(OSError):   # a full disk may not take the summary either
            write_summary(out, summary)
        raise


def static(case, out="out", progress=True):
    """Static equilibrium under the dead loads; writes DIR/summary.json."""
    with _summary_on_failure(case, "static", out):
        return _static(case, out, progress)


def _static(case, out, progress):
    model = system.system_of(case)
    s = case.solver
    t0 = time.perf_counter()
    log = print if progress else None
    with single_thread_blas():
        result = solve_static(model, s.load_steps, s.static_tol, s.max_iter, log=log)
    x = model.full(result.u)
    summary = _base_summary(case, "static")
    summary.update(status="ok", points=point_records(model, case.output.points, x),
                   bodies=body_records(model, result.u),
                   load_steps=result.load_steps, iterations=result.iterations,
                   wall_time_s=time.perf_counter() - t0,
                   strain_energy=model.energies(result.u, np.zeros(model.n))["strain"])
    if case.output.vtk_every:
        series = VTKSeries(out, model)
        series.write(1.0, x, q=result.u)
        series.close()
    write_summary(out, summary)
    return summary


def modes(case, out="out", progress=True):
    """Natural frequencies about the undeformed plate or the static equilibrium."""
    with _summary_on_failure(case, "modes", out):
        return _modes(case, out, progress)


def _modes(case, out, progress):
    model = system.system_of(case)
    t0 = time.perf_counter()
    u, lam = None, None
    if case.modes.about == "static":
        s = case.solver
        with single_thread_blas():
            equilibrium = solve_static(model, s.load_steps, s.static_tol, s.max_iter)
        u, lam = equilibrium.u, equilibrium.lam
    result = natural_modes(model, case.modes.count, u, lam)
    x = model.full(model.q0() if u is None else u)
    summary = _base_summary(case, "modes")
    summary.update(status="ok", points=point_records(model, case.output.points, x),
                   bodies=body_records(model, model.q0() if u is None else u), about=case.modes.about,
                   frequencies_hz=result.frequencies_hz.tolist(), wall_time_s=time.perf_counter() - t0)
    if case.output.vtk_every:
        series = VTKSeries(out, model)
        plate = model.plate
        for shape in result.shapes:
            mode = np.zeros(plate.mesh.n_dof)
            mode[plate.free] = shape[:plate.n]
            amp = 0.05 * plate.length / max(np.abs(series.P @ mode).max(), 1e-300)
            series.write(len(series.frames) + 1, x + amp * mode)   # "time" = mode number
        series.close()
    if progress:
        for i, f in enumerate(result.frequencies_hz, 1):
            print(f"mode {i}: {f:.6g} Hz")
    write_summary(out, summary)
    return summary


class Batches:
    """Steps in compiled batches (ancf.dynamic.Integrator.steps) with their rows and VTK frames
    (made after the batch from the states of its frames' rows), each batch lasting about
    BATCH_S of wall time, so that a signal or the progress bar waits no longer than that.
    Fixed steps, or error-controlled ones (`control`, an ancf.dynamic.StepControl, up to t_end).
    (Batches that ended at each frame cost the loaded plate's run 85 more of them.)"""

    # (the first batch is one step: a large model's step alone can take seconds)
    BATCH_S, BATCH_MAX, FIRST = 0.05, 256, 1
    SHORTER_LAST = True     # with frames, the last batches take half of what remains

    def __init__(self, integ, rec, every, vtk_every, control=None, t_end=0.0):
        self.integ, self.rec, self.every, self.vtk_every = integ, rec, every, vtk_every
        self.control = control.batch(integ, t_end) if control else None
        self.points = rec.point_map()
        self.rows = np.empty((self.BATCH_MAX, rec.row_width))
        # the rows' states, for the fields and the frames (made in Python, row by row)
        self.states = np.empty((self.BATCH_MAX, 2 * integ.model.n)) if rec.fields or vtk_every else None
        self.row_steps = np.empty(self.BATCH_MAX, dtype=np.int_)      # the rows' step numbers

    def run(self, state, n, end, h):
        """Steps n + 1 … (up to `end` at most) of h from state (step n): (the last converged state,
        steps done, the SimulationError of the step that failed or None, whether the last step
        done had its row written, the next h, the error of a step the controller must redo or
        None)."""
        tm, vtk, every = self.integ.timing, self.vtk_every, self.every
        count = min(self.BATCH_MAX, end - n, max(1, int(self.BATCH_S * tm.steps / tm.total)) if tm.total > 0
                    else self.FIRST)
        if vtk:     # at most one message of VTK frames a batch: the writer process writes them
            # while the next batch steps, and the run's end waits for a last batch's frames alone
            # (the loaded plate: 8 instead of 23; 0.195 -> 0.182 s, bench/README.md, twelfth session)
            count = min(count, vtk * FRAMES_A_MESSAGE)
            if self.SHORTER_LAST and not self.control:  # (at least a frame's steps): the last
                # message holds a frame or two, not eight (bench/README.md, sixteenth session)
                count = min(count, max(vtk, (end - n) // 2))
        out = self.integ.steps(state, h, count, n + 1, every, self.rows, self.points, self.control,
                               self.states, vtk, self.row_steps)
        state, done, written, failed = out[:4]
        h, redo = out[4:] if self.control else (h, None)
        rows, steps = self.rows[:written], self.row_steps[:written]
        self.rec.record_rows(rows, self.states)
        if vtk:
            m = self.integ.model.n
            self.rec.frames([(row[0], q[:m], q[m:]) for k, row, q in zip(steps, rows, self.states)
                             if k % vtk == 0])
        n += done
        return state, done, failed, bool(written) and steps[-1] == n, h, redo


# BLAS on one thread from the start, not only around the steps: the initial accelerations'
# dense factorisation on two threads, and the limit set after a fork of the VTK writer or the
# figure process (OpenBLAS ends its workers at a fork and starts them again at its next call),
# each left a worker spinning ~0.1 s on the other core beside the writer (bench/README.md,
# fifteenth session). `ancf run` says one thread before NumPy loads.
@on_one_blas_thread
def simulate(model, solver, output_points, out="out", vtk_every=0, every=1, plot=True,
             progress=True, title="", summary=None, fields=(), case=None, start=None, figures=None,
             writer=None):
    """Integrate from rest at the reference state to solver.t_end; returns the summary.

    On failure the summary says so (status, error) and the files written so far stay.
    case (the Case being run) makes the run resumable: DIR/case.json and checkpoints in
    DIR/state.npz (ancf.resume). start: an ancf.resume.Checkpoint of this run to go on from.
    figures: the ancf.workers.FigureProcess to draw the figures (`ancf run` forks it before
    its imports), else one is forked here; it is ended when the figures are drawn, or at once
    without `plot`. writer: an ancf.workers.WriterProcess for the VTK frames (`ancf run` forks
    it after its imports, before the model), with `case` (whose model this is), else the frames' writer is
    forked from this process; ended at once without frames.
    """
    share, cap = solver.truncation_share
    integ = Integrator(model, solver.dt, solver.rho_inf, solver.method, solver.newton,
                       solver.step_tol, solver.max_iter, newton_share=share, newton_cap=cap)
    n_steps = max(1, math.ceil(solver.t_end / solver.dt - 1e-9))
    control = StepControl(solver.tol_time, solver.dt_max) if solver.tol_time else None
    # Matplotlib is imported by a process of its own, forked here unless the caller did so
    # first (ended by the plot below, or at exit if something escapes before it: it is daemonic)
    if not plot and figures is not None:
        figures.close()
    if plot and figures is None:
        figures = FigureProcess(model)
    t0 = time.perf_counter()
    if start is None:
        resume.discard(out)
        rec = Recorder(out, model, output_points, vtk_every, fields, writer=writer, case=case)
        state, done = integ.initial_state(), 0
    else:
        rec = resume.reopen(out, start, model, output_points, vtk_every, fields, writer, case)
        state, done = start.state, start.step
        resume.restore_timing(integ.timing, start.timing)
        t0 -= start.wall_time_s           # the wall time counts the run's earlier part too
    # What a checkpoint holds: the last converged state, its step, and the rows and frames
    # written up to it. A row written only because of a signal is left out, so that a resumed
    # run's rows are an uninterrupted run's. One assignment, so that a second signal (which
    # raises at once) finds all of it or none.
    keeper, at = None, (state, done, 0, 0)

    def checkpoint(force=False):
        if keeper:
            keeper.save(*at[:3], rec, integ.timing, time.perf_counter() - t0, at[3], force)
    summary = dict(summary or {})
    bar = None
    if progress:
        from tqdm import tqdm
        bar = (tqdm(total=solver.t_end, initial=state.t, unit="s", desc="ancf run", leave=True,
                    bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} s [{elapsed}<{remaining}]") if control
               else tqdm(total=n_steps, initial=done, unit="step", desc="ancf run", leave=True))
    error = stop = None
    n = done
    try:
        if case is not None:
            keeper = resume.Checkpoints(out, case, n_steps)
            if start is None:   # before the first row: it waits for no VTK frame (meshio's import)
                checkpoint(force=True)
        if start is None or not start.rows:     # the first row, here so that a write error is
            rec.record(state.t, state.u, integ.energies(state), v=state.v)  # reported like any other
        at = (state, done, rec.rows, len(rec.vtk.frames) if rec.vtk else 0)
        if start is not None:
            checkpoint(force=True)
        batch = Batches(integ, rec, every, vtk_every, control, solver.t_end) if integ.batches else None

        def reached(new, n, scheduled, steps):
            """Step n done (its row written if scheduled): the checkpoint's state, the progress bar;
            at a signal, the row of this step (left out of the checkpoint). Whether to stop."""
            nonlocal at
            # (the rows and frames so far are all of steps up to n: a batch's too, whose last
            # step may have none)
            at = (new, n, rec.rows, len(rec.vtk.frames) if rec.vtk else 0)
            if stop.signum and not scheduled:
                rec.record(new.t, new.u, integ.energies(new), n, new.v)
            if scheduled:
                checkpoint()
            if bar:
                bar.update(new.t - bar.n if control else steps)
            return stop.signum is not None     # SIGINT / SIGTERM: the files end at this step

        with step_signals() as stop:
            h = state.h_next or solver.dt     # a resumed error-controlled run goes on with its step
            while state.t < solver.t_end * (1 - 1e-12) if control else n < n_steps:
                failed = redo = None
                # In compiled batches: fixed steps before the last, error-controlled ones to the end
                if batch and (control or n + 1 < n_steps):
                    end = n + Batches.BATCH_MAX if control else n_steps - 1
                    state, done, failed, scheduled, h, redo = batch.run(state, n, end, h)
                    n += done
                    if done and reached(state, n, scheduled, done):
                        break
                    if failed is None and redo is None:
                        continue
                n += 1
                if control:         # error-controlled steps: the controller picks the next h
                    new, h = control.step(integ, state, min(h, solver.t_end - state.t), failed, redo)
                    last = new.t >= solver.t_end * (1 - 1e-12)
                else:
                    last = n == n_steps
                    new = integ.advance(state, min(solver.dt, solver.t_end - state.t) if last else solver.dt,
                                        failed=failed)
                scheduled = bool(n % every == 0 or last or (vtk_every and n % vtk_every == 0))
                if scheduled:
                    rec.record(new.t, new.u, integ.energies(new), n, new.v)
                state = new
                if reached(new, n, scheduled, 1):
                    break
    except SimulationError as err:
        error = f"{err}. Output up to t = {state.t:.6g} s is in {Path(out)}"
    except OSError as err:
        error = f"writing the results in {Path(out)} failed at t = {state.t:.6g} s: {describe(err)}"
    except Exception as err:  # a fault of ours: still keep what was written, and say so
        error = (f"unexpected {type(err).__name__} at t = {state.t:.6g} s: {err}. "
                 f"Output up to there is in {Path(out)}")
    finally:
        if bar:
            bar.close()
        try:
            rec.close()
            checkpoint(force=True)    # where the run stops: the last converged state
        except OSError as err:
            error = error or (f"writing the results in {Path(out)} failed at t = {state.t:.6g} s: "
                              f"{describe(err)}")
        except Exception as err:  # a fault of ours in the writer: the summary still says so
            error = error or (f"unexpected {type(err).__name__} while closing the results in {Path(out)}: "
                              f"{err}")
    state = at[0]
    interrupted = stop is not None and stop.signum is not None and not error
    if interrupted:
        error = (f"interrupted by {signal_name(stop.signum)} at t = {state.t:.6g} s (step "
                 f"{n}" + ("" if control else f" of {n_steps}") + f"); output up to there is in {Path(out)}"
                 + (f"; `ancf run --resume {out}` goes on" if keeper else ""))
    timing = integ.timing
    summary.update(
        status="interrupted" if interrupted else "failed" if error else "ok",
        points=point_records(model, output_points, model.full(state.u)),
        bodies=body_records(model, state.u),
        t=state.t, steps=timing.steps, wall_time_s=time.perf_counter() - t0,
        energies=integ.energies(state),
        timing={"assembly_s": timing.assembly, "factorization_s": timing.factorization,
                "solve_s": timing.solve, "python_s": timing.python(), "newton_iterations": timing.iterations,
                "factorizations": timing.factorizations})
    if control:
        summary["steps"] = timing.steps - control.rejected
        summary["error_control"] = {"tol_time": solver.tol_time, "dt_max": solver.dt_max,
                                    "rejected_steps": control.rejected, "newton_tol": solver.step_tol}
    if error:
        summary["error"] = error
    if interrupted:
        summary["signal"] = signal_name(stop.signum)
    drawing_stopped = None
    if plot:
        try:
            rec.plot(title, figures)
        except OSError as err:
            summary["plot_error"] = f"the figures in {Path(out)} could not be written: {describe(err)}"
        except KeyboardInterrupt as err:    # Ctrl-C or SIGTERM while drawing: the run's results stand
            drawing_stopped = getattr(err, "signum", signal.SIGINT)
            summary["plot_error"] = (f"the figures in {Path(out)} were not drawn: interrupted by "
                                     f"{signal_name(drawing_stopped)}")
        finally:
            figures.close()
        info = rec.plot_info
        if info and (info["points_drawn"] < info["points"] or info["samples_drawn"] < info["samples"]):
            summary["plot"] = info      # the figures show a part: say which
    try:
        write_summary(out, summary)
    except OSError as err:
        if not error:
            raise
        error += f"; summary.json could not be written either ({describe(err)})"
    if interrupted:
        raise Interrupted(error, stop.signum)
    if error:
        raise SimulationError(error)
    if drawing_stopped is not None:
        raise Interrupted(f"interrupted by {signal_name(drawing_stopped)} while drawing the figures, after "
                          f"the last step; the results are in {Path(out)}", drawing_stopped)
    return summary


def run(case, out="out", progress=True, start=None, figures=None, writer=None):
    """Dynamic simulation of a case; writes summary.json, points.csv, energies.csv, VTK, PNG,
    and what `ancf run --resume` needs (ancf.resume). start: a checkpoint in `out` to go on from;
    figures: a FigureProcess to draw the figures, writer: a WriterProcess for the VTK frames
    (see simulate)."""
    model = system.system_of(case)
    o = case.output
    summary = _base_summary(case, "run")
    if start is not None:
        summary["resumed_from"] = start.state.t
    return simulate(model, case.solver, o.points, out, o.vtk_every, o.every, o.plot, progress,
                    case.title or "", summary, o.fields, case=case, start=start, figures=figures,
                    writer=writer)


def convergence(case, out="out", progress=True, meshes=((2, 2), (4, 2), (6, 2), (8, 2)), scheduler=None,
                workers=None):
    """The case on each mesh (DIR/N1xN2/), compared in DIR/summary.json and DIR/convergence.png.
    The runs are tasks on the study engine (ancf.study: a local cluster, or `scheduler`)."""
    import csv
    import dataclasses
    import json

    from ancf.case import Mesh
    from ancf.study import Engine
    out = Path(out)
    names = [f"{n1}x{n2}" for n1, n2 in meshes]
    t0 = time.perf_counter()
    jobs = [(dataclasses.replace(case, mesh=Mesh(n1, n2)), out / name) for (n1, n2),
            name in zip(meshes, names)]
    with Engine(scheduler, workers) as engine:
        runs = engine.run(jobs, progress, "ancf convergence")
    results, series = [], []
    for name, r in zip(names, runs):
        if r["status"] != "ok":
            raise SimulationError(f"mesh {name}: {r['error']}")
        s = json.loads((out / name / "summary.json").read_text())
        results.append({"mesh": name, "points": s["points"], "bodies": s["bodies"],
                        "steps": s["steps"], "wall_time_s": s["wall_time_s"]})
        rows = list(csv.reader(Path(out / name / "points.csv").read_text().splitlines()))[1:]
        series.append((name, np.array(rows, dtype=float)))
    summary = _base_summary(case, "convergence")
    summary.update(meshes=results, points=results[-1]["points"], wall_time_s=time.perf_counter() - t0)
    if case.output.points:
        p = case.output.points[0]
        component_plot(out / "convergence.png", [(name, data[:, 0], data[:, 1:4]) for name, data in series],
                       "{} (m)", f"{case.title or ''}: point ({p[0]:g}, {p[1]:g}) on each mesh")
    write_summary(out, summary)
    return summary


COMMANDS = {"run": run, "static": static, "modes": modes, "convergence": convergence}
