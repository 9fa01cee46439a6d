"""`ancf run --resume DIR`: a run stopped by a signal, killed, or failed goes on from its last
checkpoint and ends where an uninterrupted run ends; folders that cannot be resumed and
changed cases get one line and exit code 2."""
import csv
import json
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import ancf.dynamic
import ancf.output
from ancf.case import load_case, parse_case
from ancf.cli import main
from ancf.resume import case_hash, decode, encode, load
from ancf.solvers import SimulationError

FREE = Path(load_case("free_plate").source).read_text()
# A 4 × 1 strip, 500 steps of 2 ms (VTK every 10), without figures: half a second of stepping.
# Newton to an explicit tol (not a share of each step's truncation error): a resumed run's
# new matrix then moves its iterates by tol·length = 4e-9 m a step at most.
STRIP = (FREE.replace("n1 = 6", "n1 = 4").replace("n2 = 2", "n2 = 1").replace("t_end = 1.0", "t_end = 1.0\ntol = 1e-8")
         .replace("points = [[0.4, 0.1]]", "points = [[0.4, 0.1], [0.2, 0.0]]\nplot = false"))
FULL = STRIP.replace("t_end = 1.0", 't_end = 1.0\nnewton = "full"')
# 0.2 s with a rigid body (bodies.csv), fields (fields.csv), a row every 2 steps, and figures
BODY = (STRIP.replace("t_end = 1.0", "t_end = 0.2").replace("plot = false",
                                                            "every = 2\nfields = [\"velocity\", \"eps11\"]")
        + '\n[[body]]\nmass = 0.01\ninertia = [1e-6, 1e-6, 1e-6]\nattach = [0.4, 0.1]\njoint = "fixed"\n')
OUTPUTS = ("points.csv", "energies.csv", "plate.pvd")


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def table(path):
    return np.array(list(csv.reader(Path(path).read_text().splitlines()))[1:], dtype=float)


def summary(out):
    return json.loads((out / "summary.json").read_text())


def same_end(resumed, reference, atol):
    """The resumed run's summary says what the uninterrupted one says."""
    a, b = summary(resumed), summary(reference)
    assert a["status"] == "ok" and a["t"] == b["t"] and a["steps"] == b["steps"]
    for pa, pb in zip(a["points"], b["points"]):
        assert pa["position"] == pytest.approx(pb["position"], abs=atol, rel=0)
    for k in ("kinetic", "strain", "external", "total"):
        assert a["energies"][k] == pytest.approx(b["energies"][k], abs=atol * 10, rel=0)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted runs, full and modified Newton."""
    tmp = tmp_path_factory.mktemp("reference")
    outs = {}
    for name, text in (("full", FULL), ("modified", STRIP), ("body", BODY)):
        outs[name] = tmp / name
        assert main(["run", str(write(tmp, f"{name}.toml", text)), "--out", str(outs[name]), "--quiet"]) == 0
    return outs


# `ancf` in a subprocess that flushes its rows as they come, not every FLUSH_EVERY_S: a run
# that takes less than that on a fast machine would otherwise show its rows, and fill a disk,
# only at its end, and a test would find no run to stop part-way.
ANCF_FLUSHING_ROWS = [sys.executable, "-c", "import sys, ancf.output, ancf.cli; ancf.output.FLUSH_EVERY_S = 0.0; "
                      "sys.exit(ancf.cli.main(sys.argv[1:]))"]


def stopped(tmp_path, text, signum, rows=50):
    """A run in a subprocess, sent `signum` once points.csv has `rows` rows."""
    path = write(tmp_path, "case.toml", text)
    out = tmp_path / "o"
    proc = subprocess.Popen([*ANCF_FLUSHING_ROWS, "run", str(path), "--out", str(out), "--quiet"],
                            stderr=subprocess.PIPE, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    deadline = time.monotonic() + 60
    while not ((out / "points.csv").is_file() and len((out / "points.csv").read_text().splitlines()) > rows):
        assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read() if proc.poll() else "slow"
        time.sleep(0.01)
    proc.send_signal(signum)
    err = proc.communicate(timeout=60)[1]
    assert proc.returncode in (128 + signum, -signum), err
    return path, out, err


def test_sigterm_then_resume_gives_the_uninterrupted_run(tmp_path, reference, capsys):
    path, out, err = stopped(tmp_path, FULL, signal.SIGTERM)
    assert f"; `ancf run --resume {out}` goes on" in err
    stop = summary(out)
    assert stop["status"] == "interrupted" and 0 < stop["t"] < 1.0
    # with the case named again (the same content from another path) or without it
    again = write(tmp_path, "again.toml", FULL)
    assert main(["run", str(again), "--resume", str(out), "--quiet"]) == 0, capsys.readouterr().err
    # full Newton takes the same steps from the same state: the same numbers, to the last digit
    for name in OUTPUTS:
        assert (out / name).read_text() == (reference["full"] / name).read_text(), name
    assert sorted(os.listdir(out / "vtk")) == sorted(os.listdir(reference["full"] / "vtk"))
    same_end(out, reference["full"], atol=0)
    s = summary(out)
    assert s["resumed_from"] == stop["t"] and s["case"] == str(again)
    assert not [p for p in os.listdir(out) if p.endswith(".tmp")]


def test_sigkill_loses_only_what_came_after_the_checkpoint(tmp_path, reference, capsys):
    _, out, _ = stopped(tmp_path, FULL, signal.SIGKILL, rows=300)
    assert not (out / "summary.json").exists()
    last = table(out / "points.csv")[-1, 0]
    assert main(["run", "--resume", str(out), "--quiet"]) == 0, capsys.readouterr().err
    # the checkpoint is at most CHECKPOINT_EVERY = 0.5 s of wall time old (t = 0 on a fast machine)
    assert 0 <= summary(out)["resumed_from"] <= last
    for name in OUTPUTS:
        assert (out / name).read_text() == (reference["full"] / name).read_text(), name


def test_a_full_disk_then_resume(tmp_path, reference, capsys):
    """Every file of the first run stops at 30,040 bytes (RLIMIT_FSIZE; a VTK frame is 27 kB,
    so points.csv reaches it first, in the middle of a row): it fails part-way, points.csv
    ending in half a row past the last checkpoint; resumed without the limit it ends as the
    uninterrupted run."""
    path, out = write(tmp_path, "full.toml", FULL), tmp_path / "o"
    done = subprocess.run([*ANCF_FLUSHING_ROWS, "run", str(path), "--out", str(out), "--quiet"],
                          preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (30_040, 30_040)),
                          capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert done.returncode == 1 and done.stderr.strip().endswith("File too large"), done.stderr
    assert summary(out)["status"] == "failed" and 0 < summary(out)["t"] < 1.0
    text = (out / "points.csv").read_bytes()     # (a torn last row: at least its "\r\n" cut)
    assert not text.endswith(b"\r\n") and len(text.splitlines()) - 1 > load(out).rows
    assert main(["run", "--resume", str(out), "--quiet"]) == 0, capsys.readouterr().err
    for name in OUTPUTS:
        assert (out / name).read_text() == (reference["full"] / name).read_text(), name


def test_modified_newton_resumes_to_the_newton_tolerance(tmp_path, reference, monkeypatch, capsys):
    """The carried Newton matrix is rebuilt at the first resumed step, so the iterates
    differ; each step still converges to tol × length = 4e-9 m, and the ends agree to that."""
    sent = []

    def interrupt(s, h):
        if s.t > 0.3 and not sent:      # Ctrl-C, in the middle of a step
            sent.append(os.kill(os.getpid(), signal.SIGINT))
            return True
    path, out = write(tmp_path, "strip.toml", STRIP), tmp_path / "o"
    with monkeypatch.context() as m:
        at_each_step(m, interrupt)
        assert main(["run", str(path), "--out", str(out), "--quiet"]) == 130
    assert "interrupted by SIGINT at t = 0.302 s (step 151 of 500)" in capsys.readouterr().err
    assert main(["run", "--resume", str(out), "--quiet"]) == 0, capsys.readouterr().err
    a, b = table(out / "points.csv"), table(reference["modified"] / "points.csv")
    assert a.shape == b.shape and np.array_equal(a[:, 0], b[:, 0]) and np.array_equal(a[:152], b[:152])
    assert 0 < np.abs(a - b).max() < 2.5e-8        # measured 3.6e-9 m (9e-9 m over 5000 steps)
    same_end(out, reference["modified"], atol=2.5e-8)


def test_a_run_stopped_before_its_first_row_resumes_from_the_start(tmp_path, reference, monkeypatch, capsys):
    # The first checkpoint is written before the first row (so that it waits for no VTK
    # frame): a run that ends there has no rows, and resuming it is the whole run.
    path, out = write(tmp_path, "full.toml", FULL), tmp_path / "o"

    def killed(*args, **kwargs):
        raise KeyboardInterrupt     # (as a kill would: nothing after the checkpoint)
    with monkeypatch.context() as m:
        m.setattr(ancf.output.Recorder, "record", killed)
        assert main(["run", str(path), "--out", str(out), "--quiet"]) == 130
    assert load(out).step == 0 and load(out).rows == 0 and len(table(out / "points.csv")) == 0
    assert main(["run", "--resume", str(out), "--quiet"]) == 0, capsys.readouterr().err
    for name in OUTPUTS:
        assert (out / name).read_text() == (reference["full"] / name).read_text(), name
    assert sorted(os.listdir(out / "vtk")) == sorted(os.listdir(reference["full"] / "vtk"))
    assert "warnings" not in summary(out)     # (no rows to read back is not worth one)


def at_each_step(monkeypatch, action):
    """action(s, h) at the start of each step of h from state s, single or in compiled batches
    (then run one step at a time): it may raise a SimulationError (the step fails) or return
    True (a batch then ends after this step, so that a signal it sent stops the run there)."""
    real, real_steps = ancf.dynamic.Integrator.advance, ancf.dynamic.Integrator.steps

    def advance(self, s, h, depth=0, failed=None):
        action(s, h)
        return real(self, s, h, depth, failed)

    def steps(self, s, h, count, first, every, rows, points, control=None, states=None,
              frame_every=0, row_steps=None):
        done = written = 0
        failed = redo = None
        for k in range(count):
            if control is not None and s.t >= control[0] * (1 - 1e-12):
                break
            try:
                stop = action(s, h if control is None else min(h, control[0] - s.t))
            except SimulationError as err:
                failed = err
                break
            out = real_steps(self, s, h, 1, first + k, every, rows[written:], points, control,
                             None if states is None else states[written:], frame_every,
                             None if row_steps is None else row_steps[written:])
            s, d, w, failed = out[:4]
            if control is not None:
                h, redo = out[4:]
            done, written = done + d, written + w
            if failed or redo is not None or stop:
                break
        return (s, done, written, failed) + ((h, redo) if control is not None else ())
    monkeypatch.setattr(ancf.dynamic.Integrator, "advance", advance)
    monkeypatch.setattr(ancf.dynamic.Integrator, "steps", steps)


def fail_after(monkeypatch, t_fail):
    def fail(s, h):
        if s.t + h > t_fail:
            raise SimulationError(f"Newton did not converge in step t = {s.t:.6g} -> {s.t + h:.6g} s (a test)")
    at_each_step(monkeypatch, fail)


def test_a_failed_run_resumes_from_its_last_converged_state(tmp_path, reference, monkeypatch, capsys):
    """With a body, fields and VTK: bodies.csv, fields.csv and the frames go on too."""
    path, out = write(tmp_path, "body.toml", BODY), tmp_path / "o"
    with monkeypatch.context() as m:
        fail_after(m, 0.1031)   # steps 1-51 converge, a row every 2 steps: step 51 has no row
        assert main(["run", str(path), "--out", str(out), "--quiet"]) == 1
    assert "Newton did not converge in step t = 0.102 -> 0.104 s" in capsys.readouterr().err
    assert summary(out)["status"] == "failed" and len(table(out / "points.csv")) == 26
    assert main(["run", "--resume", str(out), "--quiet"]) == 0, capsys.readouterr().err
    assert summary(out)["resumed_from"] == pytest.approx(0.102)
    for name in ("points.csv", "energies.csv", "bodies.csv", "fields.csv", "plate.pvd"):
        a, b = (out / name).read_text(), (reference["body"] / name).read_text()
        assert a.splitlines()[:27] == b.splitlines()[:27], name      # the same up to the failure
        if name.endswith(".csv"):
            # The resumed run makes a new Newton matrix, so its iterates differ within the
            # Newton tolerance: positions by tol·length = 4e-9 m a step, the velocities of
            # fields.csv by γ/(βh) times that, 4e-6 m/s at dt = 2 ms.
            x, y = table(out / name), table(reference["body"] / name)
            atol = 4e-6 if name == "fields.csv" else 1e-7
            assert x.shape == y.shape and np.allclose(x, y, rtol=0, atol=atol), name
    assert sorted(os.listdir(out / "vtk")) == sorted(os.listdir(reference["body"] / "vtk"))
    assert (out / "displacements.png").stat().st_size > 10_000     # drawn from all the rows
    same_end(out, reference["body"], atol=2.5e-8)


def test_a_run_failing_again_at_the_same_step_says_so(tmp_path, monkeypatch, capsys):
    path, out = write(tmp_path, "body.toml", BODY.replace("t_end = 0.2", "t_end = 0.05")), tmp_path / "o"
    fail_after(monkeypatch, 0.021)
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 1
    capsys.readouterr()
    assert main(["run", "--resume", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "The run resumed had failed at this same step" in err and "start a new run" in err
    s = summary(out)
    assert s["status"] == "failed" and "same step" in s["error"] and s["resumed_from"] == pytest.approx(0.02)


def one_line(capsys, code, argv):
    assert main(argv) == code
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("ancf run: ") and "Traceback" not in err
    return err


def test_folders_that_cannot_be_resumed(tmp_path, reference, capsys):
    err = one_line(capsys, 2, ["run", "--resume", str(reference["full"])])
    assert err == f"ancf run: the run in {reference['full']} finished (t = 1 s, status ok): nothing to resume\n"
    (tmp_path / "empty").mkdir()
    err = one_line(capsys, 2, ["run", "--resume", str(tmp_path / "empty")])
    assert f"{tmp_path / 'empty'} has no checkpoint (state.npz), so there is nothing to resume" in err
    assert "no such folder" in one_line(capsys, 2, ["run", "--resume", str(tmp_path / "nowhere")])
    assert not (tmp_path / "nowhere").exists()
    assert "leave out --out" in one_line(capsys, 2,
                                         ["run", "--resume", str(tmp_path / "empty"), "--out", "x"])
    assert "give a CASE" in one_line(capsys, 2, ["run"])
    # a static result has no checkpoint
    assert main(["static", "free_plate", "--out", str(tmp_path / "s"), "--quiet"]) == 0
    assert "has no checkpoint" in one_line(capsys, 2, ["run", "--resume", str(tmp_path / "s")])


def test_a_changed_case_or_folder_is_refused(tmp_path, capsys):
    path, out = write(tmp_path, "body.toml", BODY.replace("t_end = 0.2", "t_end = 0.05")), tmp_path / "o"
    (out / "cut").mkdir(parents=True)    # (a folder made before the run is fine)
    with pytest.MonkeyPatch.context() as m:
        fail_after(m, 0.021)
        assert main(["run", str(path), "--out", str(out), "--quiet"]) == 1
    capsys.readouterr()
    before = {name: (out / name).read_bytes() for name in ("points.csv", "state.npz", "summary.json")}
    changed = write(tmp_path, "changed.toml",
                    BODY.replace("t_end = 0.2", "t_end = 0.06").replace("dt = 2e-3", "dt = 1e-3"))
    err = one_line(capsys, 2, ["run", str(changed), "--resume", str(out)])
    assert ("the case given differs from the case the run in" in err and "solver.dt = 0.001 (the run's: 0.002)"
            in err and "solver.t_end = 0.06 (the run's: 0.05)" in err)
    assert f"hash {case_hash(load_case(changed))[:12]} vs {case_hash(load_case(path))[:12]}" in err
    err = one_line(capsys, 2, ["run", "--resume", str(out), "--mesh", "4x2"])
    assert "--mesh differs" in err and "mesh.n2 = 2 (the run's: 1)" in err
    assert {name: (out / name).read_bytes() for name in before} == before     # nothing touched
    # an edited case.json, and CSVs shorter than the checkpoint
    record = json.loads((out / "case.json").read_text())
    record["case"]["solver"]["dt"] = 1e-3
    (out / "case.json").write_text(json.dumps(record))
    assert "does not match its content hash" in one_line(capsys, 2, ["run", "--resume", str(out)])
    record["case"]["solver"]["dt"] = 2e-3
    (out / "case.json").write_text(json.dumps(record))
    (out / "points.csv").write_text("".join(Path(out / "points.csv").read_text().splitlines(keepends=True)[:3]))
    err = one_line(capsys, 2, ["run", "--resume", str(out)])
    assert "points.csv has 2 rows, fewer than the 6 of the checkpoint" in err


def test_the_case_record_is_exact():
    """case.json gives back the very Case (every record and float), bodies and loads included."""
    cases = [load_case(name) for name in ("free_plate", "free_plate_drag", "loaded_plate")]
    cases.append(parse_case({
        "plate": {"length": 0.4, "width": 0.2, "thickness": 4e-4},
        "material": {"density": 7554, "E11": 1.8e11, "E22": 1.2e11, "G12": 5e10, "nu12": 0.3},
        "boundary": [{"edge": "p1=0", "type": "clamped"}],
        "load": [{"edge": "p1=a", "force_per_length": [0, 0, -1.0]},
                 {"point": [0.4, 0.2], "force": [0, 0, -2.0]},
                 {"pressure": 3.0}],
        "body": [{"mass": 1, "inertia": [1, 1, 1.5], "attach": [0.1, 0.1], "joint": "revolute",
                  "axis": [0, 0, 2],
                  "size": [0.1, 0.1, 0.1 / 3]}],
        "output": {"points": [[0.4, 0.1]], "fields": ["velocity"]}}))
    for case in cases:
        assert decode(json.loads(json.dumps(encode(case)))) == case
    assert len({case_hash(c) for c in cases}) == len(cases)


def test_an_error_controlled_run_resumes_with_its_step_size(tmp_path, monkeypatch, capsys):
    """Under [solver] tol_time the checkpoint keeps the step the controller chose next, and a
    run is finished when it reaches t_end, however many steps that took; the resumed run's
    controller starts afresh, so its end agrees with the uninterrupted run's to the
    accuracy asked for, not to the digit."""
    text = STRIP.replace("t_end = 1.0", "t_end = 1.0\ntol_time = 1e-5\ndt_max = 0.01")
    path = write(tmp_path, "controlled.toml", text)
    whole = tmp_path / "whole"
    assert main(["run", str(path), "--out", str(whole), "--quiet"]) == 0
    steps = summary(whole)["steps"]
    assert steps > 500                  # more steps than t_end/dt: a step count says nothing here
    sent = []

    def interrupt(s, h):
        if s.t > 0.6 and not sent:
            sent.append(os.kill(os.getpid(), signal.SIGINT))
            return True
    out = tmp_path / "o"
    with monkeypatch.context() as m:
        at_each_step(m, interrupt)
        assert main(["run", str(path), "--out", str(out), "--quiet"]) == 130
    h_next = load(out).state.h_next
    assert 0 < h_next <= 0.01 and load(out).step > 0.6 * steps / 2
    capsys.readouterr()
    assert main(["run", "--resume", str(out), "--quiet"]) == 0, capsys.readouterr().err
    a, b = summary(out), summary(whole)
    assert a["status"] == "ok" and a["t"] == pytest.approx(1.0, abs=1e-12)
    swing = np.ptp(table(whole / "points.csv")[:, 3])
    gap = np.abs(np.subtract(a["points"][0]["position"], b["points"][0]["position"])).max()
    assert gap < 1e-4 * swing           # measured 4.9e-6 m of a 0.16 m swing
