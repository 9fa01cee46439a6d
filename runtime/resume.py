"""Resumable runs: `ancf run` keeps in its folder what it needs to go on, `ancf run --resume
DIR` goes on from there.

    DIR/case.json   the validated case (every record, tagged with its class) and a content
                    hash of it, written before the first step
    DIR/state.npz   a checkpoint: the integrator's State after a step, the step number, and
                    how many CSV rows and VTK frames the run had written up to that step

A checkpoint is written at recorded rows, at most every CHECKPOINT_EVERY s of wall time (less
often if writing one costs more than MAX_SHARE of that, as for a large model), and always
where the run stops (at t_end, at a signal, or at a failure: the last converged
state). Resuming cuts the CSVs back to the checkpoint's rows (anything after them was
computed past it), keeps its VTK frames, and integrates on from its state; the Newton matrix
is rebuilt at the first step, so with newton = "modified" the path differs from an
uninterrupted run's by the Newton tolerance, and with "full" it is the same.
"""
import contextlib
import dataclasses
import hashlib
import io
import json
import os
from pathlib import Path

import numpy as np

from ancf import case as cases
from ancf.dynamic import State
from ancf.guard import atomic_write, describe

CASE_FILE = "case.json"
CHECKPOINT = "state.npz"
CHECKPOINT_EVERY = 0.5     # s of wall time between checkpoints at recorded rows, at least
MAX_SHARE = 0.002          # and at most this share of the wall time spent writing them
LATE = 4                   # times that interval a checkpoint waits for the VTK writer to be idle
FORMAT = 1
_STATE = ("u", "v", "acc", "a", "lam")
_SCALARS = ("t", "dissipated", "damping_power", "scale", "h_next")


class ResumeError(ValueError):
    """A folder that cannot be resumed, or a case that does not match it; one line."""


# ----------------------------------------------------------------------------- the case

def encode(value):
    """A case (or any of its records) as JSON-ready data: each record a dict tagged with its
    class, tuples as lists, floats exact (JSON writes their repr)."""
    if dataclasses.is_dataclass(value):
        return {"__class__": type(value).__name__,
                **{f.name: encode(getattr(value, f.name)) for f in dataclasses.fields(value)}}
    if isinstance(value, (tuple, list)):
        return [encode(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def decode(data):
    """The inverse of encode."""
    if isinstance(data, dict):
        cls = getattr(cases, data.get("__class__", ""), None)
        if not (isinstance(cls, type) and dataclasses.is_dataclass(cls) and cls.__name__ in cases.__all__):
            raise ValueError(f"unknown record {data.get('__class__')!r}")
        return cls(**{k: decode(v) for k, v in data.items() if k != "__class__"})
    if isinstance(data, list):
        return tuple(decode(v) for v in data)
    return data


def _content(case):
    data = encode(case)
    data.pop("source")            # the same case from another path is the same case
    return data


def case_hash(case):
    text = json.dumps(_content(case), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _flat(data, path=""):
    if isinstance(data, dict):
        for k, v in data.items():
            if k != "__class__":
                yield from _flat(v, f"{path}.{k}" if path else k)
    elif isinstance(data, list) and any(isinstance(v, (dict, list)) for v in data):
        for i, v in enumerate(data):
            yield from _flat(v, f"{path}[{i}]")
        yield f"{path} (count)", len(data)
    else:
        yield path, data


def differences(case, run):
    """'key = value (the run's: value)' for each key where a case differs from a run's."""
    a, b = dict(_flat(_content(case))), dict(_flat(_content(run)))
    return [f"{k} = {a.get(k, '(none)')} (the run's: {b.get(k, '(none)')})" for k in dict.fromkeys([*a, *b])
            if a.get(k, "(none)") != b.get(k, "(none)")]


def write_case(out, case):
    """DIR/case.json: the case a resumed run goes on with."""
    record = {"format": FORMAT, "hash": case_hash(case), "source": case.source, "case": _content(case)}
    atomic_write(Path(out) / CASE_FILE, json.dumps(record, indent=1) + "\n")


def read_case(out, expected_hash):
    path = Path(out) / CASE_FILE
    try:
        record = json.loads(path.read_text())
        case = decode({**record["case"], "source": record["source"]})
    except FileNotFoundError:
        raise ResumeError(f"{path} is missing, so the case of the checkpoint is unknown; "
                          "run the case again") from None
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise ResumeError(f"{path} cannot be read ({describe(err) if isinstance(err, OSError) else err}); "
                          "run the case again") from None
    if case_hash(case) != record.get("hash"):
        raise ResumeError(f"{path} does not match its content hash: it was edited, or written by another "
                          "version of ancf; run the case again")
    if record["hash"] != expected_hash:
        raise ResumeError(f"{path} (hash {record['hash'][:12]}) is not the case of {Path(out) / CHECKPOINT} "
                          f"(hash {expected_hash[:12]}); run the case again")
    return case


# ----------------------------------------------------------------------------- checkpoints

@dataclasses.dataclass
class Checkpoint:
    state: State
    step: int            # steps done (the state is after this one)
    n_steps: int
    rows: int            # rows in each CSV up to the state (a row at a signal is not one of them)
    row_t: float         # the time of the last of them
    frames: list         # the VTK series up to the state: [(t, [file names])]
    timing: dict         # ancf.dynamic.Timing up to the state
    wall_time_s: float
    case_hash: str
    t_end: float

    @property
    def finished(self):
        # by time, not by step count: error-controlled steps are not n_steps of dt
        return self.state.t >= self.t_end * (1 - 1e-12)


class Checkpoints:
    """Writes DIR/state.npz as a run goes: at a recorded row when CHECKPOINT_EVERY s have
    passed since the last one (or 1/MAX_SHARE times what writing it cost), and always when
    forced (the start, where the run stops)."""

    def __init__(self, out, case, n_steps):
        self.path = Path(out) / CHECKPOINT
        self.hash = case_hash(case)
        self.n_steps, self.t_end = n_steps, case.solver.t_end
        self.step, self.written, self.wait = None, -np.inf, CHECKPOINT_EVERY
        write_case(out, case)

    def save(self, state, step, rows, recorder, timing, wall_time_s, frames, force=False):
        import time
        now = time.perf_counter()
        if force and step == self.step or not force and now - self.written < self.wait:
            return
        if recorder.vtk:
            if recorder.vtk.failed:     # no checkpoint past a frame that is not there
                return
            # The frames it lists must be on disk: rather than wait for the writer thread,
            # a checkpoint that is not forced waits for a row where it has caught up.
            if not force and recorder.vtk.busy and now - self.written < LATE * self.wait:
                return
            recorder.vtk.flush()        # (or this raises)
        recorder.flush()                # the rows it counts are on disk
        arrays = {k: getattr(state, k) for k in _STATE}
        arrays.update({k: np.float64(getattr(state, k)) for k in _SCALARS})
        vtk = recorder.vtk.frames[:frames] if recorder.vtk else []
        meta = {"format": FORMAT, "step": step, "n_steps": self.n_steps, "rows": rows,
                "row_t": recorder.times[rows - 1] if rows else 0.0, "frames": vtk,
                "timing": dataclasses.asdict(timing),
                "wall_time_s": wall_time_s, "case_hash": self.hash, "t_end": self.t_end}
        buffer = io.BytesIO()
        np.savez(buffer, meta=np.array(json.dumps(meta)), **arrays)
        # no fsync: the CSVs are not synced either, and a cut that finds them short says so
        atomic_write(self.path, buffer.getvalue(), sync=False)
        self.step, self.written = step, now
        self.wait = max(CHECKPOINT_EVERY, (time.perf_counter() - now) / MAX_SHARE)


def discard(out):
    """A new run's files are not those of an older checkpoint in the same folder."""
    with contextlib.suppress(FileNotFoundError):
        (Path(out) / CHECKPOINT).unlink()


def load(out):
    path = Path(out) / CHECKPOINT
    if not path.is_file():
        raise ResumeError(f"{out} has no checkpoint ({CHECKPOINT}), so there is nothing to resume: it is not "
                          "the folder of an `ancf run`, or the run stopped before its first step; "
                          "run the case again")
    try:
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            s = State(**{k: float(data[k]) for k in _SCALARS}, **{k: np.array(data[k]) for k in _STATE})
        if meta.get("format") != FORMAT:
            raise ValueError(f"format {meta.get('format')}, expected {FORMAT}")
        return Checkpoint(s, int(meta["step"]), int(meta["n_steps"]), int(meta["rows"]), float(meta["row_t"]),
                          [(float(t), list(names)) for t, names in meta["frames"]], dict(meta["timing"]),
                          float(meta["wall_time_s"]), str(meta["case_hash"]), float(meta["t_end"]))
    except OSError as err:
        raise ResumeError(f"cannot read the checkpoint: {describe(err)}") from None
    except Exception as err:     # a truncated or foreign file: zipfile, KeyError, ValueError
        raise ResumeError(f"{path} is not a checkpoint ancf can read ({type(err).__name__}: {err}); "
                          "run the case again") from None


def _end_of_rows(path, rows, row_t=None):
    """Where the header and the first `rows` rows of a CSV end (the rest came after the checkpoint)."""
    if not Path(path).is_file():
        raise ResumeError(f"{path} is missing: run the case again")
    with open(path, "rb") as fh:
        line = b""
        for i in range(rows + 1):
            line = fh.readline()
            if not line.endswith(b"\n"):
                raise ResumeError(f"{path} has {max(i - 1, 0)} rows, fewer than the {rows} of the "
                                  "checkpoint: "
                                  "it was changed after the run; run the case again")
        if row_t is not None and rows and line.split(b",")[0].decode() != f"{row_t:.9g}":
            raise ResumeError(f"{path}: row {rows} is not at t = {row_t:.9g} s as the checkpoint says: "
                              "the files are from another run; run the case again")
        return fh.tell()


def reopen(out, start, model, points, vtk_every, fields, writer=None, case=None):
    """The Recorder of a resumed run: CSVs cut back to the checkpoint and appended to, its
    VTK frames kept (later ones removed). Every file is checked before any is cut. writer,
    case: as ancf.output.Recorder's."""
    from ancf.output import Recorder
    out = Path(out)
    if start.state.u.shape != (model.n,):
        raise ResumeError(f"the checkpoint in {out} has {start.state.u.size} coordinates, the case's model "
                          f"{model.n}: run the case again")
    names = ["points.csv", "energies.csv"] + ["bodies.csv"] * bool(model.bodies) \
        + ["fields.csv"] * bool(fields)
    ends = {name: _end_of_rows(out / name, start.rows, start.row_t if name == "points.csv" else None)
            for name in names}
    for name, end in ends.items():
        os.truncate(out / name, end)
    rec = Recorder(out, model, points, vtk_every, fields, append=True, writer=writer, case=case)
    if rec.vtk:
        rec.vtk.restore(start.frames)
    return rec


def restore_timing(timing, values):
    for k, v in values.items():
        setattr(timing, k, v)


# ----------------------------------------------------------------------------- the command

def _previous_status(out):
    with contextlib.suppress(OSError, ValueError, AttributeError):
        return json.loads((Path(out) / "summary.json").read_text()).get("status")
    return None


def check_folder(out):
    if not Path(out).is_dir():
        raise ResumeError(f"--resume {out}: no such folder")


def resume(out, case=None, mesh=None, progress=True, figures=None, writer=None):
    """Go on with the run in DIR to its t_end. case (a path or bundled name) and mesh, when
    given, must give the case DIR was run with. figures, writer: as ancf.commands.simulate's."""
    from ancf.commands import run
    from ancf.guard import Interrupted
    from ancf.solvers import SimulationError
    out = Path(out)
    check_folder(out)
    start = load(out)
    if start.finished:
        raise ResumeError(f"the run in {out} finished (t = {start.state.t:.6g} s, status ok): "
                          "nothing to resume")
    stored = read_case(out, start.case_hash)
    given = stored if case is None else cases.load_case(case)
    if mesh:
        given = dataclasses.replace(given, mesh=cases.Mesh(*mesh))
    if case_hash(given) != start.case_hash:
        what = "the case given" if case is not None else "--mesh"
        changed = differences(given, stored)
        raise ResumeError(f"{what} differs from the case the run in {out} was made with ("
                          + "; ".join(changed[:3]) + ("; ..." if len(changed) > 3 else "")
                          + f"; hash {case_hash(given)[:12]} vs {start.case_hash[:12]}): "
                          "a resumed run goes on "
                          "with its own case; to change it, start a new run")
    previous = _previous_status(out)
    try:
        return run(given, out, progress, start=start, figures=figures, writer=writer)
    except Interrupted:
        raise
    except SimulationError as err:
        if previous == "failed" and load(out).step == start.step:
            note = (f"{err}. The run resumed had failed at this same step: going on from its last converged "
                    "state with the same solver settings fails the same way; change [solver] (a smaller dt, "
                    "a larger max_iter, newton = \"full\", rho_inf < 1) and start a new run")
            with contextlib.suppress(OSError, ValueError):
                from ancf.output import write_summary
                summary = json.loads((out / "summary.json").read_text())
                write_summary(out, {**summary, "error": note})
            raise SimulationError(note) from None
        raise
