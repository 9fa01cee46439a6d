"""Case files: bundled cases, defaults, and one clear message per kind of mistake."""

import dataclasses
import math
from pathlib import Path

import pytest
import tomllib

import ancf.case as case

CaseError = case.CaseError

BASE = {
    "plate": "length = 0.4\nwidth = 0.2\nthickness = 0.0004",
    "material": "density = 7554\nE = 189e9\nnu = 0.3",
}


def toml(extra="", **tables):
    """A minimal valid case; keyword tables replace or add [name] bodies, `extra` is appended."""
    body = {**BASE, **tables}
    return "".join(f"[{name}]\n{text}\n\n" for name, text in body.items() if text is not None) + extra


def parse(text):
    return case.parse_case(tomllib.loads(text))


# --------------------------------------------------------------------------- good cases

def test_bundled_cases_load():
    names = dict(case.bundled_cases())
    assert {"free_plate", "loaded_plate"} <= set(names)
    assert all(desc for desc in names.values())

    free = case.load_case("free_plate")
    assert free.plate == case.Plate(0.4, 0.2, 0.0004)
    assert free.material.isotropic and free.material.E11 == free.material.E22 == 189e9
    assert free.material.density == 7554 and free.material.nu12 == 0.3
    assert (free.mesh.n1, free.mesh.n2) == (6, 2)
    assert free.boundaries == (case.Boundary("p1=0", "clamped"),)
    assert free.gravity == (0.0, 0.0, -9.81) and free.bodies == () and free.loads == ()
    assert free.damping.model == "none"
    assert (free.solver.method, free.solver.dt, free.solver.t_end) == ("generalized-alpha", 2e-3, 1.0)
    assert free.output.points == ((0.4, 0.1),)

    loaded = case.load_case("loaded_plate")
    (body,) = loaded.bodies
    assert body == case.Body(0.26, (0.0015, 0.0015, 0.0187), (82.1e-6, 72.9e-6, 149e-6),
                             (0.4, 0.1), "fixed", None, size=(0.057, 0.060, 0.012))
    assert (loaded.damping.model, loaded.damping.alpha1, loaded.damping.alpha2) == ("quadratic", 0.53, 3.61)
    assert (loaded.solver.dt, loaded.solver.t_end) == (2e-3, 2.0)
    assert loaded.output.points == ((0.4, 0.1), (0.4, 0.0), (0.4, 0.2))


def test_load_by_path_and_title(tmp_path):
    f = tmp_path / "my.toml"
    f.write_text("# my case\n" + toml())
    c = case.load_case(f)
    assert c.title == "my case" and c.source == str(f)
    f.write_text('title = "named"\n' + toml())
    assert case.load_case(str(f)).title == "named"


def test_newton_stops_at_a_share_of_the_truncation_error_unless_tol_is_given():
    # Not given, tol is 1e-8 for static solves and the least for fixed steps, whose Newton
    # stops at 0.3 % of each step's truncation error, up to 1e-7; given (1e-8 too), it is kept;
    # under error control it is tol_time / 10.
    s = parse(toml()).solver
    assert s.tol is None and s.static_tol == s.step_tol == 1e-8
    assert s.truncation_share == (case.TRUNCATION_SHARE, case.TRUNCATION_CAP) == (0.003, 1e-7)
    for tol in (1e-8, 1e-10):
        s = parse(toml(solver=f"tol = {tol}")).solver
        assert s.static_tol == s.step_tol == tol and s.truncation_share == (0.0, 0.0)
    s = parse(toml(solver="tol_time = 1e-5")).solver
    assert s.step_tol == pytest.approx(1e-6) and s.static_tol == 1e-8 and s.truncation_share == (0.0, 0.0)
    s = parse(toml(solver="tol_time = 1e-5\ntol = 1e-9")).solver
    assert s.step_tol == 1e-9 and s.truncation_share == (0.0, 0.0)


def test_defaults():
    c = parse(toml())
    m = c.material
    assert m.G12 == pytest.approx(189e9 / 2.6) and m.nu21 == pytest.approx(0.3)
    assert c.mesh == case.Mesh(6, 2)
    assert c.gravity == (0.0, 0.0, -9.81)
    assert c.boundaries == c.loads == c.bodies == ()
    assert c.damping == case.Damping("none")
    assert c.solver == case.Solver("generalized-alpha", 1e-3, 1.0, 0.8, 10, "modified", None, 30, 5)
    assert c.modes == case.Modes(6, "undeformed")
    assert c.output == case.Output(((0.4, 0.1),), 10, True, 1)
    assert c.source == "<dict>" and c.title is None
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.solver.dt = 1.0  # frozen


def test_all_sections():
    c = parse(toml(
        material="density = 1500\nE11 = 100e9\nE22 = 10e9\nG12 = 5e9\nnu12 = 0.3",
        gravity="g = [0, 0, 0]",
        damping='model = "mass-proportional"\nalpha = 0.1',
        solver='method = "hht-alpha"\nnewton = "modified"\ngauss = 4',
        modes='count = 3\nabout = "static"',
        output="points = [[0, 0], [0.2, 0.2]]\nvtk_every = 0\nplot = false\nevery = 5",
        extra='[[boundary]]\nedge = "p2=b"\ntype = "simply-supported"\n'
              '[[load]]\nedge = "p1=a"\nforce_per_length = [0, 0, -1]\n'
              '[[load]]\npoint = [0.4, 0.2]\nforce = [0, 0, -2]\n'
              '[[load]]\npressure = 10\n'
              '[[body]]\nmass = 1\ninertia = [1, 1, 1]\nattach = [0.1, 0.1]\njoint = "revolute"\n'
              'axis = [0, 0, 2]\n'))
    m = c.material
    assert not m.isotropic and m.nu21 == pytest.approx(0.03)
    assert c.gravity == (0.0, 0.0, 0.0)
    assert [ld.kind for ld in c.loads] == ["edge", "point", "pressure"]
    assert c.loads[1] == case.PointLoad((0.4, 0.2), (0.0, 0.0, -2.0))
    assert c.bodies[0].axis == (0.0, 0.0, 1.0) and c.bodies[0].com_offset == (0.0, 0.0, 0.0)
    assert c.damping.alpha == 0.1 and c.solver.newton == "modified" and c.modes.about == "static"
    assert c.output == case.Output(((0.0, 0.0), (0.2, 0.2)), 0, False, 5)


# --------------------------------------------------------------------------- mistakes

# one mistake a row: the table, its body (none: left out) and the message expected
BAD_ROWS = tomllib.loads((Path(__file__).parent / "bad_input.toml").read_text(encoding="utf-8"))["bad"]
BAD = [(toml(**{row["table"]: row.get("body")}), row["message"]) for row in BAD_ROWS]


@pytest.mark.parametrize("text, message", BAD, ids=[m[:40] for _, m in BAD])
def test_bad_input(text, message):
    with pytest.raises(CaseError, match=message):
        parse(text)


def test_file_errors(tmp_path):
    assert issubclass(CaseError, ValueError)
    with pytest.raises(CaseError, match=r"'free_plat' is neither a file nor a bundled case "
                                        r"\(did you mean 'free_plate'\?\); bundled cases: .*loaded_plate"):
        case.load_case("free_plat")
    bad = tmp_path / "bad.toml"
    bad.write_text("[plate\nlength = 1\n")
    with pytest.raises(CaseError, match=r"bad\.toml: not valid TOML"):
        case.load_case(bad)
    bad.write_text(toml(material="density = 7554\nE = 189e9\nnu = 0.5"))
    with pytest.raises(CaseError, match=r"bad\.toml: \[material\] nu = 0\.5: must satisfy"):
        case.load_case(bad)
    with pytest.raises(CaseError, match=r"expected a positive number"):
        case.parse_case({"plate": {"length": math.nan, "width": 1, "thickness": 1}})
