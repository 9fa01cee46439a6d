"""`ancf fit` (issue 9): parameters recovered from synthetic measurements made by ancf itself
with 1 % noise: Table I's α1, α2 from the free plate's decay, E from a strip's."""
import json
from pathlib import Path

import numpy as np
import pytest

import ancf
from ancf.cli import main


def _variant(tmp_path, name, replace, extra="vtk_every = 0\nplot = false\n"):
    text = Path(ancf.load_case(name).source).read_text()
    for old, new in replace:
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / f"{name}_{len(list(tmp_path.iterdir()))}.toml"
    path.write_text(text + extra)
    return path


def _measure(tmp_path, truth, seed):
    """points.csv of the true case with Gaussian noise of 1 % of the oscillation's amplitude."""
    assert main(["run", str(truth), "--out", str(tmp_path / "truth"), "--quiet"]) == 0
    data = np.loadtxt(tmp_path / "truth" / "points.csv", delimiter=",", skiprows=1)
    t, z = data[:, 0], data[:, 3]
    noisy = z + 0.01 * np.abs(z - z.mean()).max() * np.random.default_rng(seed).standard_normal(len(z))
    path = tmp_path / "measured.csv"
    np.savetxt(path, np.c_[t, noisy], delimiter=",", header="time,tip_z", comments="")
    return path


def test_fit_recovers_table_one_drag_from_the_free_plate_decay(tmp_path):
    # free_plate_drag over 6 s on a 4 × 1 mesh (the decay from 7 to 2.5 cm, where the linear
    # and quadratic terms part); the fit starts 25-30 % off.
    short = [("t_end = 8.0", "t_end = 6.0"), ("n1 = 6", "n1 = 4"), ("n2 = 2", "n2 = 1")]
    truth = _variant(tmp_path, "free_plate_drag", short)
    measured = _measure(tmp_path, truth, seed=2)
    start = _variant(tmp_path, "free_plate_drag", short + [("alpha1 = 0.53", "alpha1 = 0.4"),
                                                           ("alpha2 = 3.61", "alpha2 = 2.5")])
    out = tmp_path / "fit"
    assert main(["fit", str(start), "--data", str(measured), "--t", "time", "--column", "tip_z",
                 "--sim-column", "z1", "--params", "damping.alpha1,damping.alpha2", "--out", str(out),
                 "--workers", "2", "--quiet"]) == 0
    fit = json.loads((out / "fit.json").read_text())
    a1, a2 = fit["params"]["damping.alpha1"], fit["params"]["damping.alpha2"]
    assert a1 == pytest.approx(0.53, rel=0.03) and a2 == pytest.approx(3.61, rel=0.03)
    # the standard errors are those of the noise: the truth is within 3 of them
    assert abs(a1 - 0.53) < 3 * fit["stderr"]["damping.alpha1"] < 0.05
    assert abs(a2 - 3.61) < 3 * fit["stderr"]["damping.alpha2"] < 0.3
    # the residual is the noise (1 % of ~8 cm, i.e. ~0.8 mm rms), not a misfit
    assert 0.6e-3 < fit["rms"] < 1.0e-3
    assert fit["n_simulations"] >= 3 * fit["njev"] and (out / "fit.png").stat().st_size > 10_000


def test_fit_recovers_e_within_one_percent_from_a_strip_decay(tmp_path):
    short = [("t_end = 4.0", "t_end = 2.0")]
    truth = _variant(tmp_path, "strip", short, extra="plot = false\n")
    measured = _measure(tmp_path, truth, seed=5)
    start = _variant(tmp_path, "strip", short + [("E = 189e9", "E = 175e9")], extra="plot = false\n")
    out = tmp_path / "fitE"
    assert main(["fit", str(start), "--data", str(measured), "--t", "time", "--column", "tip_z",
                 "--sim-column", "z1", "--params", "material.E", "--window", "0.2,2.0", "--out", str(out),
                 "--workers", "2", "--quiet"]) == 0
    fit = json.loads((out / "fit.json").read_text())
    assert fit["params"]["material.E"] == pytest.approx(189e9, rel=0.01)
    assert fit["window"] == [0.2, 2.0] and fit["samples"] == 451


def test_fit_refuses_bad_input_before_any_run(tmp_path, capsys):
    data = tmp_path / "m.csv"
    data.write_text("t,z1\n0,0\n0.1,0.01\n0.2,0.02\n0.3,0.0\n")
    for args, message in ((["--params", "damping.alpha1"], "the case has no value for it to start from"),
                          (["--params", "material.E", "--column", "q"], "no column 'q' (--column)"),
                          (["--params", "material.E", "--sim-column", "z2"],
                           "--column 'z2': the case's output points give x1, y1, z1")):
        argv = ["fit", "free_plate", "--data", str(data), "--column", "z1", "--out", str(tmp_path / "o"),
                *args]
        if "--column" in args:
            argv.remove("z1")
            argv.remove("--column")
        assert main(argv) == 2
        assert message in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
