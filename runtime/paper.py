"""`ancf paper`: the study of Yoo et al. (2004) in one command, on the study engine.

The runs (the loaded plate on the 2×2 … 8×2 meshes, the free plate with air drag) are tasks
keyed by their case hash in DIR/runs/, so a second `ancf paper` into the same folder only
draws; E from the strip's first frequency (eq. 37) and the damping from the free decay
(Van der Pol, eq. 36) come after. DIR/report.md puts every number the paper states beside
ours; the figures carry the paper's numbers (fig08 … fig14).
"""
import dataclasses
import json
import time
from pathlib import Path

import numpy as np

from ancf.case import Mesh, load_case
from ancf.identify import drag_coefficients, fit_damping, peaks, van_der_pol_amplitude, youngs_modulus
from ancf.output import save_figure
from ancf.solvers import SimulationError
from ancf.study import Engine, case_hash

MESHES = ((2, 2), (4, 2), (6, 2), (8, 2))
PRODUCTION = "6x2"
# The spans: the paper's, and shortened for CI (the first swing's bottom is at ~0.42 s). The
# free decay keeps its 8 s: the Van der Pol fit tells β1 from β2 only over the decay from 7 to
# ~1 cm (over 3 s it trades one for the other, β1 = 0.6, β2 = 0.04).
SPANS = {False: {"loaded": 2.0, "free": 8.0}, True: {"loaded": 0.6, "free": 8.0}}
# What the paper states (sect. 4.1, 5.3, Tables I–II, Figs. 12–14).
PAPER = {"strip_hz": 2.02, "E": 189e9, "beta1": 0.17, "beta2": 0.85, "alpha1": 0.53, "alpha2": 3.61,
         "deflection": 0.25}


def _short(case, t_end):
    return dataclasses.replace(case, solver=dataclasses.replace(case.solver, t_end=t_end),
                               output=dataclasses.replace(case.output, vtk_every=0, plot=False))


def _points(folder):
    data = np.loadtxt(Path(folder) / "points.csv", delimiter=",", skiprows=1, ndmin=2)
    return data[:, 0], data[:, 1:].reshape(len(data), -1, 3)


def first_minimum(t, z):
    """(t, z) at the first local minimum of z (the bottom of the first swing)."""
    i = next((k for k in range(1, len(z) - 1) if z[k] < z[k - 1] and z[k] <= z[k + 1]), int(np.argmin(z)))
    return float(t[i]), float(z[i])


def paper(out="out", scheduler=None, workers=None, short=False, progress=True):
    """Run the study into DIR; returns the numbers of DIR/report.md (also DIR/paper.json)."""
    from ancf.output import component_plot, write_summary
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    span = SPANS[bool(short)]
    loaded = _short(load_case("loaded_plate"), span["loaded"])
    free = _short(load_case("free_plate_drag"), span["free"])
    cases = {f"{n1}x{n2}": dataclasses.replace(loaded, mesh=Mesh(n1, n2)) for n1, n2 in MESHES}
    cases["free"] = free
    folders = {k: out / "runs" / case_hash(c) for k, c in cases.items()}
    with Engine(scheduler, workers) as engine:
        results = engine.run([(cases[k], folders[k]) for k in cases], progress, "ancf paper")
    for k, r in zip(cases, results):
        if r["status"] != "ok":
            raise SimulationError(f"the paper's run {k} failed: {r['error']}")

    # Fig. 12: the tip on each mesh; the lowest point of its first swing.
    conv, series = {}, []
    for name in (f"{n1}x{n2}" for n1, n2 in MESHES):
        t, pos = _points(folders[name])
        conv[name] = first_minimum(t, pos[:, 0, 2])
        series.append((name, t, pos[:, 0, :]))
    component_plot(out / "fig12_convergence.png", series, "{} (m)",
                   "Fig. 12: loaded plate, tip (0.4, 0.1) on each mesh")
    # Figs. 14, 8, 9: the loaded plate on the production mesh.
    t, pos = _points(folders[PRODUCTION])
    labels = [f"p = ({p[0]:g}, {p[1]:g})" for p in loaded.output.points]
    _tip_figure(out / "fig14_loaded_tip.png", t, pos, labels)
    _path_figure(out / "fig08_path.png", pos, labels)
    component_plot(out / "fig09_xyz.png", [(lab, t, pos[:, i, :]) for i, lab in enumerate(labels)], "{} (m)",
                   "Fig. 9: loaded plate, the free edge's points (6 × 2)")
    # Fig. 13 and Table I: the free decay, its Van der Pol fit, α by eq. 36.
    tf, pf = _points(folders["free"])
    z = pf[:, 0, 2]
    tp, A = peaks(tf, z)
    omega0 = np.pi / np.mean(np.diff(tp))
    vdp = fit_damping(tp, A, omega0)
    mu = free.material.density * free.plate.thickness
    alpha = drag_coefficients(vdp.beta1, vdp.beta2, mu)
    table_alpha = drag_coefficients(PAPER["beta1"], PAPER["beta2"], mu)
    _decay_figure(out / "fig13_free_oscillation.png", tf, z, tp, A, vdp)
    # Eq. 37: E from the strip's first frequency, and the strip's frequency in our model.
    from ancf.model import PlateModel
    from ancf.solvers import natural_modes
    strip = load_case("strip")
    f_strip = float(natural_modes(PlateModel.from_case(strip), 1).frequencies_hz[0])
    geometry = (strip.plate.length, strip.plate.thickness, strip.material.density)

    numbers = {
        "short": bool(short), "spans_s": span,
        "E_from_paper_frequency": youngs_modulus(PAPER["strip_hz"], *geometry),
        "strip_frequency_hz": f_strip, "E_from_our_frequency": youngs_modulus(f_strip, *geometry),
        "mu": mu, "table_alpha_from_beta": list(table_alpha),
        "mu_implied_by_table": PAPER["alpha1"] / PAPER["beta1"],
        "decay": {"beta1": vdp.beta1, "beta2": vdp.beta2, "alpha1": alpha[0], "alpha2": alpha[1],
                  "frequency_hz": omega0 / (2 * np.pi), "peaks": len(tp)},
        "convergence": {k: {"t": v[0], "z": v[1]} for k, v in conv.items()},
        "production_vs_finest": abs(conv[PRODUCTION][1] / conv["8x2"][1] - 1),
        "runs": {k: str(f.relative_to(out)) for k, f in folders.items()},
        "wall_time_s": time.perf_counter() - t0,
    }
    (out / "paper.json").write_text(json.dumps(numbers, indent=2) + "\n")
    (out / "report.md").write_text(report(numbers))
    write_summary(out, {"command": "paper", "status": "ok", "short": bool(short),
                        "wall_time_s": numbers["wall_time_s"]})
    return numbers


FIGURES = (("fig12_convergence.png", "Fig. 12: the tip of the loaded plate on the 2×2 … 8×2 meshes"),
           ("fig13_free_oscillation.png", "Fig. 13: the free plate's decaying oscillation with air drag, "
                                          "and the Van der Pol envelope fitted to its peaks"),
           ("fig14_loaded_tip.png", "Fig. 14: the loaded plate's free edge against time (6×2)"),
           ("fig08_path.png", "Fig. 8: the paths of the free edge's points (6×2)"),
           ("fig09_xyz.png", "Fig. 9: x, y, z of the free edge's points (6×2)"))


def report(n, figures="."):
    """report.md: the paper's numbers beside ours, then the figures (paths under `figures`)."""
    conv, d = n["convergence"], n["decay"]
    rows = [
        ("Strip's first frequency (sect. 4.1)", f"{PAPER['strip_hz']} Hz (measured)",
         f"{n['strip_frequency_hz']:.3f} Hz (our strip model with E = 189 GPa, `ancf modes strip`)"),
        ("E from that frequency, eq. 37", "189 GPa",
         f"{n['E_from_paper_frequency'] / 1e9:.1f} GPa from 2.02 Hz; "
         f"{n['E_from_our_frequency'] / 1e9:.1f} GPa from our {n['strip_frequency_hz']:.3f} Hz"),
        ("Table I: α1 from β1 = 0.17 1/s", "0.53 kg/(s·m²)",
         f"{n['table_alpha_from_beta'][0]:.3f} with μ = ρh = {n['mu']:.2f} kg/m² "
         f"(Table I's pair implies μ = {n['mu_implied_by_table']:.2f})"),
        ("Table I: α2 from β2 = 0.85 1/m (eq. 36, r = 0.74)", "3.61 kg/m³",
         f"{n['table_alpha_from_beta'][1]:.2f}"),
        ("Damping identified from the free decay (Van der Pol)", "β1 = 0.17, β2 = 0.85",
         f"β1 = {d['beta1']:.3f}, β2 = {d['beta2']:.3f} → α1 = {d['alpha1']:.3f}, α2 = {d['alpha2']:.2f} "
         f"(the run used 0.53, 3.61; {d['peaks']} peaks)"),
        ("Free plate's oscillation frequency", "— (the strip's: 2.02 Hz)",
         f"{d['frequency_hz']:.3f} Hz (the plate, from its peaks)"),
        ("Loaded plate: deflection of the tip", "about 25 cm",
         f"{-conv[PRODUCTION]['z'] * 100:.1f} cm at t = {conv[PRODUCTION]['t']:.2f} s "
          "(6×2, bottom of the first swing)"),
        ("Convergence: 6×2 ≈ 8×2", "6×2 is enough",
         f"6×2 within {100 * n['production_vs_finest']:.2f} % of 8×2; "
         + ", ".join(f"{k}: {-v['z'] * 100:.1f} cm" for k, v in conv.items())),
    ]
    lines = ["# The paper's study (Yoo et al. 2004) with ancf", "",
             f"`ancf paper{' --short' if n['short'] else ''}`: the loaded plate over "
             f"{n['spans_s']['loaded']:g} s, "
             f"the free plate with air drag over {n['spans_s']['free']:g} s"
             + (" (shortened spans for CI)" if n["short"] else "") + f"; {n['wall_time_s']:.0f} s.", "",
             "| quantity | paper | ancf |", "| --- | --- | --- |"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    lines += ["", "The deflection of the tip is a position of the swing's bottom, measured from the flat "
              "plate; the paper reports its measured and simulated curves as figures only.", ""]
    for name, caption in FIGURES:
        lines += [f"![{caption}]({figures}/{name})", "", f"*{caption}*", ""]
    return "\n".join(lines)


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _label(ax, xlabel, title, **title_style):
    ax.set_xlabel(xlabel)
    ax.set_ylabel("z (m)")
    ax.set_title(title, **title_style)
    ax.grid(True, alpha=0.3)


def _tip_figure(path, t, pos, labels):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for i, lab in enumerate(labels):
        ax.plot(t, pos[:, i, 2], label=lab)
    _label(ax, "t (s)", "Fig. 14: loaded plate, the free edge (6 × 2)")
    ax.legend(fontsize=8)
    save_figure(fig, path, 90)


def _path_figure(path, pos, labels):
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.8))
    for i, lab in enumerate(labels):
        axes[0].plot(pos[:, i, 0], pos[:, i, 2], label=lab)
        axes[1].plot(pos[:, i, 1], pos[:, i, 2])
    for ax, (h, name) in zip(axes, (("x", "side"), ("y", "front"))):
        _label(ax, f"{h} (m)", f"Fig. 8: paths, {name} view", fontsize=10)
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].legend(fontsize=7)
    save_figure(fig, path, 90)


def _decay_figure(path, t, z, tp, A, vdp):
    plt = _plt()
    centre = z[len(z) // 2:].mean()
    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.plot(t, z, lw=1, label="tip z (simulated, Table I drag)")
    ax.plot(tp, centre + np.where(z[np.searchsorted(t, tp)] > centre, A, -A), "o", ms=3, label="peaks")
    env = van_der_pol_amplitude(t - tp[0], vdp.A0, vdp.omega0, vdp.beta1, vdp.beta2)
    sel = t >= tp[0]
    ax.plot(t[sel], centre + env[sel], "k--", lw=0.8,
            label=f"Van der Pol: β1 = {vdp.beta1:.3f}, β2 = {vdp.beta2:.3f}")
    ax.plot(t[sel], centre - env[sel], "k--", lw=0.8)
    _label(ax, "t (s)", "Fig. 13: free plate with air drag")
    ax.legend(fontsize=7)
    save_figure(fig, path, 90)
