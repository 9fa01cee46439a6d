"""Case files: bundled cases, defaults, and one clear message per kind of mistake."""

import dataclasses
import math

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


def test_defaults():
    c = parse(toml())
    m = c.material
    assert m.G12 == pytest.approx(189e9 / 2.6) and m.nu21 == pytest.approx(0.3)
    assert c.mesh == case.Mesh(6, 2)
    assert c.gravity == (0.0, 0.0, -9.81)
    assert c.boundaries == c.loads == c.bodies == ()
    assert c.damping == case.Damping("none")
    assert c.solver == case.Solver("generalized-alpha", 1e-3, 1.0, 0.8, 10, "modified", 1e-8, 30, 5)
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

BAD = [
    # wrong types
    (toml(solver='dt = "abc"'), r"\[solver\] dt = 'abc': expected a positive number"),
    (toml(mesh="n1 = 2.0\nn2 = 2"), r"\[mesh\] n1 = 2\.0: expected an integer ≥ 1"),
    (toml(plate="length = true\nwidth = 0.2\nthickness = 0.0004"),
     r"\[plate\] length = True: expected a positive number"),
    (toml(gravity="g = [0, -9.81]"), r"\[gravity\] g = \[0, -9\.81\]: expected a list of 3 numbers"),
    (toml(output='plot = "yes"'), r"\[output\] plot = 'yes': expected true or false"),
    # unknown keys and tables, missing keys
    (toml(plate="length = 0.4\nwidth = 0.2\nthicknes = 0.0004"),
     r"\[plate\] unknown key 'thicknes' \(did you mean 'thickness'\?\); "
     r"allowed keys: length, width, thickness"),
    (toml(solver="dt = 1e-3\nsteps = 3"), r"\[solver\] unknown key 'steps'.*allowed keys: method, dt, t_end"),
    (toml(extra="[outputs]\nvtk_every = 1\n"),
     r"unknown table \[outputs\] \(did you mean \[output\]\?\); allowed tables: \[plate\], \[material\]"),
    (toml(extra='[[loads]]\npressure = 1\n'), r"unknown table \[\[loads\]\] \(did you mean \[\[load\]\]\?\)"),
    (toml(plate="length = 0.4\nwidth = 0.2"), r"\[plate\] missing required key 'thickness'"),
    (toml(plate=None), r"missing table \[plate\]"),
    (toml(extra='[boundary]\nedge = "p1=0"\ntype = "clamped"\n'), r"write \[\[boundary\]\]"),
    # values out of range
    (toml(plate="length = 0\nwidth = 0.2\nthickness = 0.0004"), r"\[plate\] length = 0: expected a positive number"),
    (toml(plate="length = 0.4\nwidth = -0.2\nthickness = 0.0004"), r"\[plate\] width = -0\.2: expected a positive number"),
    (toml(material="density = 7554\nE = 189e9\nnu = 0.7"), r"\[material\] nu = 0\.7: must satisfy -1 < nu < 0\.5"),
    (toml(material="density = 7554\nE = 189e9\nnu = -1"), r"\[material\] nu = -1: must satisfy -1 < nu < 0\.5"),
    (toml(material="density = 1\nE11 = 1e9\nE22 = 4e9\nG12 = 1e9\nnu12 = 0.6"),
     r"\[material\] nu12 = 0\.6: must satisfy 1 - nu12² E22/E11 > 0"),
    (toml(material="density = 7554\nE = 189e9\nnu = 0.3\nE11 = 1e9"),
     r"\[material\] mixes isotropic keys \(E, nu\) with orthotropic keys \(E11\)"),
    (toml(material="density = 7554\nE = 189e9"), r"\[material\] missing required key 'nu'"),
    (toml(material="density = 1\nE11 = 1e9\nE22 = 4e9\nnu12 = 0.3"), r"\[material\] missing required key 'G12'"),
    (toml(output="points = [[0.5, 0.1]]"),
     r"\[output\] points #1 = \[0\.5, 0\.1\]: point \(0\.5, 0\.1\) is outside the plate; "
     r"need 0 ≤ p1 ≤ 0\.4 and 0 ≤ p2 ≤ 0\.2"),
    (toml(extra="[[body]]\nmass = 1\ninertia = [1, 1, 1]\nattach = [0.2, -0.01]\n"),
     r"\[\[body\]\] #1 attach = \[0\.2, -0\.01\]: point .* outside the plate"),
    (toml(extra="[[load]]\npoint = [1, 1]\nforce = [0, 0, 1]\n"), r"\[\[load\]\] #1 point = \[1, 1\]: .*outside"),
    (toml(extra='[[boundary]]\nedge = "p1=L"\ntype = "clamped"\n'),
     r"\[\[boundary\]\] #1 edge = 'p1=L': expected one of 'p1=0', 'p1=a', 'p2=0', 'p2=b'"),
    (toml(extra='[[load]]\nedge = "x=0"\nforce_per_length = [0, 0, 1]\n'), r"\[\[load\]\] #1 edge = 'x=0': expected one of"),
    (toml(extra='[[boundary]]\nedge = "p1=0"\ntype = "pinned"\n'), r"type = 'pinned': expected one of 'clamped', 'simply-supported'"),
    (toml(extra='[[boundary]]\nedge = "p1=0"\ntype = "clamped"\n[[boundary]]\nedge = "p1=0"\ntype = "simply-supported"\n'),
     r"\[\[boundary\]\] #2 edge = 'p1=0': edge 'p1=0' already has a boundary condition in \[\[boundary\]\] #1"),
    # solver
    (toml(solver="dt = 0"), r"\[solver\] dt = 0: expected a positive number"),
    (toml(solver="dt = -1e-3"), r"\[solver\] dt = -0\.001: expected a positive number"),
    (toml(solver="dt = 1e-2\nt_end = 1e-3"), r"\[solver\] t_end = 0\.001: must be ≥ dt = 0\.01"),
    (toml(solver='method = "newmark"'), r"\[solver\] method = 'newmark': expected one of 'generalized-alpha', 'hht-alpha'"),
    (toml(solver="rho_inf = 1.5"), r"\[solver\] rho_inf = 1\.5: expected a number in \[0, 1\]"),
    (toml(solver="gauss = 11"), r"\[solver\] gauss = 11: expected an integer from 2 to 10"),
    # damping
    (toml(damping='model = "viscous"'),
     r"\[damping\] model = 'viscous': expected one of 'none', 'mass-proportional', 'quadratic', 'quadratic-mass'"),
    (toml(damping='model = "quadratic"\nalpha1 = 0.5\nalpha2 = 1\nbeta1 = 0.1'),
     r"\[damping\] beta1 = 0\.1: beta1 belongs to model 'quadratic-mass', but model = 'quadratic' "
     r"\(which takes alpha1, alpha2\)"),
    (toml(damping="alpha = 0.1"), r"\[damping\] alpha = 0\.1: alpha belongs to model 'mass-proportional', but model = 'none'"),
    (toml(damping='model = "quadratic"\nalpha1 = 0.5'), r"\[damping\] missing required key 'alpha2'"),
    (toml(damping='model = "mass-proportional"\nalpha = -1'), r"\[damping\] alpha = -1: expected a number ≥ 0"),
    # loads and bodies
    (toml(extra="[[load]]\npressure = 1\npoint = [0.1, 0.1]\nforce = [0, 0, 1]\n"),
     r"\[\[load\]\] #1 mixes a point force \(point, force\) and a surface pressure \(pressure\); "
     r"each \[\[load\]\] is exactly one of: edge \+ force_per_length, point \+ force, or pressure"),
    (toml(extra="[[load]]\npoint = [0.1, 0.1]\n"), r"\[\[load\]\] #1 missing required key 'force'"),
    (toml(extra="[[body]]\nmass = 1\ninertia = [1, 0, 1]\nattach = [0.1, 0.1]\n"),
     r"\[\[body\]\] #1 inertia = \[1, 0, 1\]: expected 3 positive principal moments"),
    (toml(extra='[[body]]\nmass = 1\ninertia = [1, 1, 1]\nattach = [0.1, 0.1]\njoint = "revolute"\naxis = [0, 0, 0]\n'),
     r"\[\[body\]\] #1 axis = \[0, 0, 0\]: expected a non-zero vector"),
    (toml(extra="[[body]]\nmass = 1\ninertia = [1, 1, 1]\nattach = [0.1, 0.1]\naxis = [0, 1, 0]\n"),
     r"axis is only used with joint = 'revolute'"),
    (toml(extra='[[body]]\nmass = 1\ninertia = [1, 1, 1]\nattach = [0.1, 0.1]\norientation = "quaternion"\n'),
     r"\[\[body\]\] #1 orientation = 'quaternion'.*euler-parameters.*cardan"),
]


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
