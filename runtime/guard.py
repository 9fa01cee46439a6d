"""A command's hold on its output folder, and the faults around a run put into words.

    output_folder(out, base)   check DIR (creatable, writable, not a file) before any work and
                               lock it (DIR/.lock, fcntl.flock) while the command runs
    collect_warnings()         warnings caught, counted and kept for summary.json and the CLI
    step_signals()             SIGINT / SIGTERM noted and acted on at the next step boundary
    atomic_write(path, text)   write a temporary file, then rename: a reader never sees half
                               (summary.json, and a run's checkpoint: ancf.resume)

The lock is advisory and held on an open file, so the kernel releases it when the process
ends however it ends; the .lock file stays (removing it would race with a second run).
"""
import contextlib
import contextvars
import errno
import fcntl
import os
import signal
import tempfile
import threading
import warnings
from pathlib import Path

from ancf.solvers import SimulationError

LOCK_NAME = ".lock"


class OutputError(RuntimeError):
    """The output folder cannot be used; one line naming the path."""


class Interrupted(SimulationError):
    """A run stopped by SIGINT or SIGTERM at a step boundary; its summary says so."""

    def __init__(self, message, signum):
        super().__init__(message)
        self.signum = signum


class Terminated(KeyboardInterrupt):
    """SIGTERM outside the step loop, handled like Ctrl-C (exit 143 instead of 130)."""
    signum = signal.SIGTERM


def exit_code(signum):
    return 128 + int(signum)


def signal_name(signum):
    return signal.Signals(signum).name


def describe(err):
    """An OSError as one line with its path."""
    where = f"{err.filename}: " if getattr(err, "filename", None) else ""
    return f"{where}{err.strerror or err}"


# ----------------------------------------------------------------------------- the folder

_current = contextvars.ContextVar("ancf_output_folder", default=None)


def _check(out: Path):
    for parent in [out, *out.parents]:
        if parent.exists() and not parent.is_dir():
            what = "is a file" if parent == out else f"is under {parent}, which is a file"
            raise OutputError(f"output folder {out} {what}, not a folder; choose another --out")
        if parent.exists():
            break
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise OutputError(f"cannot create the output folder {out}: {err.strerror or err}") from None
    try:   # a file that can be created and removed: the folder takes our results
        with tempfile.NamedTemporaryFile(dir=out, prefix=".probe-"):
            pass
    except OSError as err:
        raise OutputError(f"cannot write in the output folder {out}: {err.strerror or err}") from None


def _lock(out: Path):
    path = out / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as err:
        raise OutputError(f"cannot write in the output folder {out}: {describe(err)}") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as err:
        holder = os.pread(fd, 64, 0).decode(errors="replace").strip()
        os.close(fd)
        if err.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
            raise OutputError(f"cannot lock the output folder {out}: {describe(err)}") from None
        who = f" (pid {holder})" if holder.isdigit() else ""
        raise OutputError(f"output folder {out} is in use by another ancf run{who}; wait for it "
                          f"to finish or choose another --out") from None
    os.ftruncate(fd, 0)
    os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
    return fd


@contextlib.contextmanager
def output_folder(out, base=None):
    """Check and lock DIR for one command. `base` (command, case) is what an interrupted
    command's summary.json says when the command had not written one yet."""
    out = Path(out)
    _check(out)
    fd = _lock(out)
    state = {"out": out.resolve(), "summary_written": False}
    token = _current.set(state)
    try:
        yield out
    except KeyboardInterrupt as err:   # Ctrl-C or SIGTERM outside a step loop
        if not state["summary_written"]:
            summary = dict(base or {}, status="interrupted",
                           signal=signal_name(getattr(err, "signum", signal.SIGINT)),
                           error="interrupted before any result was computed")
            with contextlib.suppress(OSError):
                from ancf.output import write_summary
                write_summary(out, summary)
        raise
    finally:
        _current.reset(token)
        os.close(fd)          # releases the lock


def summary_written(path):
    state = _current.get()
    if state is not None and Path(path).resolve().parent == state["out"]:
        state["summary_written"] = True


def atomic_write(path, text, sync=True):
    """Write text (a str, or bytes) to path through a temporary file in the same folder and a
    rename; sync=False skips the fsync (whole after a crash of the process, not of the machine)."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)     # as open() would create it, not mkstemp's 0600
        with os.fdopen(fd, "wb" if isinstance(text, bytes) else "w") as fh:
            fh.write(text)
            fh.flush()
            if sync:
                os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


# ----------------------------------------------------------------------------- warnings

def _in_words(category, message):
    text = message.lower()
    if category == "LinAlgWarning" or "singular" in text or "ill-conditioned" in text:
        return ("a linear solve met a singular or ill-conditioned matrix, so the result may be "
                "inaccurate: check that the boundary conditions and joints hold the plate and bodies")
    if "glyph" in text and "missing" in text:
        return "the title has characters the plot's font lacks; they show as empty boxes in the figures"
    if category == "RuntimeWarning":
        for key, words in (("overflow", "a floating-point overflow"),
                           ("invalid value", "a NaN (invalid operation)"),
                           ("divide by zero", "a division by zero"),
                           ("underflow", "a floating-point underflow")):
            if key in text:
                return f"{words} occurred in the computation, so results may be meaningless"
    return f"{category}: {message}"


class Warnings:
    """Distinct warnings with counts, in the order first seen."""

    def __init__(self):
        self.seen = {}

    def add(self, message, category, filename=None, lineno=None, file=None, line=None):
        first = str(message).strip().splitlines()[0][:300] if str(message).strip() else ""
        key = (category.__name__, _in_words(category.__name__, first))   # one entry per meaning
        example, count = self.seen.get(key, (first, 0))
        self.seen[key] = (example, count + 1)

    def records(self):
        return [{"category": c, "message": m, "text": text, "count": n}
                for (c, text), (m, n) in self.seen.items()]

    def lines(self):
        return [f"warning: {r['text']} ({r['category']}"
                + (f", {r['count']} times)" if r["count"] > 1 else ")") for r in self.records()]


_warnings = contextvars.ContextVar("ancf_warnings", default=None)


@contextlib.contextmanager
def collect_warnings():
    """Warnings inside go to a Warnings object (not to stderr); summary.json lists them."""
    collected = Warnings()
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        warnings.showwarning = collected.add
        token = _warnings.set(collected)
        try:
            yield collected
        finally:
            _warnings.reset(token)


def current_warnings():
    collected = _warnings.get()
    return collected.records() if collected is not None else []


# ----------------------------------------------------------------------------- signals

class StopFlag:
    signum = None


def _terminate(signum, frame):
    raise Terminated()


@contextlib.contextmanager
def terminate_as_interrupt():
    """SIGTERM raises Terminated (a KeyboardInterrupt) instead of killing the process."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGTERM, _terminate)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


@contextlib.contextmanager
def step_signals():
    """Inside, the first SIGINT or SIGTERM only sets flag.signum (the loop stops at the next
    step boundary); a second one stops at once, as Ctrl-C and SIGTERM do outside."""
    flag = StopFlag()
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return

    def handler(signum, frame):
        if flag.signum is not None:
            raise Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()
        flag.signum = signum

    old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield flag
    finally:
        for s, h in old.items():
            signal.signal(s, h)
