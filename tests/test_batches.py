"""Fixed steps run in compiled batches (ancf.commands.Batches, ancf.stepper.Stepper.steps)
write what single steps write: the same rows, frames and summary, to round-off."""
import csv
import dataclasses
import json

import numpy as np
import pytest

from ancf import dynamic, workers
from ancf.case import load_case
from ancf.commands import Batches, run
from ancf.output import FRAMES_A_MESSAGE, VTKSeries
from ancf.solvers import SimulationError


def loaded_plate(every=3, **solver):
    case = load_case("loaded_plate")
    return dataclasses.replace(case, solver=dataclasses.replace(case.solver, t_end=0.2, **solver),
                               output=dataclasses.replace(case.output, plot=False, vtk_every=7, every=every))


def table(path):
    with open(path, newline="") as fh:
        return np.array(list(csv.reader(fh))[1:], dtype=float)


def both(case, tmp_path, monkeypatch):
    """(summary, folder) of the run in batches, and of the same run one step at a time."""
    out = {}
    for batched in (True, False):
        with monkeypatch.context() as m:
            if not batched:
                m.setattr(dynamic.Integrator, "batches", property(lambda self: False))
            folder = tmp_path / ("batched" if batched else "single")
            out[batched] = run(case, folder, progress=False), folder
    return out[True], out[False]


def assert_same_runs(a, b):
    (sa, da), (sb, db) = a, b
    assert sa["status"] == sb["status"] == "ok"
    for key in ("steps", "t"):
        assert sa[key] == sb[key]
    for key in ("newton_iterations", "factorizations"):
        assert sa["timing"][key] == sb["timing"][key]
    names = ["points.csv", "energies.csv", "bodies.csv"] + (["fields.csv"] if (db / "fields.csv").exists() else [])
    for name in names:
        ta, tb = table(da / name), table(db / name)
        assert ta.shape == tb.shape
        assert np.array_equal(ta[:, 0], tb[:, 0])
        # the points' positions are summed in another order (1e-12 m is the rows' last digit)
        np.testing.assert_allclose(ta[:, 1:], tb[:, 1:], rtol=1e-11, atol=1e-13, err_msg=name)
    assert (da / "plate.pvd").read_text() == (db / "plate.pvd").read_text()
    names = sorted(p.name for p in (da / "vtk").iterdir())
    assert names == sorted(p.name for p in (db / "vtk").iterdir())
    for name in names:          # (a batch's frames are made from its rows' states)
        assert (da / "vtk" / name).read_bytes() == (db / "vtk" / name).read_bytes(), name


def test_batches_write_the_rows_and_frames_of_single_steps(tmp_path, monkeypatch):
    sizes = []
    run_batch = Batches.run

    def spy(self, state, n, end, h):
        out = run_batch(self, state, n, end, h)
        sizes.append((n, out[1]))
        return out
    monkeypatch.setattr(Batches, "run", spy)
    monkeypatch.setattr(Batches, "BATCH_S", 60.0)   # (batches as long as the frames let them be)
    a = both(loaded_plate(), tmp_path, monkeypatch)
    assert_same_runs(*a)
    summary, folder = a[0]
    # 100 steps: the first 99 in batches, frames (every 7th step) inside them, the last alone;
    # rows every 3rd step, at the frames and at the end
    assert sum(done for _, done in sizes) == 99 and max(done for _, done in sizes) > 7
    assert any((n + k) % 7 == 0 for n, done in sizes for k in range(1, done))
    # at most one message of frames a batch, which the writer writes while the next one steps
    assert [done for _, done in sizes] == [1, 49, 24, 12, 7, 6]    # (the last ones shorter: below)
    assert max(sum((n + k) % 7 == 0 for k in range(1, done + 1)) for n, done in sizes) <= FRAMES_A_MESSAGE
    steps = {int(round(t / 2e-3)) for t in table(folder / "points.csv")[:, 0]}
    assert steps == {0, 100} | set(range(3, 100, 3)) | set(range(7, 100, 7))
    assert len(list((folder / "vtk").glob("plate_*.vtu"))) == 1 + 100 // 7


@pytest.mark.skipif(not workers.can_fork(), reason="the frames are written in line without fork")
def test_a_batchs_frames_go_to_the_writer_in_one_message_at_its_end(tmp_path, monkeypatch):
    # So the run's end waits for its last batch's frames alone. (Sent by the rule for single
    # frames, a batch's frames went partly with the next batch's: the loaded plate's end
    # waited for 17 frames instead of 8.)
    events = []
    send, run_batch = VTKSeries._send, Batches.run

    def spy_send(self):
        events.append(len(self._outbox))
        send(self)

    def spy_run(self, state, n, end, h):
        out = run_batch(self, state, n, end, h)
        events.append((n, out[1]))
        return out
    monkeypatch.setattr(VTKSeries, "_send", spy_send)
    monkeypatch.setattr(Batches, "run", spy_run)
    monkeypatch.setattr(Batches, "BATCH_S", 60.0)
    summary = run(loaded_plate(), tmp_path / "o", progress=False)
    assert summary["status"] == "ok"
    batches = [e for e in events if isinstance(e, tuple)]
    expected = [1]                          # the frame at t = 0, before the steps
    for n, done in batches:
        frames = sum((n + k) % 7 == 0 for k in range(1, done + 1))
        expected += ([frames] if frames else []) + [(n, done)]
    assert events == expected and len(batches) == 6     # (nothing left for the end: step 100 has none)


def test_the_last_batches_take_half_of_what_remains_so_the_end_waits_for_a_frame_or_two(tmp_path, monkeypatch):
    # The writer writes a batch's frames while the next batch steps; the run's end waits for
    # the last message's alone. From 199 steps in batches (the 200th alone), the first one
    # step: then at most 8 frames' steps (56), half of what remains, and at least a frame's (7).
    # Without frames, as many steps as BATCH_S allows.
    sizes = []
    run_batch = Batches.run

    def spy_run(self, state, n, end, h):
        out = run_batch(self, state, n, end, h)
        sizes.append(out[1])
        return out
    monkeypatch.setattr(Batches, "run", spy_run)
    monkeypatch.setattr(Batches, "BATCH_S", 60.0)
    case = loaded_plate()
    case = dataclasses.replace(case, solver=dataclasses.replace(case.solver, t_end=0.4))
    assert run(case, tmp_path / "frames", progress=False)["status"] == "ok"
    assert sizes == [1, 56, 56, 43, 21, 11, 7, 4]
    sizes.clear()
    case = dataclasses.replace(case, output=dataclasses.replace(case.output, vtk_every=0))
    assert run(case, tmp_path / "none", progress=False)["status"] == "ok"
    assert sizes == [1, 198]


def test_a_step_that_fails_in_a_batch_is_halved_as_a_single_step_is(tmp_path, monkeypatch):
    # With at most five Newton iterations a step, some of the 100 steps are taken in halves.
    a, b = both(loaded_plate(max_iter=5), tmp_path, monkeypatch)
    assert a[0]["steps"] > 120
    assert_same_runs(a, b)


def test_a_batch_refuses_buffers_of_another_model():
    case = loaded_plate()
    from ancf import system
    from ancf.dynamic import Integrator
    model = system.system_of(case)
    integ = Integrator(model, 2e-3)
    s = integ.initial_state()
    rows = np.empty((4, 3))
    with pytest.raises(ValueError, match="rows or the point map"):
        integ.steps(s, 2e-3, 2, 1, 1, rows, (np.zeros(4, dtype=np.intc), np.zeros(0, dtype=np.intc),
                                                    np.zeros(0), np.zeros(3)))
    assert integ.timing.steps == 0


def test_a_run_failing_in_a_batch_keeps_its_rows_and_says_where(tmp_path, monkeypatch):
    """With at most three iterations a step, the 32nd step fails even in eighths: both ways the
    files hold the rows of the 31 steps before it, and the summary says where it failed."""
    out = {}
    for batched in (True, False):
        with monkeypatch.context() as m:
            if not batched:
                m.setattr(dynamic.Integrator, "batches", property(lambda self: False))
            folder = tmp_path / str(batched)
            with pytest.raises(SimulationError, match="halving the step"):
                run(loaded_plate(every=1, max_iter=3), folder, progress=False)
            out[batched] = json.loads((folder / "summary.json").read_text()), table(folder / "points.csv")
    (sa, ra), (sb, rb) = out[True], out[False]
    where = [s["error"].split(". Output up to")[0] for s in (sa, sb)]
    assert sa["status"] == "failed" and where[0] == where[1] and "t = 0.06375 -> 0.064 s" in where[0]
    assert sa["t"] == sb["t"] == pytest.approx(0.062) and ra[-1, 0] == pytest.approx(sa["t"], abs=1e-12)
    assert len(ra) == 32
    np.testing.assert_allclose(ra, rb, rtol=1e-11, atol=1e-13)


def test_error_controlled_batches_write_what_single_steps_write(tmp_path, monkeypatch):
    """tol_time = 1e-6 over 0.1 s: 193 steps of changing size, one of them redone (its first
    try rejected in a batch, then redone by the controller one step at a time)."""
    redone = []
    run_batch = Batches.run

    def spy(self, *args):
        out = run_batch(self, *args)
        redone.append(out[-1] is not None)
        return out
    monkeypatch.setattr(Batches, "run", spy)
    case = loaded_plate(tol_time=1e-6, dt_max=5e-3)
    case = dataclasses.replace(case, solver=dataclasses.replace(case.solver, t_end=0.1))
    a, b = both(case, tmp_path, monkeypatch)
    assert_same_runs(a, b)
    assert a[0]["steps"] == 193 and a[0]["error_control"] == b[0]["error_control"]
    assert a[0]["error_control"]["rejected_steps"] == 1 and sum(redone) == 1
    assert a[0]["t"] == pytest.approx(0.1, abs=1e-12)


@pytest.mark.parametrize("variant", ["hht-alpha", "full Newton", "revolute joint"])
def test_batches_follow_single_steps_for_other_methods_and_joints(variant, tmp_path, monkeypatch):
    case = loaded_plate(**({"method": "hht-alpha"} if variant == "hht-alpha" else
                           {"newton": "full"} if variant == "full Newton" else {}))
    case = dataclasses.replace(case, solver=dataclasses.replace(case.solver, t_end=0.06))
    if variant == "revolute joint":
        body = dataclasses.replace(case.bodies[0], joint="revolute", axis=(0.0, 1.0, 0.0))
        case = dataclasses.replace(case, bodies=(body,))
    assert_same_runs(*both(case, tmp_path, monkeypatch))


def test_batches_sample_the_fields_of_each_row(tmp_path, monkeypatch):
    case = loaded_plate()
    case = dataclasses.replace(case, solver=dataclasses.replace(case.solver, t_end=0.06),
                               output=dataclasses.replace(case.output, fields=("velocity", "eps11", "kappa22")))
    a, b = both(case, tmp_path, monkeypatch)
    assert_same_runs(a, b)
    rows = table(a[1] / "fields.csv")
    assert rows.shape == (len(table(a[1] / "points.csv")), 1 + 3 * (3 + 1 + 1))
    assert np.abs(rows[1:, 1:4]).max() > 0.01          # the velocity of a falling plate, m/s
