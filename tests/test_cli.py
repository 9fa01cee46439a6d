"""The command line and the output contract of DESIGN.md section 5."""
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ancf.case import load_case
from ancf.cli import main
from ancf.model import PlateModel
from ancf.solvers import solve_static

# The environment of a command whose standard output is block-buffered into a pipe, as a
# user's is (this machine's sets PYTHONUNBUFFERED).
BUFFERED = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}


@pytest.fixture(scope="module", params=["main", "command"])
def free_plate_run(tmp_path_factory, request):
    # Run in this process, and by the command, whose exit skips the interpreter's teardown
    # (ancf.cli.console): its files must be as whole.
    out = tmp_path_factory.mktemp("run")
    args = ["run", "free_plate", "--out", str(out), "--quiet"]
    if request.param == "main":
        assert main(args) == 0
    else:
        done = subprocess.run([sys.executable, "-m", "ancf.cli", *args], capture_output=True, text=True,
                              timeout=600)
        assert done.returncode == 0, done.stderr
    return out


def test_run_writes_the_summary_and_points_csv(free_plate_run):
    out = free_plate_run
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "ok" and s["steps"] == 500 and s["wall_time_s"] > 0
    (point,) = s["points"]
    assert point["p"] == [0.4, 0.1]
    assert np.allclose(np.array(point["position"]) - [0.4, 0.1, 0.0], point["displacement"], atol=1e-15)
    rows = list(csv.reader(Path(out / "points.csv").read_text().splitlines()))
    assert rows[0] == ["t", "x1", "y1", "z1"] and len(rows) == 502
    assert abs(float(rows[-1][0]) - 1.0) < 1e-12
    assert np.allclose([float(v) for v in rows[-1][1:]], point["position"], rtol=0, atol=1e-11)
    assert (out / "displacements.png").stat().st_size > 10_000 and (out / "trajectory.png").is_file()
    assert (out / "plate.pvd").is_file() and len(list((out / "vtk").glob("*.vtu"))) == 51


def test_free_plate_drops_to_twice_its_static_deflection_at_most(free_plate_run):
    # A dead load applied at once: a linear plate would overshoot to exactly twice the static
    # deflection; membrane stiffening keeps the large-deflection plate a little below that.
    z = np.array([float(r[3]) for r in list(csv.reader(Path(free_plate_run / "points.csv").read_text().splitlines()))[1:]])
    case = load_case("free_plate")
    model = PlateModel.from_case(case)
    static = (model.point_matrix([(0.4, 0.1)]) @ model.full(solve_static(model).u))[2]
    assert 1.8 < z.min() / static < 2.0
    energies = list(csv.reader(Path(free_plate_run / "energies.csv").read_text().splitlines()))
    strain = max(float(r[2]) for r in energies[1:])
    assert all(abs(float(r[5])) < 1e-3 * strain for r in energies[1:])   # ρ∞ = 0.8 dissipates little


def test_static_and_modes_commands(tmp_path):
    assert main(["static", "free_plate", "--out", str(tmp_path / "s"), "--quiet"]) == 0
    s = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert s["points"][0]["displacement"][2] < -0.05 and s["load_steps"] == 10
    assert main(["modes", "free_plate", "--out", str(tmp_path / "m"), "--quiet"]) == 0
    m = json.loads((tmp_path / "m" / "summary.json").read_text())
    f = m["frequencies_hz"]
    assert len(f) == 6 and f == sorted(f) and 2.02 < f[0] < 2.12     # between beam and plate strip
    assert m["points"][0]["displacement"] == [0.0, 0.0, 0.0]


def test_cases_lists_the_bundled_cases(capsys):
    assert main(["cases"]) == 0
    text = capsys.readouterr().out
    assert "free_plate" in text and "loaded_plate" in text




def test_the_command_runs_the_exit_handlers_flushes_and_gives_the_exit_code(tmp_path):
    # ancf.cli.console ends the process without the interpreter's teardown: what an exit
    # does that matters must still be done.
    marker = tmp_path / "handler"
    code = ("import atexit, pathlib, sys, ancf.cli\n"
            f"atexit.register(pathlib.Path({str(marker)!r}).write_text, 'ran')\n"
            "ancf.cli.console(sys.argv[1:])\n")

    def command(*args):
        marker.unlink(missing_ok=True)
        done = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=120,
                              env=BUFFERED)
        assert marker.read_text() == "ran"
        return done
    done = command("cases")                 # stdout is a pipe: block-buffered until flushed
    assert done.returncode == 0 and done.stdout.splitlines()[-1].startswith("strip")
    done = command("run", "no_such_case")
    assert done.returncode == 2 and "'no_such_case' is neither a file nor a bundled case" in done.stderr
    done = command("run", "--no-such-option")
    assert done.returncode == 2 and "unrecognized arguments: --no-such-option" in done.stderr


def test_the_command_says_when_its_output_cannot_be_written(tmp_path):
    # Python's own exit gives 120 when the standard output cannot be flushed, and 0 when it
    # was closed before the start: so does ancf.cli.console.
    command = f"{sys.executable} -m ancf.cli cases"
    full = subprocess.run(f"{command} > /dev/full", shell=True, capture_output=True, text=True, env=BUFFERED,
                          timeout=120)
    assert full.returncode == 120 and "the standard output could not be written" in full.stderr
    closed = subprocess.run(f"{command} >&-", shell=True, capture_output=True, text=True, env=BUFFERED,
                            timeout=120)
    assert closed.returncode == 0 and closed.stderr == ""


def test_a_users_matplotlibrc_layout_leaves_the_figures_as_they_are():
    # ancf.output.save_figure drops the layout engine after tight_layout; a matplotlibrc that
    # asks for a layout by default must not bring one back at savefig.
    import io
    import warnings

    import matplotlib

    from ancf.output import component_plot
    t = np.linspace(0.0, 1.0, 50)

    def png(rc):
        buf = io.BytesIO()
        with matplotlib.rc_context(rc), warnings.catch_warnings():
            warnings.simplefilter("ignore")     # (constrained: "the figure layout has changed to tight")
            component_plot(buf, [("p = (0.4, 0.1)", t, np.c_[t, t ** 2, np.sin(t)])], "u{} (m)", "title")
        return buf.getvalue()
    plain = png({})
    assert png({"figure.autolayout": True}) == plain
    assert png({"figure.constrained_layout.use": True}) == plain


def test_a_bad_case_gets_one_message_and_no_work(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(Path(load_case("free_plate").source).read_text().replace("nu = 0.3", "nu = 0.7"))
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "[material] nu = 0.7: must satisfy -1 < nu < 0.5" in err
    assert not (tmp_path / "o").exists()


def test_a_diverging_run_says_where_and_keeps_its_output(tmp_path, capsys):
    path = tmp_path / "diverge.toml"
    text = Path(load_case("free_plate").source).read_text()
    path.write_text(text.replace("t_end = 1.0", "t_end = 1.0\nmax_iter = 1\ntol = 1e-15"))
    out = tmp_path / "o"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "Newton did not converge in step t = 0" in err and "try a smaller [solver] dt" in err
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "failed" and "residual" in s["error"]
    rows = list(csv.reader(Path(out / "points.csv").read_text().splitlines()))
    assert rows[0][0] == "t" and rows[1][0] == "0"


def test_loaded_plate_runs_with_its_weight(tmp_path):
    path = tmp_path / "loaded.toml"
    path.write_text(Path(load_case("loaded_plate").source).read_text().replace("t_end = 2.0", "t_end = 0.2"))
    out = tmp_path / "o"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    (body,) = s["bodies"]
    assert s["status"] == "ok" and body["joint"] == "fixed" and body["displacement"][2] < -0.05
    rows = list(csv.reader(Path(out / "bodies.csv").read_text().splitlines()))
    assert rows[0] == ["t", "x1", "y1", "z1"] and len(rows) == 102
    e = s["energies"]
    assert e["dissipated"] > 0 and abs(e["total"]) < 1e-3 * e["strain"]


def test_static_and_modes_of_the_loaded_plate(tmp_path):
    assert main(["static", "loaded_plate", "--out", str(tmp_path / "s"), "--quiet"]) == 0
    s = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert s["bodies"][0]["displacement"][2] < -0.2 and s["points"][0]["displacement"][2] < -0.2
    assert main(["modes", "loaded_plate", "--out", str(tmp_path / "m"), "--quiet"]) == 0
    f = json.loads((tmp_path / "m" / "summary.json").read_text())["frequencies_hz"]
    # The weight brings the plate's 2.07 Hz down; about the loaded equilibrium it is the
    # frequency of the run's swing (period 0.87 s, 1.15 Hz).
    assert 1.1 < f[0] < 1.25


def test_convergence_runs_each_mesh_and_plots(tmp_path):
    path = tmp_path / "short.toml"
    path.write_text(Path(load_case("free_plate").source).read_text().replace("t_end = 1.0", "t_end = 0.02"))
    out = tmp_path / "c"
    assert main(["convergence", str(path), "--meshes", "2x1,4x1", "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert [m["mesh"] for m in s["meshes"]] == ["2x1", "4x1"]
    assert (out / "2x1" / "points.csv").is_file() and (out / "convergence.png").stat().st_size > 10_000
    for m in s["meshes"]:
        own = json.loads((out / m["mesh"] / "summary.json").read_text())
        assert m["points"] == own["points"] and own["steps"] == 10


def test_fit_commands(tmp_path, capsys):
    from scipy.integrate import solve_ivp
    w0, b1, b2 = 2 * np.pi * 2.0, 0.17, 0.85
    t = np.linspace(0, 20, 20001)
    sol = solve_ivp(lambda t, y: [y[1], -w0**2 * y[0] - b1 * y[1] - b2 * y[1] * abs(y[1])], (0, 20),
                    [0.1, 0.0], t_eval=t, rtol=1e-10, atol=1e-12, method="DOP853")
    path = tmp_path / "decay.csv"
    np.savetxt(path, np.c_[sol.t, sol.y[0]], delimiter=",", header="t,z1", comments="")
    assert main(["fit-damping", str(path), "--mu", "3.02"]) == 0
    text = capsys.readouterr().out
    beta1 = float(text.split("beta1 = ")[1].split()[0])
    beta2 = float(text.split("beta2 = ")[1].split()[0])
    assert abs(beta1 / b1 - 1) < 0.03 and abs(beta2 / b2 - 1) < 0.05 and "alpha2 = " in text
    assert main(["fit-damping", str(path), "--column", "w"]) == 2
    assert "needs columns 't' and 'w'" in capsys.readouterr().err
    assert main(["fit-modulus", "--frequency", "2.02", "--length", "0.4", "--thickness", "4e-4",
                 "--density", "7554"]) == 0
    assert "(189 GPa)" in capsys.readouterr().out


def test_failed_static_and_modes_leave_a_summary(tmp_path):
    path = tmp_path / "bad.toml"
    text = Path(load_case("free_plate").source).read_text()
    path.write_text(text.replace("t_end = 1.0", "t_end = 1.0\nmax_iter = 1\ntol = 1e-15\nload_steps = 1"))
    assert main(["static", str(path), "--out", str(tmp_path / "s"), "--quiet"]) == 1
    s = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert s["status"] == "failed" and "static: Newton did not converge" in s["error"]
    path.write_text(text.replace("[output]", "[modes]\ncount = 100000\n\n[output]"))
    assert main(["modes", str(path), "--out", str(tmp_path / "m"), "--quiet"]) == 1
    s = json.loads((tmp_path / "m" / "summary.json").read_text())
    assert "[modes] count = 100000: the model has only 216 degrees of freedom" in s["error"]


def test_papers_damping_chain_predicts_the_plates_decay(tmp_path, capsys):
    # The plate with Table I's air drag (Q_d = S̄ᵀ f per element) against the paper's
    # one-d.o.f. reduction: β1 = α1/μ, β2 = 0.74 α2/μ (eq. 36) in the Van der Pol amplitude
    # law must predict the tip's peaks, here from 7 cm down to about 1.4 cm.
    from ancf.identify import peaks, van_der_pol_amplitude
    path = tmp_path / "drag.toml"
    path.write_text(Path(load_case("free_plate_drag").source).read_text().replace("t_end = 8.0", "t_end = 6.0"))
    out = tmp_path / "o"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    data = np.loadtxt(out / "points.csv", delimiter=",", skiprows=1)
    tp, A = peaks(data[:, 0], data[:, 3])
    omega0 = np.pi / np.mean(np.diff(tp))
    mu = 7554 * 4e-4
    predicted = van_der_pol_amplitude(tp - tp[0], A[0], omega0, 0.53 / mu, 876 / 1183 * 3.61 / mu)
    assert A[-1] < 0.3 * A[0] and np.abs(predicted / A - 1).max() < 0.1
    # and the fit recovers a law that follows the decay closely
    assert main(["fit-damping", str(out / "points.csv"), "--mu", str(mu)]) == 0
    text = capsys.readouterr().out
    assert float(text.split("rms misfit ")[1].split(")")[0]) < 0.02 * A[0]
