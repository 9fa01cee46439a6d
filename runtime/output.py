"""What a run leaves in its folder: summary.json, points.csv, energies.csv, bodies.csv (with
rigid bodies), fields.csv (with [output] fields), VTK, a PNG plot.

Rows are flushed by the first row recorded FLUSH_EVERY_S of wall time after the last flush,
before each checkpoint and on close, so a run that stops early leaves readable files (a
flush a row cost three system calls a step).
"""
import collections
import csv
import functools
import json
import signal
import time
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from ancf import workers
from ancf.fields import FieldSampler, Positions, body_frames, body_mesh, columns, velocity_of


def point_records(model, points, x):
    """The summary's "points": material point, position and displacement."""
    P = model.plate.point_matrix(points)
    pos = (P @ x).reshape(-1, 3)
    ref = (P @ model.plate.x0).reshape(-1, 3)
    return [{"p": [float(p1), float(p2)], "position": pos[i].tolist(),
             "displacement": (pos[i] - ref[i]).tolist()}
            for i, (p1, p2) in enumerate(points)]


def body_records(model, q):
    """The summary's "bodies": centre of mass and its displacement (none for a bare plate)."""
    if not model.bodies:
        return []
    pos = model.body_positions(q)
    return [{"mass": b.mass, "joint": b.joint, "attach": list(b.attach), "position": pos[k].tolist(),
             "displacement": (pos[k] - np.asarray(b.position)).tolist()} for k, b in enumerate(model.bodies)]


def write_summary(out, summary):
    """DIR/summary.json, written whole or not at all (temporary file, then rename), with the
    warnings caught so far (ancf.guard.collect_warnings)."""
    from ancf.guard import atomic_write, current_warnings, summary_written
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    caught = current_warnings()
    if caught:
        summary = {**summary, "warnings": caught}
    path = atomic_write(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    summary_written(path)
    return path


def save_figure(fig, path, dpi):
    """fig laid out tight, written to path and closed. The layout engine is dropped once the
    layout is done: the placeholder that tight_layout leaves makes savefig draw the figure
    once more before it draws it (a dry run), 0.03-0.04 s of the loaded plate's 0.27 s
    displacement figure, for the same PNG byte for byte. (None is "no engine" only where
    the rcParams ask for none by default, as here: a user's matplotlibrc may ask for one.)"""
    import matplotlib
    import matplotlib.pyplot as plt
    fig.tight_layout()
    with matplotlib.rc_context({"figure.autolayout": False, "figure.constrained_layout.use": False}):
        fig.set_layout_engine(None)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def component_plot(path, series, ylabel, title):
    """x, y and z of each (label, t, values (n, 3)) against time, one panel per component."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 7))
    for label, t, values in series:
        for c, ax in enumerate(axes):
            ax.plot(t, values[:, c], label=label)
    for c, ax in enumerate(axes):
        ax.set_ylabel(ylabel.format("xyz"[c]))
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[0].set_title(title)
    axes[-1].set_xlabel("t (s)")
    save_figure(fig, path, 110)


COLLECTION_EVERY_S = 0.5    # wall time between rewrites of plate.pvd during a run
# Frames are binary but not compressed: the fields are doubles, which zlib shrinks by only
# a fifth (54 against 69 kB a loaded-plate frame, 8.0 against 10.2 MB at 64 × 32) at 4–10×
# the writing time (2.0 against 0.5 ms; 242 against 24 ms), which made the writer process
# the loaded plate's bottleneck on a fast machine.
VTU_COMPRESSION = None


def _collection_rows(t, names):
    """plate.pvd's entries of one frame: the plate (part 0) and the bodies (part 1)."""
    return [f'    <DataSet timestep="{t:.9g}" part="{part}" file={quoteattr("vtk/" + n)}/>' for part,
            n in enumerate(names)]


# Frames handed to the writer process and not yet written, at most: several batches' frames
# (a compiled batch's come at its end, all at once, at most FRAMES_A_MESSAGE: commands.Batches),
# so that a writer that falls behind for a while does not stop the steps. (With 16, and
# batches of 26 frames, the loaded plate waited twice a batch, 45 ms of its 0.22 s: bench/README.md,
# twelfth session.) What is in flight stays bounded in bytes: this process holds the next
# message's frames and the pipe's buffer the rest, until the writer reads them.
FRAMES_AHEAD = 64
# Single frames (steps in Python) that come within GROUP_S of the last message to the writer
# wait to go with the next (at most FRAMES_A_MESSAGE in one): each message wakes the writer on
# the other core, and cost the run 0.25 ms of its own (the loaded plate: 101 frames, 4 ms
# apart). A compiled batch's frames go in one message at its end (Recorder.frames).
GROUP_S, FRAMES_A_MESSAGE = 0.025, 8


def _frame_writer(series, conn, parent_end):
    """The writer process forked from the run (VTKSeries._start): it has the series as the
    parent had it."""
    workers.in_child(parent_end)
    try:    # meshio's import (0.1 s) while the parent's first steps run (a failure: at the first frame)
        import meshio  # noqa: F401
    except Exception:                       # noqa: BLE001
        pass
    _serve(series, conn)


def serve_case(conn):
    """The writer process forked before the run's model (ancf.workers.WriterProcess): its
    series is built from the first message, (case, out, per_element, collection rows, frames
    done), the model from the case as the parent built it; then frames as _frame_writer."""
    try:
        message = conn.recv()
        if message is None:                 # closed before its first frame
            _closed(conn)
            return
    except (EOFError, OSError):
        return
    series = error = None
    try:
        from ancf.system import system_of
        case, out, per_element, rows, done = message
        series = VTKSeries(out, system_of(case), per_element, in_line=True)
        series._rows, series._done = list(rows), done
    except Exception as err:                # noqa: BLE001 (the first frame's answer)
        error = workers.portable(err)
    _serve(series, conn, error)


def _serve(series, conn, error=None):
    """Messages of frames from conn until None, one answer a message: a list of one a frame,
    in order ("done", or ("error", err) for the first that fails, `error` if given, "skipped"
    after it); then "closed"."""
    failed = False
    try:
        while (items := conn.recv()) is not None:
            answers = []
            for item in items:
                if failed:
                    answers.append(("skipped",))
                    continue
                try:
                    if error is not None:
                        raise error
                    series._frame(*item)
                    answers.append(("done",))
                except Exception as err:    # noqa: BLE001 (the parent raises it)
                    failed = True
                    answers.append(("error", workers.portable(err)))
            conn.send(answers)
        _closed(conn)
    except (EOFError, OSError):             # the parent is gone (maybe in the middle of a message)
        pass


def _closed(conn):
    """The writer's last answer: every frame is written. The parent does not wait for this
    process's exit (VTKSeries.close); should the exit hang, the parent's own exit ends it
    (multiprocessing terminates daemonic children), so the terminate signal is no longer ignored."""
    conn.send(("closed",))
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


class VTKSeries:
    """Deformed mid-surface frames with their fields (.vtu, via meshio; ancf.fields), the
    rigid bodies as a second block (part 1) of each frame, and a ParaView collection (.pvd).

    A frame costs as much as a few steps of a small model, so frames are written by a
    forked process of their own, beside the steps: a thread (as before) held the GIL that
    the steps need between their iterations, and cost the loaded plate's run a third of its
    time. Models of more than ancf.workers.PROCESS_MAX_UNKNOWNS unknowns (whose steps dwarf
    a frame, and whose memory a fork would copy page by page as the steps rewrite it),
    daemonic processes and systems without fork write them in line. `flush` waits for them. An error
    of the writer is raised by the next write or flush (and by close, if nothing raised it
    before); `failed` stays true, so that no checkpoint lists frames past it.
    """

    def __init__(self, out, model, per_element=4, writer=None, case=None, in_line=False):
        """writer: an ancf.workers.WriterProcess forked before the run, given its case (the
        model's): it writes the frames, and this process, larger by then, forks none; in_line:
        frames written here."""
        self.dir = Path(out) / "vtk"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.model, self._per_element = model, per_element
        self.frames, self._rows, self._written = [], [], -float("inf")
        self._done = 0                          # frames written (the collection lists only those)
        self._error, self._reported = None, False
        self._process = self._conn = None
        self._said_closed = False           # the writer's last answer: it has ended
        self._pending = collections.deque()     # messages of frames handed over, not yet answered
        self._outbox, self._sent = [], -float("inf")    # frames for the next message, the last's time
        self._in_line = in_line or model.n + model.m > workers.PROCESS_MAX_UNKNOWNS or not workers.can_fork()
        # (the series goes to a writer forked first with the first frame, so that it has the
        # collection as restore() leaves it)
        self._handover = None
        taken = writer.take() if writer is not None and case is not None and not self._in_line else None
        if writer is not None and taken is None:
            writer.close()                  # (in line, or without the case: not needed)
        if taken is not None:
            (self._conn, self._process), self._handover = taken, (case, per_element)
        elif not self._in_line:
            # Started at once: begun at the first frame, its import held up the loaded plate's
            # steps for 0.08 s, once FRAMES_AHEAD frames were waiting for it. Forked from this
            # process, now large: the fork costs the loaded plate's run 0.06-0.08 s (its later
            # writes to pages the child shares), which a WriterProcess forked first saves.
            self._start()

    @functools.cached_property
    def _surface(self):
        """(the frames' field sampler, their quads): built where frames are written. A run whose
        frames a writer process writes (which builds its own) would spend 4-10 ms of the loaded
        plate's run on it for nothing."""
        points, quads = self.model.plate.surface_grid(self._per_element)
        return FieldSampler(self.model, points), quads

    @property
    def fields(self):
        return self._surface[0]

    @property
    def P(self):
        """The frames' points (rows) from the global coordinates."""
        return self.fields.P

    def write(self, t, x, v=None, q=None, hold=False):
        """A frame at time t of global coordinates x; v: the system velocities (for the
        "velocity" field); q: the system coordinates (for the bodies' block); hold: kept for
        hand_over() to send (a batch's frames, in one message)."""
        # (the writer's answers are read when a message goes: a poll costs as much as a send)
        due = not hold and (len(self._outbox) + 1 >= FRAMES_A_MESSAGE
                            or time.perf_counter() - self._sent >= GROUP_S)
        if due:
            self._collect()
        self._raise()
        names = [f"plate_{len(self.frames):05d}.vtu"]
        if q is not None and self.model.bodies:
            names.append(f"bodies_{len(self.frames):05d}.vtu")
        self.frames.append((t, names))
        item = (t, names, np.array(x), None if v is None else np.array(v), None if q is None else np.array(q))
        if self._in_line:
            try:
                self._frame(*item)
            except BaseException as err:
                self._error, self._reported = err, True
                raise
            return
        if self._process is None:
            self._start()
        while self._conn is not None and sum(map(len, self._pending)) + len(self._outbox) >= FRAMES_AHEAD:
            if self._outbox:
                self._send_or_raise()
            else:
                self._collect(wait=True)
        self._raise()                       # (the writer may have ended meanwhile)
        self._outbox.append(item)
        if due:
            self._send_or_raise()

    def hand_over(self):
        """The frames held since the last message, to the writer now, in one message. (A
        batch's frames, sent by the rule for single frames, went partly with the next batch's,
        and the loaded plate's run ended waiting for 17 frames, not 8: bench/README.md.)"""
        if self._outbox and self._conn is not None:
            self._collect()
            self._raise()
            self._send_or_raise()

    def _send(self):
        """The outbox's frames to the writer, in one message (its series first, to a writer
        forked before the run)."""
        items, self._outbox = self._outbox, []
        try:
            if self._handover is not None:
                case, per_element = self._handover
                self._conn.send((case, str(self.dir.parent), per_element, self._rows, self._done))
                self._handover = None
            self._conn.send(items)
        except OSError:
            raise
        except BaseException:
            # A second Ctrl-C in the middle of the message: the rest of the stream would be
            # read as these frames', so the writer is stopped (the frames it answered stay).
            self._abandon()
            raise
        self._pending.append([(item[0], item[1]) for item in items])
        self._sent = time.perf_counter()

    def _send_or_raise(self):
        try:
            self._send()
        except OSError:                     # the writer is gone: say why
            self._collect(wait=True)
            self._raise()
            raise

    def _start(self):
        self._conn, self._process = workers.fork(_frame_writer, "ancf-vtk", self)
        self._said_closed = False

    def _end(self, kill=False):
        """The writer process ended: at once (kill), or once it reads the end of its input."""
        workers.stop(self._conn, self._process, wait=not kill)
        self._conn = None

    def _abandon(self):
        self._end(kill=True)
        self._pending.clear()
        self._outbox.clear()
        if self._error is None:             # (not raised again: the interrupt is the story)
            self._error, self._reported = RuntimeError("the VTK writer was stopped mid-frame"), True

    def _collect(self, wait=False):
        """The writer's answers so far (wait: for one at least)."""
        if self._conn is None:
            return
        try:
            while self._conn.poll(None if wait else 0):
                wait = False
                try:
                    answer = self._conn.recv()
                except (EOFError, OSError):
                    raise
                except Exception as err:    # noqa: BLE001 (an answer that does not unpickle)
                    answer = ("error", RuntimeError(f"the VTK writer's answer could not be read: {err}"))
                if answer == ("closed",):
                    self._conn.close()
                    self._conn = None
                    self._said_closed = True
                    return
                frames = self._pending.popleft()
                if not isinstance(answer, list):    # (the unreadable answer's error: each frame's)
                    answer = [answer] * len(frames)
                for (t, names), one in zip(frames, answer):
                    if one[0] == "done":    # (the collection lists only frames written)
                        self._rows += _collection_rows(t, names)
                        self._done += 1
                    elif one[0] == "error" and self._error is None:
                        self._error = one[1]
        except (EOFError, OSError):
            self._end()
            self._error = self._error or RuntimeError(
                f"the VTK writer process ended unexpectedly (exit code {self._process.exitcode})")
            self._pending.clear()
            self._outbox.clear()

    def _frame(self, t, names, x, v, q):
        import meshio
        data = self.fields.evaluate(x, None if v is None else velocity_of(self.model, v))
        plate = meshio.Mesh(self.fields.positions(x), [("quad", self._surface[1])], point_data=data)
        meshes = [plate] if len(names) == 1 else [plate, body_mesh(body_frames(self.model, q),
                                                                   0.1 * self.model.length)]
        for mesh, name in zip(meshes, names):
            mesh.write(self.dir / name, compression=VTU_COMPRESSION)
        self._rows += _collection_rows(t, names)
        self._done += 1
        # The collection is rewritten whole, so at most twice a second (and on close).
        if time.perf_counter() - self._written > COLLECTION_EVERY_S:
            self._collection()

    @property
    def busy(self):
        """Whether frames handed over are still being written."""
        self._collect()
        return bool(self._pending or self._outbox)

    @property
    def failed(self):
        """Whether a frame could not be written."""
        self._collect()
        return self._error is not None

    def _raise(self, again=True):
        if self._error is not None and (again or not self._reported):
            self._reported = True
            raise self._error

    def flush(self):
        """Wait until every frame handed over is written (or raise what stopped the writer)."""
        if self._outbox and self._conn is not None:
            self._send_or_raise()
        while self._conn is not None and self._pending:
            self._collect(wait=True)
        self._raise()

    def restore(self, frames):
        """Go on from the first frames of an earlier run (ancf.resume): [(t, [file names])];
        the files of later frames are removed, the collection rewritten."""
        self.flush()
        self.frames = [(t, list(names)) for t, names in frames]
        self._rows = [row for t, names in self.frames for row in _collection_rows(t, names)]
        self._done = len(self.frames)
        keep = {n for _, names in self.frames for n in names}
        for path in [*self.dir.glob("plate_*.vtu"), *self.dir.glob("bodies_*.vtu")]:
            if path.name not in keep:
                path.unlink()
        self._collection()

    def close(self):
        """Write the frames handed over, stop the writer, and write the collection of all
        frames written (plate.pvd)."""
        if self._process is not None:
            try:
                if self._conn is not None:
                    try:
                        if self._outbox:
                            self._send()
                        self._conn.send(None)
                    except OSError:
                        pass                # (gone: _collect says so)
                while self._conn is not None:
                    self._collect(wait=True)
            except BaseException:
                if self._conn is not None:  # interrupted while waiting: stop it
                    self._abandon()
                raise
            finally:
                # A writer that said it has ended has written everything: its exit (the
                # loaded plate's: 9-12 ms, the pages it shares with this process) is not
                # waited for. It is daemonic: multiprocessing reaps it at the next fork, or
                # at this interpreter's exit.
                if not self._said_closed:
                    self._end()
                self._process = None
        self._collection()
        self._raise(again=False)

    def _collection(self):
        self._written = time.perf_counter()
        rows = "\n".join(self._rows)
        path = self.dir.parent / "plate.pvd"
        tmp = path.with_suffix(".pvd.tmp")   # replaced whole, so an interrupted run's is readable
        tmp.write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
                       f"{rows}\n  </Collection>\n</VTKFile>\n")
        tmp.replace(path)


MAX_CURVES = 10      # output points drawn in a run's figures
FLUSH_EVERY_S = 0.25  # s of wall time a recorded row may wait in the files' buffers
MAX_SAMPLES = 5000   # times drawn per curve (evenly thinned beyond, the last kept)
ENERGIES = ("kinetic", "strain", "external", "dissipated", "total")     # energies.csv's columns


class _Rows:
    """A CSV's rows: t, then n numbers, as csv.writer writes them ("\r\n" ends), through one
    %-format a row: a row's list comprehensions and writerow were a fifth of a small plate's
    step."""

    def __init__(self, fh, n):
        self.fh, self.n, self.format = fh, n, "%.9g" + ",%.12g" * n + "\r\n"

    def write(self, t, values):
        if len(values) != self.n:
            raise ValueError(f"{self.fh.name}: a row of {len(values)} values, its header has {self.n}")
        self.fh.write(self.format % (t, *values))

    def write_block(self, t, values):
        """Rows t[i], values[i] (one %-format for them all)."""
        block = np.column_stack((t, values))
        if block.shape[1] != self.n + 1:
            raise ValueError(f"{self.fh.name}: rows of {block.shape[1] - 1} values, its header has {self.n}")
        self.fh.write((self.format * len(block)) % tuple(block.ravel().tolist()))


class Recorder:
    """Time series of the output points and the energies, written row by row."""

    def __init__(self, out, model, points, vtk_every=0, fields=(), append=False, writer=None, case=None):
        """append: go on with the files in `out` (a resumed run, ancf.resume), not new ones;
        writer, case: for the VTK frames (VTKSeries), and the writer ended if there are none."""
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.model, self.points = model, [tuple(p) for p in points]
        self.P = model.plate.point_matrix(self.points)
        self._positions = Positions(self.P)
        self.ref = self._positions(model.plate.x0)
        self.times, self.positions = [], []
        if append:      # the rows so far, for the figures (none: a checkpoint before the first)
            lines = (self.out / "points.csv").read_text().splitlines()[1:]
            rows = (np.loadtxt(lines, delimiter=",", ndmin=2) if lines
                    else np.empty((0, 1 + 3 * len(self.points))))
            self.times = rows[:, 0].tolist()
            self.positions = list(rows[:, 1:].reshape(len(rows), len(self.points), 3))
        self._files = []                # the CSVs, as _open makes them
        self._pf, self._points = self._open("points.csv",
                                            ["t"] + [f"{c}{i + 1}" for i in range(len(self.points))
                                                                   for c in "xyz"], append)
        self._ef, self._energies = self._open("energies.csv", ["t", *ENERGIES], append)
        self.vtk = VTKSeries(self.out, model, writer=writer, case=case) if vtk_every else None
        if writer is not None and not vtk_every:
            writer.close()
        self.fields = tuple(fields)
        if self.fields:
            self._sampler = FieldSampler(model, self.points)
            self._ff, self._field_rows = self._open("fields.csv", ["t"] + [
                f"{c}_{i + 1}" for i in range(len(self.points)) for f in self.fields for c in columns(f)],
                append)
        self._bodies = bool(model.bodies)
        if self._bodies:
            self._bf, self._body_rows = self._open("bodies.csv", ["t"] + [
                f"{c}{i + 1}" for i in range(len(model.bodies)) for c in "xyz"], append)
        self.vtk_every = vtk_every
        self.plot_info = None
        self._flushed = time.perf_counter()

    def _open(self, name, header, append):
        # (a large buffer: between flushes the OS sees no half rows, which a kill would leave)
        fh = open(self.out / name, "a" if append else "w", newline="", buffering=1 << 20)  # noqa: SIM115
        self._files.append(fh)
        if not append:
            csv.writer(fh).writerow(header)
        return fh, _Rows(fh, len(header) - 1)

    @property
    def rows(self):
        """Rows written to each CSV."""
        return len(self.times)

    def record(self, t, u, energies, step=0, v=None):
        """One row at time t; a VTK frame too when `step` is a multiple of vtk_every.
        v (the velocities of u) is needed for a "velocity" field."""
        x = self.model.full(u)
        pos = self._positions(x)
        self.times.append(t)
        self.positions.append(pos)
        self._points.write(t, pos.ravel().tolist())
        self._energies.write(t, [energies[k] for k in ENERGIES])
        if self._bodies:
            self._body_rows.write(t, self.model.body_positions(u).ravel().tolist())
        if self.fields:
            if v is None and "velocity" in self.fields:
                raise ValueError("the velocity field needs the velocities: record(..., v=...)")
            self._field_rows.write(t, self._field_row(x, v))
        if time.perf_counter() - self._flushed > FLUSH_EVERY_S:
            self.flush()
        if self.vtk and step % self.vtk_every == 0:
            self.vtk.write(t, x, v, u)

    def _field_row(self, x, v):
        """fields.csv's numbers at global coordinates x and system velocities v (or None)."""
        values = self._sampler.evaluate(x, None if v is None else velocity_of(self.model, v))
        row = np.column_stack([values[f].reshape(len(self.points), -1) for f in self.fields])
        return row.ravel().tolist()

    @property
    def row_width(self):
        """Numbers in a row of the compiled steps (record_rows)."""
        return 1 + 3 * len(self.points) + len(ENERGIES) + (3 * len(self.model.bodies) if self._bodies else 0)

    def point_map(self):
        """(indptr, indices, data, offset): the output points' positions as P q + offset for the
        system coordinates q (whose first ones are the plate's unknowns), P in CSR (16 numbers a
        row), for the compiled steps."""
        plate = self.model.plate
        fixed = plate.x0.copy()
        fixed[plate.free] = 0.0
        P = self.P[:, plate.free].tocsr()
        P.sort_indices()
        return (P.indptr.astype(np.intc), P.indices.astype(np.intc), P.data.astype(float),
                np.asarray(self.P @ fixed, dtype=float))

    def record_rows(self, rows, states=None):
        """Rows of the compiled steps (ancf.stepper.Stepper.steps: t, the points' positions, the
        energies in ENERGIES' order, the bodies' centres of mass), as record writes them; with
        fields, `states` holds each row's u and v (for them)."""
        if not len(rows):
            return
        p3 = 3 * len(self.points)
        t, pos = rows[:, 0], rows[:, 1:1 + p3].copy()
        if self.fields:
            if states is None or len(states) < len(rows):
                raise ValueError("record_rows: fields need the rows' states")
            n = states.shape[1] // 2
            block = [self._field_row(self.model.full(q[:n]), q[n:]) for q in states[:len(rows)]]
        self.times.extend(t.tolist())
        self.positions.extend(pos.reshape(len(rows), -1, 3))
        self._points.write_block(t, pos)
        self._energies.write_block(t, rows[:, 1 + p3:1 + p3 + len(ENERGIES)])
        if self._bodies:
            self._body_rows.write_block(t, rows[:, 1 + p3 + len(ENERGIES):])
        if self.fields:
            self._field_rows.write_block(t, np.array(block))
        if time.perf_counter() - self._flushed > FLUSH_EVERY_S:
            self.flush()

    def frames(self, states):
        """VTK frames of a batch's states [(t, u, v)], handed to the writer together at once."""
        for t, u, v in states:
            self.vtk.write(t, self.model.full(u), v, u, hold=True)
        self.vtk.hand_over()

    def flush(self):
        """Every row recorded so far onto the disk (the OS's, not synced)."""
        for fh in self._files:
            if not fh.closed:
                fh.flush()
        self._flushed = time.perf_counter()

    def close(self):
        try:
            if self.vtk:
                self.vtk.close()
        finally:
            for fh in self._files:
                fh.close()

    def plot(self, title="", figures=None):
        """displacements.png (the points' displacements against time, as the paper's Fig. 9)
        and trajectory.png (their paths in space, as Fig. 8); drawn by `figures` (a
        FigureProcess) when given."""
        if not self.times or not self.points:
            return None
        # Many points or rows cost minutes of Matplotlib and show nothing more: draw the
        # first MAX_CURVES points at up to MAX_SAMPLES times, and say so.
        shown, n = min(len(self.points), MAX_CURVES), len(self.times)
        rows = np.unique(np.r_[np.arange(0, n, -(-n // MAX_SAMPLES)), n - 1])
        self.plot_info = {"points": len(self.points), "points_drawn": shown, "samples": n,
                          "samples_drawn": len(rows)}
        if shown < len(self.points):
            title = f"{title}\n(the first {shown} of {len(self.points)} output points)".lstrip()
        t = np.array(self.times)[rows]
        pos = np.array([self.positions[i][:shown] for i in rows])
        points = self.points[:shown]
        jobs = [(displacement_figure, (self.out, title, points, t, pos - self.ref[None, :shown])),
                (trajectory_figure, (self.out, title, points, pos))]
        (path, _) = figures.draw(jobs) if figures is not None else workers.in_line(jobs)
        return path


def displacement_figure(out, title, points, t, d):
    """displacements.png: the displacements d (n, points, 3) at times t."""
    path = Path(out) / "displacements.png"
    component_plot(path, [(f"p = ({p[0]:g}, {p[1]:g})", t, d[:, i]) for i, p in enumerate(points)],
                   "u{} (m)", title)
    return path


def trajectory_figure(out, title, points, pos):
    """trajectory.png: the paths of the positions pos (n, points, 3)."""
    import matplotlib.pyplot as plt
    # The points' paths in space, seen from the side and from the front (the paper's Fig. 8).
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.5))
    for i, p in enumerate(points):
        axes[0].plot(pos[:, i, 0], pos[:, i, 2], label=f"p = ({p[0]:g}, {p[1]:g})")
        axes[1].plot(pos[:, i, 1], pos[:, i, 2])
    for ax, (h, name) in zip(axes, (("x", "side view"), ("y", "front view"))):
        ax.set_xlabel(f"{h} (m)")
        ax.set_ylabel("z (m)")
        ax.set_title(name)
        ax.grid(True, alpha=0.3)
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].legend(fontsize=8)
    fig.suptitle(title)
    path = Path(out) / "trajectory.png"
    save_figure(fig, path, 110)
    return path
