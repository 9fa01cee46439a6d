"""Forked worker processes beside a run's steps: the figure process, the VTK writer forked
before the run's model (WriterProcess), and the fork, start and stop that the VTK writer
(ancf.output.VTKSeries) shares with them.

Standard library only, so that the command line can fork the figure process before it
imports NumPy, SciPy and the model: Matplotlib's import then runs on the second core while
the first one imports and builds the run (ancf.cli).
"""
import multiprocessing
import os
import pickle
import signal
import sys
import threading
import warnings

# Larger models write their frames in line (ancf.output.VTKSeries), and a figure process
# is not forked from them: a fork would copy their memory page by page as the steps rewrite it.
PROCESS_MAX_UNKNOWNS = 50_000
WRITER_GRACE_S = 60.0  # s a writer process that has its last frame may take to end
# s the figures wait for the figure process's import before they are drawn in line instead
FIGURE_IMPORT_WAIT_S = 1.0


def can_fork():
    # A daemonic process (a Dask worker) may not have children; fork is POSIX only.
    return "fork" in multiprocessing.get_all_start_methods() and not multiprocessing.current_process().daemon


def fork(target, name, *args):
    """(the parent's end of a pipe, the process): a forked daemonic process running
    target(*args, its end of the pipe, the parent's end), which it must close (in_child)."""
    conn, child = multiprocessing.Pipe()
    process = multiprocessing.get_context("fork").Process(target=target, args=(*args, child, conn), name=name,
                                                          daemon=True)
    with warnings.catch_warnings():     # Python 3.12+: the steps' BLAS/OpenMP threads do
        warnings.filterwarnings("ignore", r"This process .* is multi-threaded", DeprecationWarning)
        process.start()                 # not run in the child, which only writes files
    child.close()
    return conn, process


def in_child(parent_end):
    """A forked worker's start: the parent's signals are not its own (it ends when the parent
    closes or dies), and the parent's end of the pipe closed, so that its death is an EOF."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    parent_end.close()


def stop(conn, process, wait=True):
    """Close the pipe to a forked worker and end it: once it reads the end of its input
    (wait, up to WRITER_GRACE_S), or at once."""
    if conn is not None:
        conn.close()
    if wait:
        process.join(WRITER_GRACE_S)
    if process.is_alive():              # (not waited for, or stuck: no job takes that long)
        process.kill()
    process.join()


def _travels(obj):
    """Whether obj makes the way through a pipe and back (pickled and unpickled)."""
    try:
        pickle.loads(pickle.dumps(obj))
        return True
    except Exception:                       # noqa: BLE001
        return False


def portable(err):
    """err, or what it said if it cannot make the way through a pipe and back."""
    return err if _travels(err) else RuntimeError(f"{type(err).__name__}: {err}")


def _answer(function, args):
    """("done", result) or ("error", err) of function(*args), with the warnings it raised."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            answer = ("done", function(*args))
        except Exception as err:            # noqa: BLE001 (the parent raises it)
            answer = ("error", portable(err))
    return (*answer, [_portable_warning(w) for w in caught])


def _forked_answer(function, args):
    """(pid, pipe) of a fork of this process that writes _answer(function, args) to the pipe."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:                            # (os._exit: none of the parent's exit handlers)
        os.close(r)
        code = 1
        try:
            with os.fdopen(w, "wb") as fh:
                fh.write(pickle.dumps(_answer(function, args)))
            code = 0
        finally:
            os._exit(code)
    os.close(w)
    return pid, r


def in_line(jobs):
    """The results of each function(*args) of jobs [(function, args)], drawn in this process."""
    return [function(*args) for function, args in jobs]


def _figure_worker(conn, parent_end):
    """The figure process: Matplotlib's import, then ("ready",) to the parent, then one list of
    jobs from conn [(function, args)], drawn side by side (the first here, each other in a
    fork of this process), and their answers sent back, each with the warnings it raised (the
    parent raises them again, so that they are counted as in line)."""
    in_child(parent_end)
    # The import runs in a thread of its own at the lowest priority (_import_for_figures): it
    # takes what the steps and the VTK writer leave of the cores. This thread draws, at the
    # command's priority: the run is over by then and waits for the figures, so on a core that
    # other programs keep busy they are not held up at that priority (bench/README.md).
    importer = threading.Thread(target=_import_for_figures, name="ancf-figures-import")
    importer.start()
    importer.join()
    try:
        conn.send(("ready",))
        jobs = conn.recv()
        if jobs is None:
            return
        forks = [_forked_answer(function, args) for function, args in jobs[1:]]
        answers = [_answer(*jobs[0])]
        for pid, pipe in forks:
            with os.fdopen(pipe, "rb") as fh:
                data = fh.read()
            os.waitpid(pid, 0)
            answers.append(pickle.loads(data) if data else
                           ("error", RuntimeError("a figure's process ended without drawing it"), []))
        conn.send(answers)
    except (EOFError, OSError):             # the parent is gone (or fork failed: the parent draws in line)
        pass


def _import_for_figures():
    """Matplotlib's import (and ancf.output's: the jobs' functions, forked before the parent
    imported it), on Linux at nice 19 and in the idle scheduling class, both this thread's
    own (elsewhere nice would lower the whole process, its drawing too). The scheduler counts
    a core that runs only idle-class threads as free, and wakes the VTK writer there rather
    than on the steps' core: through the Python API, whose run begins as this import does,
    the loaded plate took 0.47 s at nice 19 alone, 0.32 s so (bench/README.md). Where it
    starves, on cores that other programs keep busy, the figures are drawn in line after
    FIGURE_IMPORT_WAIT_S."""
    if sys.platform.startswith("linux"):
        try:
            os.nice(19)
            os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))   # (0: this thread)
        except (AttributeError, OSError):
            pass
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot  # noqa: F401

        import ancf.output  # noqa: F401
    except Exception:                       # noqa: BLE001 (the job raises it, if it matters)
        pass


def _portable_warning(w):
    """(category, message, filename, lineno) of a caught warning, the category a UserWarning
    if it cannot make the way through a pipe."""
    return w.category if _travels(w.category) else UserWarning, str(w.message), w.filename, w.lineno


class FigureProcess:
    """A forked process that imports Matplotlib while a run is prepared and its steps go on,
    and then draws its figures side by side: the import takes 0.5–0.6 s alone (with
    ancf.output), each of the loaded plate's two figures 0.15–0.2 s (bench/README.md, the
    fourteenth session). `draw(jobs)` runs each function(*args) of [(function, args)] there,
    once, and returns their results, or raises the first one's exception. Without fork (Dask
    workers, not POSIX), from a model of more than PROCESS_MAX_UNKNOWNS unknowns, with the
    process gone, or with its import not done FIGURE_IMPORT_WAIT_S after the figures are
    wanted, the figures are drawn in line."""

    def __init__(self, model=None):
        """Forked at once: from this process as it is (`ancf run` does so before its imports, so
        that the fork is small and Matplotlib's import has the idle core), or, given the
        model it is for, unless that model is too large to fork from."""
        self._conn = self._process = None
        if (model is None or model.n + model.m <= PROCESS_MAX_UNKNOWNS) and can_fork():
            self._conn, self._process = fork(_figure_worker, "ancf-figures")

    def draw(self, jobs):
        answers = None
        if self._conn is not None:
            try:
                # Its import at idle priority ends long before a run on idle cores; on cores that
                # other programs keep busy it hardly moves, and an import in line is quicker.
                if self._conn.poll(FIGURE_IMPORT_WAIT_S):
                    self._conn.recv()       # ("ready",)
                    self._conn.send(list(jobs))
                    answers = self._conn.recv()
            except (EOFError, OSError):     # gone (killed, out of memory): in line
                answers = None
            except BaseException:           # (Ctrl-C while it draws: ended at once)
                self.close()
                raise
            self.close(wait=answers is not None)    # (still importing: ended at once)
        if answers is None:
            return in_line(jobs)
        for _, _, caught in answers:
            for category, message, filename, lineno in caught:
                warnings.warn_explicit(message, category, filename, lineno)
        for kind, value, _ in answers:
            if kind == "error":
                raise value
        return [value for _, value, _ in answers]

    def close(self, wait=False):
        """End the process: at once, or (wait) once it has sent its answer and ends."""
        if self._process is not None:
            stop(self._conn, self._process, wait)
        self._conn = self._process = None


def _writer_worker(conn, parent_end):
    """The VTK writer forked before the run's model: what frames need is imported here (meshio
    alone, forked by `ancf run` after its imports), and the series comes with the first
    message (ancf.output.serve_case)."""
    in_child(parent_end)
    # One thread for BLAS and for the kernels' OpenMP loops: a frame's small products gain
    # nothing from more, and a pool's spinning threads would take the core the steps run on.
    # Said in the environment for libraries not loaded yet; set through threadpoolctl in
    # those the parent had loaded (`ancf run` forks the writer after its imports).
    for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[name] = "1"
    if "numpy" in sys.modules:
        from threadpoolctl import threadpool_limits
        threadpool_limits(limits=1)
    try:
        import meshio  # noqa: F401

        import ancf.case  # noqa: F401 (what the case it is sent unpickles to; `ancf run` has imported it)
        import ancf.system  # noqa: F401 (the model, from the case)
        from ancf.output import serve_case
    except Exception:                       # noqa: BLE001 (the parent finds it gone, and says so)
        return
    serve_case(conn)


class WriterProcess:
    """A VTK writer process forked while this process is small (`ancf run` does so after its
    imports, before the model), for the run's ancf.output.VTKSeries to take. A fork
    from the running process itself costs that process a copy of each page it then writes
    that the child still shares: 0.06-0.08 s of the loaded plate's 0.4 s (bench/README.md).
    `take()` hands it over (None if it is gone); `close()` ends it if nobody took it."""

    def __init__(self):
        self._conn = self._process = None
        if can_fork():
            self._conn, self._process = fork(_writer_worker, "ancf-vtk")

    def take(self):
        """(the parent's end of its pipe, the process), or None: gone, or taken before."""
        alive = self._process is not None and self._process.is_alive()
        taken = (self._conn, self._process) if alive else None
        if taken is None:
            self.close()
        self._conn = self._process = None
        return taken

    def close(self):
        if self._process is not None:
            stop(self._conn, self._process, wait=False)
        self._conn = self._process = None
