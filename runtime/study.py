"""Studies at scale (DESIGN.md section 6): many independent runs as Dask tasks.

    set_key(data, "body[0].mass", 0.3)     a dotted key path applied to a case's raw TOML dict
    variant(data, values, source, title)   the validated Case with those keys changed
    case_hash(case)                        the content hash that names a run's folder
    run_case(case, folder, columns)        one run, as a task: status, error, metrics [, series]
    Engine(scheduler)                      a distributed.LocalCluster (one single-threaded worker
                                           process per core) or an existing cluster by address

A run is a pure function of its validated case, so a run's folder holds `result.json` once it
has finished (ok or failed), and a study that meets that folder again reuses it.
"""
import copy
import dataclasses
import hashlib
import json
import math
import os
import re
import time
from pathlib import Path

import numpy as np

from ancf.case import CaseError, parse_case

ADDRESS_VARIABLE = "DASK_SCHEDULER_ADDRESS"
RESULT = "result.json"
# OpenMP and BLAS one thread per worker: the cluster's processes are the parallelism.
SINGLE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
_PART = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?$")


# ----------------------------------------------------------------------------- keys

def _parts(key):
    parts = []
    for text in str(key).split("."):
        m = _PART.match(text)
        if not m:
            raise CaseError(f"key {key!r}: {text!r} is not a name or name[index]; keys look like "
                            "material.E, damping.alpha1, body[0].mass, mesh.n1, solver.dt")
        parts.append((m.group(1), None if m.group(2) is None else int(m.group(2))))
    return parts


def _step(node, name, index, key, create):
    """node[name] (or node[name][index]); tables on the way are created when absent."""
    if not isinstance(node, dict):
        raise CaseError(f"key {key!r}: {name!r} is inside a value, not a table")
    if index is None:
        if name not in node and create:
            node[name] = {}
        if name not in node:
            raise CaseError(f"key {key!r}: the case has no {name!r}")
        return node[name]
    entries = node.get(name)
    if not isinstance(entries, list):
        raise CaseError(f"key {key!r}: the case has no array [[{name}]] to index")
    if index >= len(entries):
        raise CaseError(f"key {key!r}: the case has {len(entries)} [[{name}]] "
                        f"entr{'y' if len(entries) == 1 else 'ies'} (index from 0), not {index + 1}")
    return entries[index]


def set_key(data, key, value):
    """Set a dotted key path (`material.E`, `body[0].mass`) in a raw case dict, in place."""
    parts = _parts(key)
    node = data
    for name, index in parts[:-1]:
        node = _step(node, name, index, key, create=True)
    name, index = parts[-1]
    if len(parts) == 1 and index is None:
        raise CaseError(f"key {key!r}: name a key inside a table, e.g. material.E or solver.dt")
    if index is None:
        if not isinstance(node, dict):
            raise CaseError(f"key {key!r}: {parts[-2][0]!r} is a value, not a table")
        node[name] = value
    else:
        entries = _step(node, name, None, key, create=False)
        if not isinstance(entries, list) or index >= len(entries):
            raise CaseError(f"key {key!r}: index {index} is out of range")
        entries[index] = value


def get_key(data, key):
    """The value at a dotted key path of a raw case dict (CaseError when absent)."""
    node = data
    for name, index in _parts(key):
        node = _step(node, name, index, key, create=False)
    return node


def variant(data, values, source="<dict>", title=None):
    """The validated Case of `data` with each key of `values` set; one CaseError naming the
    keys and values when the result is not a valid case."""
    changed = copy.deepcopy(data)
    for key, value in values.items():
        set_key(changed, key, value)
    try:
        return dataclasses.replace(parse_case(changed, "<dict>", title=title), source=str(source))
    except CaseError as err:
        what = ", ".join(f"{k} = {_text(v)}" for k, v in values.items())
        raise CaseError(f"{source} with {what}: {err}") from None


def _text(value):
    return json.dumps(value) if not isinstance(value, str) else value


def parse_value(text):
    """A --set value as TOML (1e9, 4, true, [0.4, 0.1], "x"); a bare word stays a string."""
    import tomllib
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text.strip()


def split_values(text):
    """V1,V2,... split at the commas outside brackets and quotes."""
    out, depth, quote, start = [], 0, None, 0
    for i, c in enumerate(text):
        if quote:
            quote = None if c == quote else quote
        elif c in "\"'":
            quote = c
        elif c in "[{":
            depth += 1
        elif c in "]}":
            depth -= 1
        elif c == "," and depth == 0:
            out.append(text[start:i])
            start = i + 1
    out.append(text[start:])
    return [parse_value(v) for v in out if v.strip()]


def parse_set(text):
    """KEY=V1,V2,... as (key, [values])."""
    key, sep, values = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise CaseError(f"--set {text!r}: expected KEY=V1,V2,... e.g. material.E=1.5e11,1.9e11")
    _parts(key)
    values = split_values(values)
    if not values:
        raise CaseError(f"--set {key}: no values given")
    return key, values


# ----------------------------------------------------------------------------- runs

def case_hash(case):
    """16 hex digits of SHA-256 over the case's content (not its file name or title)."""
    content = dataclasses.asdict(dataclasses.replace(case, source="", title=None))
    text = json.dumps(content, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _table(path):
    """(header, data (rows, columns)) of a CSV of numbers."""
    with open(path) as fh:
        header = fh.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data.reshape(-1, len(header))


def frequency(t, z):
    """The oscillation frequency (Hz) of z(t) from its peaks (one per half period); NaN with
    fewer than 3 peaks."""
    from ancf.identify import peaks
    if len(t) < 5:
        return math.nan
    tp, _ = peaks(t, z)
    return (len(tp) - 1) / (2 * (tp[-1] - tp[0])) if len(tp) >= 3 else math.nan


def metrics(folder):
    """What a sweep tabulates from a run's points.csv and energies.csv."""
    header, data = _table(Path(folder) / "points.csv")
    t, out = data[:, 0], {}
    for i in range(1, (len(header) - 1) // 3 + 1):
        z = data[:, header.index(f"z{i}")]
        out.update({f"z{i}_min": z.min(), f"z{i}_max": z.max(), f"z{i}_final": z[-1]})
    out["frequency_hz"] = frequency(t, data[:, header.index("z1")]) if "z1" in header else math.nan
    eh, e = _table(Path(folder) / "energies.csv")
    col = {name: e[:, k] for k, name in enumerate(eh)}
    # The balance kinetic + strain + external (potential of the loads) + dissipated stays at
    # its start; its drift is measured against the largest of the energies that exchange.
    scale = max(np.max(col["kinetic"] + col["strain"] + np.abs(col["external"])), 1e-300)
    out["energy_error"] = float(np.max(np.abs(col["total"] - col["total"][0])) / scale)
    out["t_final"] = t[-1]
    return {k: float(v) for k, v in out.items()}


def history(folder, columns):
    """{column: values} of points.csv, with "t"."""
    header, data = _table(Path(folder) / "points.csv")
    return {c: data[:, header.index(c)].tolist() for c in ("t", *columns)}


def load_result(folder, case, columns=()):
    """A finished run's result when `folder` holds one for this case, else None."""
    path = Path(folder) / RESULT
    try:
        result = json.loads(path.read_text())
        if result.get("hash") != case_hash(case) or result.get("status") not in ("ok", "failed"):
            return None
        if columns and result["status"] == "ok":
            result["series"] = history(folder, columns)
    except (OSError, ValueError, KeyError):
        return None
    result["reused"] = True
    return result


def run_case(case, folder, columns=()):
    """One run (a Dask task): `ancf run` into folder, then its metrics; never raises for a
    failed simulation: the result says status "failed" and the error."""
    from threadpoolctl import threadpool_limits

    from ancf import commands
    from ancf.guard import atomic_write, collect_warnings
    folder = Path(folder)
    t0 = time.perf_counter()
    result = {"hash": case_hash(case), "status": "ok", "error": "", "metrics": {}}
    with threadpool_limits(1), collect_warnings():
        try:
            summary = commands.run(case, folder, progress=False)
            result["metrics"] = metrics(folder)
            result["metrics"]["steps"] = summary["steps"]
        except Exception as err:   # a failed point is recorded; the others go on
            result.update(status="failed", error=str(err) or type(err).__name__)
    result["wall_time_s"] = time.perf_counter() - t0
    folder.mkdir(parents=True, exist_ok=True)
    atomic_write(folder / RESULT, json.dumps(result, indent=2) + "\n")
    if columns and result["status"] == "ok":
        result["series"] = history(folder, columns)
    result["reused"] = False
    return result


# ----------------------------------------------------------------------------- engine

class Engine:
    """Runs jobs (case, folder[, columns]) as Dask tasks: on an embedded LocalCluster, or on
    the cluster at `scheduler` (else $DASK_SCHEDULER_ADDRESS). Workers must see the folders
    (one machine, or a shared file system). Use as a context manager."""

    def __init__(self, scheduler=None, workers=None):
        self.address = scheduler or os.environ.get(ADDRESS_VARIABLE) or None
        self.workers = workers
        self.cluster = self.client = None

    def __enter__(self):
        import logging

        from distributed import Client, LocalCluster
        if self.address:
            try:
                self.client = Client(self.address, timeout="20s")
            except (OSError, TimeoutError, ValueError) as err:
                raise CaseError(f"cannot reach the Dask scheduler at {self.address}: {err}") from None
        else:
            import dask
            n = self.workers or os.cpu_count() or 1
            # Dask's default MALLOC_TRIM_THRESHOLD_ (64 KiB) fixes glibc's mmap threshold too,
            # so every Newton matrix of a few hundred KB is mmapped afresh: runs ~25 % slower.
            with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}):
                self.cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                            dashboard_address=None, env=SINGLE_THREAD,
                                            silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
        return self

    def __exit__(self, *exc):
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        self.client = self.cluster = None

    def run(self, jobs, progress=False, desc="ancf", on_result=None, reuse=True):
        """Results in the order of jobs; finished runs found in their folders are reused.
        on_result(index, result) is called as each arrives."""
        from distributed import as_completed
        results = [None] * len(jobs)
        pending = {}
        for i, (case, folder, *rest) in enumerate(jobs):
            columns = tuple(rest[0]) if rest else ()
            done = load_result(folder, case, columns) if reuse else None
            if done is not None:
                results[i] = done
                if on_result:
                    on_result(i, done)
            else:
                future = self.client.submit(run_case, case, str(Path(folder).resolve()), columns, pure=False)
                pending[future] = i
        bar = None
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=len(jobs), initial=len(jobs) - len(pending), unit="run", desc=desc)
        try:
            for future in as_completed(list(pending)):
                i = pending[future]
                try:
                    results[i] = future.result()
                except Exception as err:     # the worker died (KilledWorker) or could not run it
                    results[i] = {"status": "failed",
                                  "error": f"the task failed: {type(err).__name__}: {err}",
                                  "metrics": {}, "wall_time_s": math.nan, "reused": False}
                if on_result:
                    on_result(i, results[i])
                if bar:
                    bar.update()
        finally:
            if bar:
                bar.close()
            for future in pending:
                future.cancel()
        return results
