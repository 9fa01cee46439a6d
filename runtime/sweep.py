"""`ancf sweep`: one case over a grid or a sample of key values, each point a Dask task.

    DIR/sweep.csv        one row per point: the swept keys, status, error, wall_time_s, metrics
    DIR/sweep.png        each metric against one or two of the swept keys
    DIR/runs/HASH/       each point's run (HASH: the case content hash), with result.json
    DIR/summary.json     counts (ok, failed, reused, ran)

Every point is validated before anything runs. A failed point is recorded with its error; a
sweep that is interrupted and started again reuses the points whose folder holds a result.
The keys and sample come from --set / --sample / --n / --seed over the case's [sweep] table
(`plan`); the table is no part of the points' cases.
"""
import csv
import itertools
import json
import math
import time
from pathlib import Path

import numpy as np

from ancf.case import SAMPLES, CaseError, parse_sweep, read_case_data
from ancf.study import Engine, case_hash, load_result, variant


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def sample_points(sets, sample="grid", n=None, seed=0):
    """[{key: value}] of the points: the grid of all combinations of the listed values, or
    N random / Latin-hypercube points in the ranges LO,HI (integers when both ends are)."""
    keys = _unique(sets)
    if sample not in SAMPLES:
        raise CaseError(f"--sample {sample!r}: expected one of {', '.join(SAMPLES)}")
    if sample == "grid":
        if n is not None:
            raise CaseError("--n is for --sample random|lhs; a grid has all combinations of the values")
        return [dict(zip(keys, combo)) for combo in itertools.product(*(v for _, v in sets))]
    if not n or n < 1:
        raise CaseError(f"--sample {sample} needs --n N (the number of points, at least 1)")
    for key, values in sets:
        if len(values) != 2 or not all(_is_number(v) for v in values) or not values[0] < values[1]:
            raise CaseError(f"--set {key}: --sample {sample} takes a range LO,HI of two numbers "
                            f"with LO < HI, got {','.join(map(str, values))}")
    if sample == "lhs":
        from scipy.stats import qmc
        u = qmc.LatinHypercube(d=len(sets), seed=seed).random(n)
    else:
        u = np.random.default_rng(seed).random((n, len(sets)))
    points = []
    for row in u:
        point = {}
        for (key, (lo, hi)), x in zip(sets, row):
            v = lo + x * (hi - lo)
            point[key] = int(round(v)) if isinstance(lo, int) and isinstance(hi, int) else float(v)
        points.append(point)
    return points


def _unique(sets):
    keys = [k for k, _ in sets]
    if len(set(keys)) != len(keys):
        raise CaseError(f"--set: a key is given twice ({', '.join(keys)})")
    return keys


def _kind(sample):
    return "values" if sample == "grid" else "a range"


def plan(source, sets=(), sample=None, n=None, seed=None):
    """(sets, sample, n, seed) of a sweep: the case's [sweep] table, each --set replacing that
    key's values or adding a key (after the table's), and --sample / --n / --seed replacing
    the table's (its n and seed apply to a random or lhs sample only). None: not given."""
    data, where, _ = read_case_data(source)
    table = parse_sweep(data, where)
    sets = list(sets)
    keys = _unique(sets)
    for key in keys:
        if key.split(".")[0].split("[")[0] == "sweep":
            raise CaseError(f"--set {key}: the [sweep] table is not a case key that can be swept")
    if table is None:
        if not sets:
            raise CaseError(f"{where}: no [sweep] table; give the keys with --set KEY=V1,V2,...")
        return sets, sample or "grid", n, 0 if seed is None else seed
    chosen = sample or table.sample
    if _kind(chosen) != _kind(table.sample):
        for key, _ in table.sets:
            if key not in keys:
                raise CaseError(f"--sample {chosen}: [sweep.set] {key!r} holds {_kind(table.sample)} for "
                                f"sample = {table.sample!r}; give --set {key}=... with {_kind(chosen)} too")
    given = dict(sets)
    merged = [(k, given.pop(k, v)) for k, v in table.sets] + list(given.items())
    if chosen != "grid" and table.sample != "grid":
        n = table.n if n is None else n
        seed = table.seed if seed is None else seed
    return merged, chosen, n, 0 if seed is None else seed


def prepare(source, sets, sample="grid", n=None, seed=0):
    """(points, cases): every point validated, or one CaseError naming the first bad one."""
    data, where, title = read_case_data(source)
    data.pop("sweep", None)   # the points are runs of the base case: the table is not theirs
    points = sample_points(sets, sample, n, seed)
    cases = [variant(data, p, where, title) for p in points]
    return points, cases


def _cell(v):
    if isinstance(v, float):
        return f"{v:.12g}"
    return v if isinstance(v, (int, str)) else json.dumps(v)


def write_table(path, keys, points, results, folders):
    """sweep.csv; the points not finished yet say status "pending"."""
    names = []
    for r in results:
        for m in (r or {}).get("metrics", {}):
            if m not in names:
                names.append(m)
    tmp = Path(path).with_suffix(".csv.tmp")
    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["point", *keys, "status", "error", "wall_time_s", *names, "folder"])
        for i, (p, r, folder) in enumerate(zip(points, results, folders)):
            r = r or {"status": "pending", "error": "", "metrics": {}, "wall_time_s": math.nan}
            m = r.get("metrics", {})
            w.writerow([i, *(_cell(p[k]) for k in keys), r["status"], r.get("error", ""),
                        _cell(float(r.get("wall_time_s", math.nan))), *(_cell(m.get(k, "")) for k in names),
                        folder])
    tmp.replace(path)


def plot(path, keys, points, results, along=None):
    """sweep.png: each metric (and the wall time) against the first swept key (or `along`),
    one line per value of a second key on a grid, colour for the second key of a sample."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ancf.output import save_figure
    along = list(along or keys[:2])
    ok = [(p, r) for p, r in zip(points, results) if r and r["status"] == "ok"]
    if not ok:
        return None
    names = [m for m in ok[0][1]["metrics"] if m != "steps"] + ["wall_time_s"]
    def value(r, m):
        return r["wall_time_s"] if m == "wall_time_s" else r["metrics"].get(m, math.nan)
    xs = [p[along[0]] for p, _ in ok]
    numeric = all(_is_number(x) for x in xs)
    labels = sorted({str(x) for x in xs})
    xpos = (lambda x: x) if numeric else (lambda x: labels.index(str(x)))
    cols = 3
    rows = -(-len(names) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3 * rows), squeeze=False)
    second = along[1] if len(along) > 1 else None
    groups = sorted({json.dumps(p[second]) for p, _ in ok}) if second else ["all"]
    lines = second is None or len(groups) <= 8
    for ax, m in zip(axes.ravel(), names):
        if lines:
            for g in groups:
                sel = [(xpos(p[along[0]]), value(r, m)) for p, r in ok
                       if second is None or json.dumps(p[second]) == g]
                sel.sort()
                ax.plot([s[0] for s in sel], [s[1] for s in sel], "o-", ms=4,
                        label=None if second is None else f"{second} = {g}")
        else:
            sc = ax.scatter([xpos(p[along[0]]) for p, _ in ok], [value(r, m) for _, r in ok],
                            c=[p[second] for p, _ in ok], s=14)
            fig.colorbar(sc, ax=ax, label=second)
        ax.set_title(m, fontsize=9)
        ax.set_xlabel(along[0], fontsize=8)
        if not numeric:
            ax.set_xticks(range(len(labels)), labels, fontsize=7)
        ax.grid(True, alpha=0.3)
    for ax in axes.ravel()[len(names):]:
        ax.axis("off")
    if second and lines:
        axes[0, 0].legend(fontsize=7)
    save_figure(fig, path, 90)
    return path


def sweep(source, sets, sample="grid", n=None, seed=0, out="out", scheduler=None, workers=None,
          progress=True, along=None, prepared=None):
    """Run the sweep; returns the summary (also DIR/summary.json)."""
    from ancf.output import write_summary
    points, cases = prepared or prepare(source, sets, sample, n, seed)
    keys = [k for k, _ in sets]
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    folders = [f"runs/{case_hash(c)}" for c in cases]
    results = [None] * len(points)
    t0 = time.perf_counter()

    def arrived(i, result):
        results[i] = result
        write_table(out / "sweep.csv", keys, points, results, folders)

    summary = {"command": "sweep", "case": str(source), "keys": keys, "sample": sample, "n": len(points),
               "seed": seed if sample != "grid" else None}
    write_table(out / "sweep.csv", keys, points, results, folders)
    try:
        with Engine(scheduler, workers) as engine:
            summary["scheduler"] = engine.address or "local"
            engine.run([(c, out / f) for c, f in zip(cases, folders)], progress, "ancf sweep", arrived)
    except KeyboardInterrupt:
        # The workers have stopped: the table takes the points they finished meanwhile too.
        for i, (case, folder) in enumerate(zip(cases, folders)):
            results[i] = results[i] or load_result(out / folder, case)
        write_table(out / "sweep.csv", keys, points, results, folders)
        raise
    failed = sum(r["status"] != "ok" for r in results)
    summary.update(status="ok" if not failed else "failed", ok=len(points) - failed, failed=failed,
                   reused=sum(bool(r.get("reused")) for r in results),
                   ran=sum(not r.get("reused") for r in results), wall_time_s=time.perf_counter() - t0,
                   errors={str(i): r["error"] for i, r in enumerate(results) if r["status"] != "ok"})
    plot(out / "sweep.png", keys, points, results, along)
    write_summary(out, summary)
    return summary
