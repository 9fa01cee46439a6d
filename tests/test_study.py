"""Sweeps on Dask (issue 9): key paths, validation before any run, a LocalCluster of 2 worker
processes against serial runs, failed points, resuming, and a real `dask scheduler` with
two `dask worker` processes."""
import csv
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from threadpoolctl import threadpool_limits

import ancf
from ancf.case import CaseError, read_case_data
from ancf.cli import main
from ancf.study import case_hash, get_key, metrics, parse_set, set_key, split_values, variant
from ancf.sweep import plan, prepare, sample_points, sweep


def short_case(tmp_path, t_end=0.1, name="free_plate"):
    """free_plate over t_end (dt 2 ms), no VTK or plots: a run of a second or less."""
    text = Path(ancf.load_case(name).source).read_text().replace("t_end = 1.0", f"t_end = {t_end}")
    path = tmp_path / "short.toml"
    path.write_text(text + "vtk_every = 0\nplot = false\n")
    return path


def rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


# --------------------------------------------------------------------------- keys, no cluster

def test_key_paths_change_the_raw_case():
    data, source, title = read_case_data("loaded_plate")
    set_key(data, "body[0].mass", 0.3)
    set_key(data, "material.E", 2e11)
    set_key(data, "modes.count", 3)
    assert get_key(data, "body[0].mass") == 0.3
    case = ancf.parse_case(data)
    assert case.bodies[0].mass == 0.3 and case.material.E11 == 2e11 and case.modes.count == 3
    fresh = variant(read_case_data("free_plate")[0], {"solver.newton": "full", "mesh.n1": 3})
    assert fresh.solver.newton == "full" and fresh.mesh.n1 == 3


def test_values_parse_as_toml_and_split_outside_brackets():
    assert split_values("1e9,2,true,hht-alpha,[0.4, 0.1]") == [1e9, 2, True, "hht-alpha", [0.4, 0.1]]
    assert parse_set("output.points=[[0.4,0.1]],[[0.2,0.1]]") == ("output.points",
                                                                  [[[0.4, 0.1]], [[0.2, 0.1]]])


@pytest.mark.parametrize("sets, message", [
    ([("material.E", [1.9e11, -1.0])],
     "free_plate.toml with material.E = -1.0: [material] E = -1.0: expected a positive number"),
    ([("material.EE", [1.0])], "unknown key 'EE' (did you mean 'E'?)"),
    ([("body[0].mass", [1.0])], "key 'body[0].mass': the case has no array [[body]] to index"),
    ([("damping.alpha1", [0.5])], "alpha1 belongs to model 'quadratic', but model = 'none'"),
    ([("mesh", [2])], "name a key inside a table"),
])
def test_a_bad_point_gets_one_message_before_any_run(tmp_path, sets, message):
    with pytest.raises(CaseError) as err:
        prepare("free_plate", sets)
    assert message in str(err.value)
    text = ",".join(map(str, sets[0][1]))
    assert main(["sweep", "free_plate", "--set", f"{sets[0][0]}={text}", "--out", str(tmp_path / "o")]) == 2
    assert not (tmp_path / "o").exists()      # nothing was run, or even created


def test_samples_cover_their_ranges_reproducibly():
    grid = sample_points([("a.x", [1, 2]), ("a.y", [3, 4, 5])])
    assert len(grid) == 6 and {(p["a.x"], p["a.y"]) for p in grid} == {(x, y) for x in (1, 2) for y in (3, 4,
                                                                                                        5)}
    lhs = sample_points([("a.x", [0.0, 1.0]), ("a.n", [2, 9])], "lhs", 7, seed=3)
    assert lhs == sample_points([("a.x", [0.0, 1.0]), ("a.n", [2, 9])], "lhs", 7, seed=3)
    # Latin hypercube: one point in each of the 7 strata of each range
    assert sorted(int(p["a.x"] * 7) for p in lhs) == list(range(7))
    assert all(isinstance(p["a.n"], int) and 2 <= p["a.n"] <= 9 for p in lhs)
    with pytest.raises(CaseError, match="takes a range LO,HI"):
        sample_points([("a.x", [1.0, 2.0, 3.0])], "random", 4)
    with pytest.raises(CaseError, match="needs --n"):
        sample_points([("a.x", [1.0, 2.0])], "lhs")


def test_the_hash_is_the_content_not_the_file(tmp_path):
    a = ancf.load_case("free_plate")
    path = tmp_path / "copy.toml"
    path.write_text(Path(a.source).read_text())
    assert case_hash(ancf.load_case(path)) == case_hash(a)
    assert case_hash(variant(read_case_data("free_plate")[0], {"solver.dt": 1e-3})) != case_hash(a)


def with_table(path, table, name="table.toml"):
    """The case at path with a [sweep] table (TOML text) appended."""
    out = Path(path).with_name(name)
    out.write_text(Path(path).read_text() + "\n[sweep]\n" + table)
    return out


LHS_TABLE = """sample = "lhs"
n = 5
seed = 7
[sweep.set]
"material.E" = {min = 1.5e11, max = 2.3e11}
"mesh.n1" = [2, 6]
"""


def test_a_sweep_table_is_the_same_sweep_as_its_command_line_and_no_part_of_a_run(tmp_path):
    plain = short_case(tmp_path)
    table = with_table(plain, LHS_TABLE)
    # a run of the case is the base case: the same content hash as the file without the table
    assert case_hash(ancf.load_case(table)) == case_hash(ancf.load_case(plain))
    sets = [("material.E", [1.5e11, 2.3e11]), ("mesh.n1", [2, 6])]
    assert plan(table) == (sets, "lhs", 5, 7)
    from_table, cases = prepare(table, *plan(table))
    from_cli, cli_cases = prepare(plain, sets, "lhs", 5, 7)
    assert from_table == from_cli and len({p["mesh.n1"] for p in from_table}) > 1
    assert [case_hash(c) for c in cases] == [case_hash(c) for c in cli_cases]
    # --set replaces a key's values or adds a key; --sample / --n / --seed replace the table's
    assert plan(table, [("mesh.n1", [3, 4]), ("solver.dt", [1e-3, 2e-3])], n=3) == (
        [("material.E", [1.5e11, 2.3e11]), ("mesh.n1", [3, 4]), ("solver.dt", [1e-3, 2e-3])], "lhs", 3, 7)
    assert plan(table, [("material.E", [1.9e11]), ("mesh.n1", [2, 3])], "grid") == (
        [("material.E", [1.9e11]), ("mesh.n1", [2, 3])], "grid", None, 0)
    with pytest.raises(CaseError, match=r"--sample grid: \[sweep.set\] 'mesh.n1' holds a range"):
        plan(table, [("material.E", [1.9e11])], "grid")
    with pytest.raises(CaseError, match="no \\[sweep\\] table; give the keys with --set"):
        plan(plain)
    with pytest.raises(CaseError, match=r"--set sweep.n: the \[sweep\] table is not a case key"):
        plan(table, [("sweep.n", [2, 3])])


@pytest.mark.parametrize("table, message", [
    ('sampel = "lhs"\n', "[sweep] unknown key 'sampel' (did you mean 'sample'?); allowed keys: sample, n, seed, set"),
    ('sample = "lsh"\n', "[sweep] sample = 'lsh': expected one of 'grid', 'random', 'lhs' (did you mean 'lhs'?)"),
    ('n = 4\n[sweep.set]\n"mesh.n1" = [2]\n', "[sweep] n = 4: n is for sample = 'random' or 'lhs'"),
    ('sample = "random"\n[sweep.set]\n"mesh.n1" = [2, 3]\n', "[sweep] missing required key 'n'"),
    ('sample = "lhs"\nn = 0\n[sweep.set]\n"mesh.n1" = [2, 3]\n', "[sweep] n = 0: expected an integer ≥ 1"),
    ("", "[sweep] missing required key 'set'"),
    ('[sweep.set]\n"material.E" = 1.9e11\n', '[sweep.set] "material.E" = 190000000000.0: a grid takes a list of values'),
    ('sample = "lhs"\nn = 3\n[sweep.set]\n"material.E" = [2e11, 1e11]\n',
     '[sweep.set] "material.E" = [200000000000.0, 100000000000.0]: sample = \'lhs\' takes a range [lo, hi]'),
    ('sample = "lhs"\nn = 3\n[sweep.set]\n"material.E" = {min = 1e11, top = 2e11}\n',
     "[sweep.set] \"material.E\" unknown key 'top'; allowed keys: min, max"),
    ('[sweep.set]\n"material..E" = [1e11]\n', "[sweep.set] key 'material..E': '' is not a name"),
    ('[sweep.set]\n"sweep.n" = [1]\n', '[sweep.set] "sweep.n" = [1]: name a key of the case\'s other tables'),
    ('[sweep.set]\n"material.EE" = [1e11]\n', "with material.EE = 100000000000.0: [material] unknown key 'EE'"),
])
def test_a_bad_sweep_table_gets_one_line_naming_the_key_and_exit_2(tmp_path, capsys, table, message):
    path = with_table(short_case(tmp_path), table)
    out = tmp_path / "o"
    assert main(["sweep", str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith(f"ancf sweep: {path}") and message in err[0], err
    assert not out.exists()
    if "[sweep" in message:       # the table is validated by every command, a run too
        assert main(["run", str(path), "--out", str(out), "--quiet"]) == 2
        assert message in capsys.readouterr().err and not out.exists()


# --------------------------------------------------------------------------- on a cluster

def test_sweep_on_two_workers_matches_serial_runs_and_records_the_failed_point(tmp_path):
    path = short_case(tmp_path)
    data, source, title = read_case_data(path)
    keys = ["material.E", "mesh.n1", "solver.max_iter"]
    points = [{"material.E": E, "mesh.n1": n1, "solver.max_iter": 30} for E in (1.5e11, 1.9e11,
                                                                                2.3e11) for n1 in (2, 3)]
    points.insert(4,
                  {"material.E": 1.9e11, "mesh.n1": 2, "solver.max_iter": 1})   # Newton cannot converge in 1
    cases = [variant(data, p, source, title) for p in points]
    sets = [(k, sorted({p[k] for p in points})) for k in keys]
    out = tmp_path / "sweep"
    s = sweep(path, sets, out=out, workers=2, progress=False, prepared=(points, cases))
    assert (s["n"], s["ok"], s["failed"], s["ran"]) == (7, 6, 1, 7)
    table = rows(out / "sweep.csv")
    assert [r["status"] for r in table] == ["ok"] * 4 + ["failed"] + ["ok"] * 2
    assert "Newton did not converge" in table[4]["error"] and table[4]["z1_min"] == ""
    assert [float(r["material.E"]) for r in table] == [p["material.E"] for p in points]
    for i, (case, row) in enumerate(zip(cases, table)):
        assert row["folder"] == f"runs/{case_hash(case)}" and (out / row["folder"] / "result.json").is_file()
        if row["status"] != "ok":
            continue
        with threadpool_limits(1):            # as in the workers
            ancf.run(case, tmp_path / f"serial{i}", progress=False)
        serial = metrics(tmp_path / f"serial{i}")
        for name in ("z1_min", "z1_max", "z1_final", "energy_error", "t_final"):
            assert float(row[name]) == pytest.approx(serial[name], rel=1e-9, abs=1e-15), (i, name)
    assert float(table[0]["z1_min"]) < -0.05      # the plate does fall in 0.1 s
    # E moves the tip (a softer plate sags more)
    assert float(table[0]["z1_final"]) < float(table[2]["z1_final"]) < float(table[5]["z1_final"])
    assert (out / "sweep.png").stat().st_size > 10_000
    assert json.loads((out / "summary.json").read_text())["errors"]["4"].startswith("Newton did not converge")


def test_an_interrupted_sweep_resumes_with_only_the_missing_points(tmp_path):
    path = short_case(tmp_path, t_end=0.4)
    out = tmp_path / "sweep"
    args = ["sweep", str(path), "--set", "material.E=1.5e11,1.6e11,1.7e11,1.8e11,1.9e11,2.0e11,2.1e11,2.2e11",
            "--out", str(out), "--workers", "2", "--quiet"]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, "-m", "ancf.cli", *args], env=env, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.time() + 120
        while len(list(out.glob("runs/*/result.json"))) < 2 and time.time() < deadline and proc.poll() is None:
            time.sleep(0.05)
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(60) == 143, proc.stderr.read().decode()
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)      # whatever the sweep started
        except ProcessLookupError:
            pass
    done = {p.parent.name: p.stat().st_mtime_ns for p in out.glob("runs/*/result.json")}
    assert 2 <= len(done) < 8
    assert sum(r["status"] == "pending" for r in rows(out / "sweep.csv")) == 8 - len(done)
    assert main(args) == 0
    s = json.loads((out / "summary.json").read_text())
    assert (s["reused"], s["ran"], s["ok"]) == (len(done), 8 - len(done), 8)
    for name, mtime in done.items():         # the finished points were not run again
        assert (out / "runs" / name / "result.json").stat().st_mtime_ns == mtime
    assert all(r["status"] == "ok" for r in rows(out / "sweep.csv"))


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_sweep_on_a_dask_scheduler_and_two_workers_started_by_hand(tmp_path):
    from distributed import Client
    dask = str(Path(sys.executable).parent / "dask")
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, OMP_NUM_THREADS="1")
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "env": env}
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], **quiet)]
    try:
        for _ in range(2):
            procs.append(subprocess.Popen([dask, "worker", address, "--nthreads", "1", "--host", "127.0.0.1",
                                           "--no-dashboard"], **quiet))
        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        path = short_case(tmp_path, t_end=0.05)
        out = tmp_path / "sweep"
        assert main(["sweep", str(path), "--set", "mesh.n1=2,3", "--set", "solver.dt=1e-3,2e-3",
                     "--out", str(out), "--scheduler", address, "--quiet"]) == 0
        s = json.loads((out / "summary.json").read_text())
        assert s["scheduler"] == address and (s["ok"], s["ran"]) == (4, 4)
        table = rows(out / "sweep.csv")
        assert [(r["mesh.n1"], r["solver.dt"]) for r in table] == [("2", "0.001"), ("2", "0.002"),
                                                                    ("3", "0.001"), ("3", "0.002")]
        assert [int(r["steps"]) for r in table] == [50, 25, 50, 25]
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_a_sweep_table_on_two_workers_runs_what_the_set_command_runs(tmp_path):
    plain = short_case(tmp_path, t_end=0.05)
    table = with_table(plain, '[sweep.set]\n"material.E" = [1.5e11, 2.3e11]\n"mesh.n1" = [2, 3]\n')
    out = tmp_path / "sweep"
    assert main(["sweep", str(table), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    first = rows(out / "sweep.csv")
    assert [(float(r["material.E"]), int(r["mesh.n1"])) for r in first] == [
        (1.5e11, 2), (1.5e11, 3), (2.3e11, 2), (2.3e11, 3)]
    assert json.loads((out / "summary.json").read_text())["ran"] == 4
    # the same sweep by --set on the file without the table: the same runs, so all reused
    assert main(["sweep", str(plain), "--set", "material.E=1.5e11,2.3e11", "--set", "mesh.n1=2,3",
                 "--out", str(out), "--workers", "2", "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert (s["reused"], s["ran"], s["ok"]) == (4, 0, 4)
    assert rows(out / "sweep.csv") == first
    assert float(first[0]["z1_final"]) < float(first[2]["z1_final"]) < 0     # a softer plate sags more
