"""Fields on the VTK frames against closed forms, the bodies' block, fields.csv, `ancf animate`."""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import meshio
import numpy as np
import pytest
import tomllib

import ancf.output
import ancf.workers
from ancf.animate import AnimateError, animate, read_series
from ancf.case import CaseError, load_case, parse_case
from ancf.cli import main
from ancf.model import PlateModel
from ancf.output import VTKSeries

A, B, H, E, NU, RHO = 0.4, 0.2, 4e-4, 189e9, 0.3, 7554.0
# An orthotropic material too, so that D11, D22, D12 and D¹¹₂₂ cannot be swapped unseen.
MATERIALS = {"isotropic": (E, E, E / (2 * (1 + NU)), NU), "orthotropic": (150e9, 60e9, 20e9, 0.25)}


def rigidities(E11, E22, G12, nu12):
    """Kirchhoff plate rigidities written out here (DESIGN.md section 2), not the kernel's."""
    nu21 = nu12 * E22 / E11
    D11, D22 = E11 * H**3 / (12 * (1 - nu12 * nu21)), E22 * H**3 / (12 * (1 - nu12 * nu21))
    return D11, D22, G12 * H**3 / 6, (D11 * nu21 + D22 * nu12) / 2


def plate(material, n1=8, n2=2):
    E11, E22, G12, nu12 = MATERIALS[material]
    return PlateModel(A, B, H, n1, n2, RHO, E11, E22, G12, nu12)


def nodal(model, r, r1, r2, r12=lambda p1, p2: np.zeros(3)):
    """Global coordinates from exact nodal values r, r_,1, r_,2, r_,12 (functions of p1, p2)."""
    mesh = model.mesh
    x = np.empty((mesh.n1 + 1, mesh.n2 + 1, 4, 3))
    for i, p1 in enumerate(np.linspace(0, mesh.a, mesh.n1 + 1)):
        for j, p2 in enumerate(np.linspace(0, mesh.b, mesh.n2 + 1)):
            x[i, j] = [f(p1, p2) for f in (r, r1, r2, r12)]
    return x.ravel()


def frame(tmp_path, model, x, v=None):
    """Write one frame and read it back with meshio: (material points, point data)."""
    series = VTKSeries(tmp_path, model)
    series.write(0.0, x, v)
    series.close()          # frames are written by a thread: close waits for them
    points, _ = model.surface_grid(4)
    return np.array(points), meshio.read(tmp_path / "vtk" / "plate_00000.vtu").point_data


def von_mises(s11, s22, s12=0.0):
    return np.sqrt(s11**2 - s11 * s22 + s22**2 + 3 * s12**2)


@pytest.mark.parametrize("material", MATERIALS)
@pytest.mark.parametrize("axis", [1, 2])
def test_cylinder_has_curvature_one_over_R_and_moment_D_over_R(tmp_path, material, axis):
    R = 0.5
    model = plate(material)
    if axis == 1:   # bent along p1: r = (R sin(p1/R), p2, R(1 − cos(p1/R)))
        x = nodal(model, lambda p1, p2: [R * np.sin(p1 / R), p2, R * (1 - np.cos(p1 / R))],
                  lambda p1, p2: [np.cos(p1 / R), 0, np.sin(p1 / R)], lambda p1, p2: [0, 1, 0])
        l = model.mesh.da
    else:
        x = nodal(model, lambda p1, p2: [p1, R * np.sin(p2 / R), R * (1 - np.cos(p2 / R))],
                  lambda p1, p2: [1, 0, 0], lambda p1, p2: [0, np.cos(p2 / R), np.sin(p2 / R)])
        l = model.mesh.db
    p, f = frame(tmp_path, model, x)
    D11, D22, D12, D1122 = rigidities(*MATERIALS[material])
    bent, other = (("11", "22") if axis == 1 else ("22", "11"))
    # Cubic Hermite interpolation of the circle: r_,ii is off by at most l²/12 max|r⁗| =
    # l²/(12 R³) (reached at the nodes, along n), r_,i by l³/(72√3 R³); 5 % above those.
    tol_k, tol_e = 1.05 * l**2 / (12 * R**2), 1.05 * l**3 / (72 * np.sqrt(3) * R**3)
    assert np.abs(f["kappa" + bent] * R - 1).max() < tol_k
    assert np.abs(f["kappa" + bent] * R - 1).max() > 0.5 * tol_k      # the bound is what limits it
    assert np.abs(f["kappa" + other]).max() < 1e-12 and np.abs(f["kappa12"]).max() < 1e-12
    D_bent = D11 if axis == 1 else D22
    assert np.abs(f["M" + bent] / (D_bent / R) - 1).max() < tol_k
    assert np.abs(f["M" + other] / (D1122 / R) - 1).max() < tol_k
    assert np.abs(f["M12"]).max() < 1e-12 * D11 / R
    # Between nodes the interpolated slopes stretch a little; at the nodes they are exact.
    nodes = at_nodes(model, p)
    for c in ("11", "22", "12"):
        assert np.abs(f["eps" + c]).max() < tol_e and np.abs(f["eps" + c][nodes]).max() < 1e-14
        assert np.abs(f["N" + c][nodes]).max() < 1e-14 * 12 / H**2 * D11
    # The surface stress at the nodes: ∓6M/h² on both faces, M = D/R.
    sigma = 6 / H**2 * von_mises(D_bent / R, D1122 / R)
    for face in ("von_mises_top", "von_mises_bottom"):
        assert np.abs(f[face][nodes] / sigma - 1).max() < tol_k


def at_nodes(model, points):
    """Which sample points are nodes of the mesh."""
    i, j = points[:, 0] / model.mesh.da, points[:, 1] / model.mesh.db
    return np.isclose(i, np.round(i), rtol=0, atol=1e-9) & np.isclose(j, np.round(j), rtol=0, atol=1e-9)


def test_stretched_cylinder_puts_the_top_surface_on_the_side_of_n(tmp_path):
    # r = (R sin(λp1/R), p2, R(1 − cos(λp1/R))): ε11 = (λ² − 1)/2 and r_,11·n = λ³/R, so
    # κ11 = 1/R with the paper's |n|³ and λ²/R with the unit normal. The top face (n's side,
    # the inside of the bend) carries N/h − 6M/h², the bottom N/h + 6M/h².
    from ancf.generated.plate_kernels import CURVATURE_NORMALIZATION
    R, lam = 0.5, 1.0005
    model = PlateModel(A, B, H, 8, 2, RHO, E, nu12=0.0)
    x = nodal(model, lambda p1, p2: [R * np.sin(lam * p1 / R), p2, R * (1 - np.cos(lam * p1 / R))],
              lambda p1, p2: [lam * np.cos(lam * p1 / R), 0, lam * np.sin(lam * p1 / R)], lambda p1,
              p2: [0, 1, 0])
    p, f = frame(tmp_path, model, x)
    nodes = at_nodes(model, p)
    kappa = 1 / R if CURVATURE_NORMALIZATION == "cubed" else lam**2 / R
    tol_k = 1.05 * (lam * model.mesh.da) ** 2 / (12 * R**2)
    assert np.abs(f["kappa11"][nodes] / kappa - 1).max() < tol_k
    assert np.allclose(f["eps11"][nodes], (lam**2 - 1) / 2, rtol=1e-9, atol=0)
    N, M = E * H * (lam**2 - 1) / 2, E * H**3 / 12 * kappa
    # Only the bending part carries the curvature's interpolation error, tol_k · 6M/h².
    for face, sign in (("von_mises_top", -1), ("von_mises_bottom", 1)):
        assert np.abs(f[face][nodes] - abs(N / H + sign * 6 * M / H**2)).max() < tol_k * 6 * M / H**2


def test_isotropic_cylinder_surface_stress_is_6M_over_h2_at_nu_0(tmp_path):
    R = 0.5
    model = PlateModel(A, B, H, 8, 2, RHO, E, nu12=0.0)
    x = nodal(model, lambda p1, p2: [R * np.sin(p1 / R), p2, R * (1 - np.cos(p1 / R))],
              lambda p1, p2: [np.cos(p1 / R), 0, np.sin(p1 / R)], lambda p1, p2: [0, 1, 0])
    p, f = frame(tmp_path, model, x)
    M = E * H**3 / 12 / R
    assert np.abs(f["M22"]).max() < 1e-12 * M
    nodes = at_nodes(model, p)
    for face in ("von_mises_top", "von_mises_bottom"):
        assert np.abs(f[face][nodes] / (6 * M / H**2) - 1).max() < 1.05 * model.mesh.da**2 / (12 * R**2)


@pytest.mark.parametrize("material", MATERIALS)
def test_twisted_plate_has_the_twisting_moment_D12_kappa12_everywhere(tmp_path, material):
    # r = (p1, p2, k p1 p2) is bicubic, so the element holds it exactly: n = (−k p2, −k p1, 1),
    # κ12 = k/|n|³ (|n| with the unit normal), κ11 = κ22 = 0, ε = k² (p2², p1², p1 p2)/2.
    from ancf.generated.plate_kernels import CURVATURE_NORMALIZATION
    k = 2.0
    model = plate(material, 4, 2)
    x = nodal(model, lambda p1, p2: [p1, p2, k * p1 * p2], lambda p1, p2: [1, 0, k * p2],
              lambda p1, p2: [0, 1, k * p1], lambda p1, p2: [0, 0, k])
    p, f = frame(tmp_path, model, x)
    p1, p2 = p[:, 0], p[:, 1]
    nn = 1 + k**2 * (p1**2 + p2**2)
    k12 = k / nn**1.5 if CURVATURE_NORMALIZATION == "cubed" else k / np.sqrt(nn)
    D11, D22, D12, D1122 = rigidities(*MATERIALS[material])
    assert np.allclose(f["kappa12"], k12, rtol=1e-12, atol=0)
    assert np.abs(f["kappa11"]).max() < 1e-12 and np.abs(f["kappa22"]).max() < 1e-12
    assert np.allclose(f["M12"], D12 * k12, rtol=1e-12, atol=0)
    eps = k**2 * np.column_stack([p2**2, p1**2, p1 * p2]) / 2
    for c, col in (("11", 0), ("22", 1), ("12", 2)):
        assert np.allclose(f["eps" + c], eps[:, col], rtol=1e-12, atol=1e-15)
    N = 12 / H**2 * np.column_stack([D11 * eps[:, 0] + D1122 * eps[:, 1], D1122 * eps[:, 0] + D22 * eps[:, 1],
                                     D12 * eps[:, 2]])
    for face, sign in (("von_mises_top", -1), ("von_mises_bottom", 1)):
        want = von_mises(N[:, 0] / H, N[:, 1] / H, N[:, 2] / H + sign * 6 * D12 * k12 / H**2)
        assert np.allclose(f[face], want, rtol=1e-9, atol=0)


@pytest.mark.parametrize("material", MATERIALS)
def test_uniform_stretch_and_shear_give_green_strain_and_membrane_forces(tmp_path, material):
    lam, gamma = 1.01, 0.004
    model = plate(material, 4, 2)
    # r = (λ p1 + γ p2, p2, 0): linear, so the element holds it exactly.
    x = nodal(model, lambda p1, p2: [lam * p1 + gamma * p2, p2, 0], lambda p1, p2: [lam, 0, 0],
              lambda p1, p2: [gamma, 1, 0])
    _, f = frame(tmp_path, model, x)
    e11, e22, e12 = (lam**2 - 1) / 2, gamma**2 / 2, lam * gamma / 2
    for name, want in (("eps11", e11), ("eps22", e22), ("eps12", e12)):
        assert np.allclose(f[name], want, rtol=1e-12, atol=1e-15)   # |r_,i|² − 1 loses ~1e-16
    E11, E22, G12, nu12 = MATERIALS[material]
    nu21 = nu12 * E22 / E11
    # Plane stress: σ11 = (E11 ε11 + E11 ν21 ε22)/(1 − ν12ν21), σ12 = 2 G12 ε12 (tensor shear).
    s11 = (E11 * e11 + E11 * nu21 * e22) / (1 - nu12 * nu21)
    s22 = (E22 * e22 + E22 * nu12 * e11) / (1 - nu12 * nu21)
    s12 = 2 * G12 * e12
    for name, want in (("N11", s11 * H), ("N22", s22 * H), ("N12", s12 * H)):
        assert np.allclose(f[name], want, rtol=1e-9, atol=0)
    for name in ("kappa11", "kappa22", "kappa12", "M11", "M22", "M12"):
        assert np.abs(f[name]).max() < 1e-12
    for face in ("von_mises_top", "von_mises_bottom"):
        assert np.allclose(f[face], von_mises(s11, s22, s12), rtol=1e-9, atol=0)


def test_rigid_motion_has_no_strain_and_its_velocity(tmp_path):
    model = plate("isotropic", 4, 2)
    c, (ax, angle) = np.array([0.1, -0.2, 0.3]), (np.array([1.0, 2.0, 2.0]) / 3, 0.9)
    K = np.cross(np.eye(3), ax)
    Q = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K     # Rodrigues
    x = nodal(model, lambda p1, p2: c + Q @ [p1, p2, 0], lambda p1, p2: Q[:, 0], lambda p1, p2: Q[:, 1])
    # Velocity of a spin ω about c: ṙ = ω × (r − c) at every nodal vector (slopes: ω × r_,i).
    w = np.array([0.3, -1.0, 2.0])
    v = nodal(model, lambda p1, p2: np.cross(w, Q @ [p1, p2, 0]), lambda p1, p2: np.cross(w, Q[:, 0]),
              lambda p1, p2: np.cross(w, Q[:, 1]))
    p, f = frame(tmp_path, model, x, v)
    r0 = np.column_stack([p, np.zeros(len(p))])
    assert np.allclose(f["displacement"], c + r0 @ Q.T - r0, rtol=0, atol=1e-14)
    assert np.allclose(f["velocity"], np.cross(w, r0 @ Q.T), rtol=0, atol=1e-14)
    for name in ("eps11", "eps22", "eps12", "kappa11", "kappa22", "kappa12"):
        assert np.abs(f[name]).max() < 1e-13
    assert np.abs(f["von_mises_top"]).max() < 1e-13 * E


# ------------------------------------------------------------------ a short loaded-plate run

SIZE = [0.057, 0.060, 0.012]
FIELDS = ["velocity", "eps11", "kappa11", "M11", "von_mises_top"]


@pytest.fixture(scope="module")
def loaded_run(tmp_path_factory):
    """The bundled loaded plate for 0.1 s (50 steps), a frame every 10 steps (0.02 s)."""
    out = tmp_path_factory.mktemp("loaded")
    text = (Path(__file__).resolve().parents[1] / "cases" / "loaded_plate.toml").read_text()
    text = text.replace("t_end = 2.0", "t_end = 0.1").replace(
        "[output]\n", f'[output]\nvtk_every = 10\nfields = {FIELDS!r}\n'.replace("'", '"'))
    path = out / "case.toml"
    path.write_text(text)
    assert main(["run", str(path), "--out", str(out / "run"), "--quiet"]) == 0
    return out / "run"


def rows(path):
    data = list(csv.reader(Path(path).read_text().splitlines()))
    return data[0], np.array(data[1:], dtype=float)


def test_the_bundled_weight_has_a_box_and_every_frame_follows_bodies_csv(loaded_run):
    assert load_case("loaded_plate").bodies[0].size == tuple(SIZE)
    frames = read_series(loaded_run)
    assert len(frames) == 6 and np.allclose([t for t, _, _ in frames], np.arange(6) * 0.02, atol=1e-12)
    header, bodies = rows(loaded_run / "bodies.csv")
    assert header == ["t", "x1", "y1", "z1"]
    moved = 0.0
    for t, _, block in frames:
        (row,) = bodies[np.abs(bodies[:, 0] - t) < 1e-9]
        origin = block.points[(block.point_data["body"] == 1) & (block.point_data["axis"] == 0)][0]
        assert np.array_equal(origin, block.points[0])
        assert np.allclose(origin, row[1:], rtol=0, atol=1e-11)
        e = np.stack([block.point_data[k][0] for k in ("e1", "e2", "e3")], axis=1)
        assert np.allclose(e.T @ e, np.eye(3), atol=1e-9) and np.linalg.det(e) > 0
        (box,) = block.cells_dict["hexahedron"]
        corners = block.points[box]
        assert np.allclose(corners.mean(axis=0), origin, atol=1e-12)
        # The box's edges are the case's size along the body axes.
        local = (corners - origin) @ e
        assert np.allclose(np.abs(local), np.array(SIZE) / 2, atol=1e-12)
        moved = max(moved, np.linalg.norm(row[1:] - bodies[0, 1:]))
    assert moved > 0.01       # the weight has fallen: the test follows a moving body


def test_fields_csv_holds_the_chosen_fields_at_the_points_and_matches_the_frames(loaded_run):
    header, data = rows(loaded_run / "fields.csv")
    cols = ["velocity_x", "velocity_y", "velocity_z", "eps11", "kappa11", "M11", "von_mises_top"]
    assert header == ["t"] + [f"{c}_{i}" for i in (1, 2, 3) for c in cols]
    _, points = rows(loaded_run / "points.csv")
    assert len(data) == len(points) == 51 and np.array_equal(data[:, 0], points[:, 0])
    # Output point 1, (0.4, 0.1), is a sample point of the frames: the same numbers there.
    model = PlateModel.from_case(load_case("loaded_plate"))
    grid, _ = model.surface_grid(4)
    k = grid.index((0.4, 0.1))
    for t, mesh, _ in read_series(loaded_run):
        (row,) = data[np.abs(data[:, 0] - t) < 1e-9]
        for name in ("eps11", "kappa11", "M11", "von_mises_top"):
            assert np.isclose(row[header.index(f"{name}_1")], mesh.point_data[name][k], rtol=1e-10,
                              atol=1e-300)
        assert np.allclose(row[1:4], mesh.point_data["velocity"][k], rtol=1e-10, atol=1e-15)
    # The velocity is the displacement's rate: a central difference of points.csv agrees to
    # O(dt²) of a 0.1 s swing, 1 % of the largest speed here.
    vz, z, t = data[:, header.index("velocity_z_1")], points[:, 3], points[:, 0]
    fd = (z[2:] - z[:-2]) / (t[2:] - t[:-2])
    assert np.abs(fd - vz[1:-1]).max() < 0.01 * np.abs(vz).max() and np.abs(vz).max() > 0.1


def test_animate_writes_one_gif_frame_per_vtk_frame(loaded_run, tmp_path):
    from PIL import Image, ImageStat
    for view in ("iso", "side"):
        out = tmp_path / f"{view}.gif"
        assert main(["animate", str(loaded_run), "--field", "von_mises_top", "--view", view,
                     "--out", str(out), "--quiet"]) == 0
        im = Image.open(out)
        assert im.n_frames == 6
        assert im.info["duration"] == 20                 # the frames' 0.02 s spacing
        im.seek(5)
        grey = ImageStat.Stat(im.convert("L"))
        assert grey.stddev[0] > 20                       # not blank: plate, colour bar, text
    # The default: DIR/animation.gif, coloured by the displacement.
    assert animate(loaded_run, progress=False) == loaded_run / "animation.gif"


def test_animate_names_the_fields_it_has_and_needs_ffmpeg_for_mp4(loaded_run, tmp_path):
    with pytest.raises(AnimateError, match=r"--field 'stress': the frames have M11, .*displacement_x"):
        animate(loaded_run, field="stress", progress=False)
    with pytest.raises(AnimateError, match=r"plate.pvd not found"):
        animate(tmp_path, progress=False)
    if shutil.which("ffmpeg") is None:
        with pytest.raises(AnimateError, match="needs ffmpeg"):
            animate(loaded_run, out=tmp_path / "a.mp4", progress=False)
    else:
        assert animate(loaded_run, out=tmp_path / "a.mp4", progress=False).stat().st_size > 1000
        if shutil.which("ffprobe"):
            import subprocess
            probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                                    "-show_entries", "stream=nb_read_frames,r_frame_rate", "-of", "csv=p=0",
                                    str(tmp_path / "a.mp4")], capture_output=True, text=True, check=True)
            assert probe.stdout.split() == ["50/1,6"]       # 0.02 s a frame, all 6 frames


# ------------------------------------------------------------------ case keys

def case_with(body=None, output=None):
    data = {"plate": {"length": A, "width": B, "thickness": H},
            "material": {"density": RHO, "E": E, "nu": NU},
            "body": [{"mass": 0.26, "inertia": [1e-4, 1e-4, 1e-4], "attach": [0.4, 0.1], **(body or {})}],
            "output": output or {}}
    return parse_case(data)


def test_body_size_and_output_fields_are_validated():
    assert case_with({"size": [0.01, 0.02, 0.03]}).bodies[0].size == (0.01, 0.02, 0.03)
    assert case_with().bodies[0].size is None and case_with().output.fields == ()
    with pytest.raises(CaseError, match=r"\[\[body\]\] #1 size = \[0.01, -0.02, 0.03\]: expected 3 positive"):
        case_with({"size": [0.01, -0.02, 0.03]})
    with pytest.raises(CaseError, match=r"size = \[0.01, 0.02\]: expected a list of 3 numbers"):
        case_with({"size": [0.01, 0.02]})
    assert case_with(output={"fields": ["eps11", "velocity"]}).output.fields == ("eps11", "velocity")
    with pytest.raises(CaseError,
                       match=r"\[output\] fields = .*unknown field 'eps_11' \(did you mean 'eps11'\?\)"):
        case_with(output={"fields": ["eps_11"]})
    with pytest.raises(CaseError, match=r"\[output\] fields = 'eps11': expected a list of field names"):
        case_with(output={"fields": "eps11"})


@pytest.mark.parametrize("in_line", [False, True])
def test_a_frame_that_cannot_be_written_is_reported_and_left_out_of_the_collection(tmp_path, monkeypatch,
                                                                                    in_line):
    # Frames are written by a forked process (or in line: large models): its error comes
    # back at the next write or flush (and `failed` stays true, so that no checkpoint lists
    # a frame that is not there), and plate.pvd lists the frames written before it.
    model = PlateModel(0.4, 0.2, 4e-4, 2, 1, 7554, 189e9, boundaries=[("p1=0", "clamped")])
    real, calls = meshio.Mesh.write, []

    def write(self, path, *args, **kw):
        calls.append(path)
        if len(calls) == 3:
            raise OSError(28, "No space left on device")
        return real(self, path, *args, **kw)
    monkeypatch.setattr(meshio.Mesh, "write", write)
    monkeypatch.setattr(ancf.workers, "PROCESS_MAX_UNKNOWNS", 0 if in_line else 10**9)
    series = VTKSeries(tmp_path, model)
    with pytest.raises(OSError, match="No space left"):
        for k in range(3):
            series.write(0.1 * k, model.x0)
        series.flush()
    assert (series._process is None) == in_line
    with pytest.raises(OSError, match="No space left"):
        series.write(0.3, model.x0)
    series.close()              # already reported: closing does not raise it a third time
    assert series.failed
    listed = (tmp_path / "plate.pvd").read_text()
    assert "plate_00001.vtu" in listed and "plate_00002.vtu" not in listed
    assert sorted(p.name for p in (tmp_path / "vtk").iterdir()) == ["plate_00000.vtu", "plate_00001.vtu"]


def test_a_writer_process_that_dies_is_reported(tmp_path):
    model = PlateModel(0.4, 0.2, 4e-4, 2, 1, 7554, 189e9, boundaries=[("p1=0", "clamped")])
    series = VTKSeries(tmp_path, model)
    series.write(0.0, model.x0)
    series.flush()
    os.kill(series._process.pid, signal.SIGKILL)
    series._process.join()
    with pytest.raises(RuntimeError, match=r"the VTK writer process ended unexpectedly \(exit code -9\)"):
        series.write(0.1, model.x0)
        series.flush()
    assert series.failed
    series.close()
    assert "plate_00000.vtu" in (tmp_path / "plate.pvd").read_text()


class _Odd(Exception):
    def __init__(self, a, b):
        super().__init__(f"{a} {b}")
        self.lock = threading.Lock()        # cannot be pickled (not even with tblib's help)


def test_a_writer_error_that_cannot_travel_still_arrives(tmp_path, monkeypatch):
    model = PlateModel(0.4, 0.2, 4e-4, 2, 1, 7554, 189e9, boundaries=[("p1=0", "clamped")])

    def write(self, path, *args, **kw):
        raise _Odd("odd", "fault")
    monkeypatch.setattr(meshio.Mesh, "write", write)
    first_frame_fails(tmp_path, VTKSeries(tmp_path, model), RuntimeError, "_Odd: odd fault")


def first_frame_fails(tmp_path, series, error, match):
    """A series' first frame comes back with `error`, and plate.pvd lists no frame."""
    series.write(0.0, series.model.x0)
    with pytest.raises(error, match=match):
        series.flush()
    series.close()
    assert series.failed and "plate_00000" not in (tmp_path / "plate.pvd").read_text()


def test_an_interrupt_in_the_middle_of_a_frame_stops_the_writer(tmp_path):
    model = PlateModel(0.4, 0.2, 4e-4, 2, 1, 7554, 189e9, boundaries=[("p1=0", "clamped")])
    series = VTKSeries(tmp_path, model)
    series.write(0.0, model.x0)
    series.flush()
    real = series._conn

    class Interrupted:                      # a second Ctrl-C while the frame is half sent
        def send(self, item):
            real.send_bytes(b"half a frame")
            raise KeyboardInterrupt
        def __getattr__(self, name):
            return getattr(real, name)
    series._conn = Interrupted()
    with pytest.raises(KeyboardInterrupt):
        series.write(0.1, model.x0)         # (or it waits for the next frames, to go with them)
        series.flush()
    assert series.failed and not series._process.is_alive()
    series.close()                          # at once, and without raising again
    listed = (tmp_path / "plate.pvd").read_text()
    assert "plate_00000.vtu" in listed and "plate_00001.vtu" not in listed


# A 2 x 1 strip with a body on a fixed joint, so that a frame has both blocks (plate, bodies).
WRITER_CASE = ('[plate]\nlength = 0.4\nwidth = 0.2\nthickness = 0.0004\n[material]\ndensity = 7554\n'
               'E = 189e9\nnu = 0.3\n[mesh]\nn1 = 2\nn2 = 1\n[[boundary]]\nedge = "p1=0"\ntype = "clamped"\n'
               '[[body]]\nmass = 0.1\ninertia = [1e-5, 1e-5, 1e-5]\nattach = [0.4, 0.1]\njoint = "fixed"\n'
               'size = [0.05, 0.05, 0.01]\n')


def _frames(tmp_path, name, model, **kw):
    """Three frames of a swinging strip (positions, velocities, the body's coordinates): the
    series, and the writer process it had."""
    series = VTKSeries(tmp_path / name, model, **kw)
    rng = np.random.default_rng(5)
    for k in range(3):
        u = rng.normal(scale=1e-3, size=model.n)
        series.write(0.1 * k, model.full(u), rng.normal(size=model.n), u)
    process = series._process
    series.close()
    return series, process


def test_frames_that_come_together_go_to_the_writer_together(tmp_path, monkeypatch):
    # Each message wakes the writer process: frames within GROUP_S of the last message wait
    # for the next (FRAMES_A_MESSAGE at most), and close sends what waits.
    model = PlateModel(0.4, 0.2, 4e-4, 2, 1, 7554, 189e9, boundaries=[("p1=0", "clamped")])
    monkeypatch.setattr(ancf.output, "GROUP_S", 60.0)
    sends, real = [], VTKSeries._send
    monkeypatch.setattr(VTKSeries, "_send", lambda self: (sends.append(len(self._outbox)), real(self))[1])
    series = VTKSeries(tmp_path, model)
    for k in range(10):
        series.write(0.01 * k, model.x0)
    assert series.busy
    series.close()
    assert sends == [1, ancf.output.FRAMES_A_MESSAGE, 9 - ancf.output.FRAMES_A_MESSAGE]
    assert (tmp_path / "plate.pvd").read_text().count("<DataSet") == 10 and not series.failed


def test_a_batch_of_frames_goes_to_a_busy_writer_without_waiting_for_it(tmp_path, monkeypatch):
    # A compiled batch's frames come at its end, all at once: the run hands them to the writer
    # and goes on stepping while it writes them (up to FRAMES_AHEAD; with 16, the loaded plate
    # waited twice a batch). Here the writer is held at its first frame (for 3 s at most)
    # while 40 more come, and writes all of them once let go.
    model = PlateModel(0.4, 0.2, 4e-4, 2, 1, 7554, 189e9, boundaries=[("p1=0", "clamped")])
    go, real_frame, real_collect = tmp_path / "go", VTKSeries._frame, VTKSeries._collect
    first = [True]

    def held(self, *item):                  # (in the writer process, forked with this patch)
        if first:
            first.clear()
            deadline = time.monotonic() + 3.0
            while not go.exists() and time.monotonic() < deadline:
                time.sleep(0.01)
        return real_frame(self, *item)
    waits = []
    monkeypatch.setattr(VTKSeries, "_frame", held)
    monkeypatch.setattr(VTKSeries, "_collect", lambda self, wait=False: (waits.append(wait),
                                                                          real_collect(self, wait))[1])
    series = VTKSeries(tmp_path / "out", model)
    for k in range(41):
        series.write(0.01 * k, model.x0)
    assert not any(waits)
    go.touch()
    series.close()
    assert (tmp_path / "out" / "plate.pvd").read_text().count("<DataSet") == 41 and not series.failed


def test_a_writer_forked_first_writes_the_frames_a_writer_forked_from_the_run_writes(tmp_path, monkeypatch):
    # `ancf run` forks its VTK writer before it builds the model (ancf.workers.WriterProcess), and the
    # writer builds its own model from the case: the files must be those of a writer forked
    # from the run, which has the run's model as it is, to the byte.
    from ancf.system import system_of
    case = parse_case(tomllib.loads(WRITER_CASE))
    model = system_of(case)
    writer = ancf.workers.WriterProcess()
    pid = writer._process.pid
    # Neither run builds the frames' field sampler here (4-10 ms of the loaded plate's run):
    # its writer process builds its own.
    built, sampler = [], ancf.output.FieldSampler
    monkeypatch.setattr(ancf.output, "FieldSampler", lambda *a: (built.append(os.getpid()), sampler(*a))[1])
    _, process = _frames(tmp_path, "first", model, writer=writer, case=case)
    assert process is not None and process.pid == pid and writer.take() is None
    _frames(tmp_path, "late", model)
    assert built == []
    names = sorted(p.name for p in (tmp_path / "late" / "vtk").iterdir())
    assert names == [f"{kind}_{k:05d}.vtu" for kind in ("bodies", "plate") for k in range(3)]
    assert sorted(p.name for p in (tmp_path / "first" / "vtk").iterdir()) == names
    for name in names:
        assert (tmp_path / "first" / "vtk" / name).read_bytes() == (tmp_path / "late" / "vtk" / name).read_bytes()
    assert (tmp_path / "first" / "plate.pvd").read_text() == (tmp_path / "late" / "plate.pvd").read_text()


def test_a_run_does_not_wait_for_its_writer_s_exit_once_it_has_said_it_ended(tmp_path, monkeypatch):
    # The writer answers "closed" when every frame is written; its exit after that (9-12 ms for
    # the loaded plate) is not the run's. Here the exit waits for a file that the test makes
    # only once close has returned (10 s at most): close returns with every frame listed, the
    # writer still there, and it ends by itself.
    model = PlateModel(0.4, 0.2, 4e-4, 2, 1, 7554, 189e9, boundaries=[("p1=0", "clamped")])
    go, serve = tmp_path / "go", ancf.output._serve

    def serve_then_wait(*args):             # (in the writer process)
        serve(*args)
        deadline = time.monotonic() + 10.0
        while not go.exists() and time.monotonic() < deadline:
            time.sleep(0.01)
    monkeypatch.setattr(ancf.output, "_serve", serve_then_wait)
    series = VTKSeries(tmp_path / "out", model)
    for k in range(3):
        series.write(0.01 * k, model.x0)
    process = series._process
    series.close()
    assert process.is_alive()
    go.touch()
    assert (tmp_path / "out" / "plate.pvd").read_text().count("<DataSet") == 3 and not series.failed
    process.join(10)
    assert process.exitcode == 0


def test_a_writer_whose_exit_hangs_after_its_last_answer_does_not_hold_up_the_parent_s_exit(tmp_path):
    # Not waited for, it is ended with the parent (multiprocessing terminates daemonic children
    # at exit): after its last answer it no longer ignores the terminate signal.
    code = ("import tempfile, time\n"
            "import ancf.output\n"
            "from ancf.model import PlateModel\n"
            "serve = ancf.output._serve\n"
            "ancf.output._serve = lambda *a: (serve(*a), time.sleep(3600))\n"
            "model = PlateModel(0.4, 0.2, 4e-4, 2, 1, 7554, 189e9, boundaries=[('p1=0', 'clamped')])\n"
            f"series = ancf.output.VTKSeries({str(tmp_path)!r}, model)\n"
            "series.write(0.0, model.x0)\n"
            "series.close()\n")
    done = subprocess.run([sys.executable, "-c", code], timeout=60, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "plate.pvd").read_text().count("<DataSet") == 1


def test_a_writer_forked_first_says_why_it_cannot_write(tmp_path):
    # Its series is built from the case it is sent: what stops that comes back with the first
    # frame, as a writer's error does, and no frame is listed.
    model = PlateModel(0.4, 0.2, 4e-4, 2, 1, 7554, 189e9, boundaries=[("p1=0", "clamped")])
    series = VTKSeries(tmp_path, model, writer=ancf.workers.WriterProcess(), case="not a case")
    first_frame_fails(tmp_path, series, AttributeError, "str")


def test_a_writer_forked_first_that_is_gone_is_replaced_and_one_not_needed_ended(tmp_path, monkeypatch):
    from ancf.output import Recorder
    from ancf.system import system_of
    case = parse_case(tomllib.loads(WRITER_CASE))
    model = system_of(case)
    writer = ancf.workers.WriterProcess()
    gone = writer._process
    os.kill(gone.pid, signal.SIGKILL)
    gone.join()
    series, process = _frames(tmp_path, "replaced", model, writer=writer, case=case)   # its own, forked here
    assert process is not None and process is not gone and not series.failed
    assert len(list((tmp_path / "replaced" / "vtk").glob("plate_*.vtu"))) == 3
    writer = ancf.workers.WriterProcess()
    process = writer._process
    series = VTKSeries(tmp_path / "unused", model, writer=writer, case=case)
    series.close()                  # no frame: the writer is told before it was sent a series
    process.join(10)                # (it said it has ended: its exit is not waited for)
    assert not process.is_alive() and "DataSet" not in (tmp_path / "unused" / "plate.pvd").read_text()
    writer = ancf.workers.WriterProcess()
    process = writer._process
    Recorder(tmp_path / "bare", model, [(0.4, 0.1)], vtk_every=0, writer=writer, case=case).close()
    process.join(10)
    assert not process.is_alive()
    writer = ancf.workers.WriterProcess()     # a model whose frames are written in line
    process = writer._process
    monkeypatch.setattr(ancf.workers, "PROCESS_MAX_UNKNOWNS", 0)
    VTKSeries(tmp_path / "in_line", model, writer=writer, case=case).close()
    process.join(10)
    assert not process.is_alive()


def test_a_writer_fault_mid_run_ends_in_a_failed_summary(tmp_path, monkeypatch, capsys):
    # Not an OSError: a fault of ours in the frame writer. The run stops, says so, and keeps
    # its summary and rows; the last checkpoint is from before the frame.
    real, calls = meshio.Mesh.write, []

    def write(self, path, *args, **kw):
        calls.append(path)
        if len(calls) == 5:
            raise ValueError("a test fault")
        return real(self, path, *args, **kw)
    monkeypatch.setattr(meshio.Mesh, "write", write)
    case = Path(load_case("free_plate").source).read_text().replace("t_end = 1.0", "t_end = 0.2")
    path, out = tmp_path / "case.toml", tmp_path / "o"
    path.write_text(case.replace("n1 = 6", "n1 = 2").replace("n2 = 2", "n2 = 1"))
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed" and "ValueError" in summary["error"] and "a test fault" in summary["error"]
    assert (out / "points.csv").read_text().count("\n") > 1
    assert "a test fault" in capsys.readouterr().err
