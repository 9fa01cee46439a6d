"""ancf against Exudyn on the ν = 0 strip of issue 7, side by side in one run.

    pip install '.[bench]'                # Exudyn, the peer (never needed by the tests)
    python bench/vs_exudyn.py             # the three runs of issue 7 (about 2-4 min today)
    python bench/vs_exudyn.py --quick     # the same at 1/10 of the time spans
    python bench/vs_exudyn.py --runs strip6   # only some runs (strip6, plate6, strip12m)
    python bench/vs_exudyn.py --repeat 3  # the fastest of three runs of each side (a shared machine only adds time)

The strip: 0.4 × 0.2 × 0.0004 m, E = 189 GPa, ν = 0, ρ = 7554 kg/m³, clamped at x = 0,
released flat (straight) under gravity −9.81 m/s² along its thickness. With ν = 0 it bends as
a beam of bending stiffness E·b·h³/12, so Exudyn's 3D ANCF cable (ObjectANCFCable, positions
and one slope per node) is a peer, and Exudyn's ANCF thin plate (ObjectANCFThinPlate, 36
coordinates: position and two slopes at four nodes) is the plate-to-plate peer.

Both sides: generalized-α with spectral radius ρ∞ = 0.9, dt = 1 ms, from rest at the flat
state. ancf: its defaults otherwise (modified Newton, relative residual 1e-8), the case files
bench/cases/strip_6x1.toml and strip_12x1_mass.toml, run through `ancf.run` (no VTK, no
plot), each in a subprocess with OMP_NUM_THREADS = 1 or 2 set before the import. Exudyn: its
defaults otherwise (modified Newton with Jacobian reuse, dense LU, one thread) but Newton's
relative tolerance 1e-6: its default 1e-8 collapses its step size on this problem.

Each wall time is the whole run: model set-up, integration, and the tip history kept in
memory (ancf also writes its CSV files and summary.json); each side's modules are imported
before its clock starts. The tip is the middle of the free
edge (x = 0.4 m, y = 0.1 m): for the cable its last node, for Exudyn's plate the mean of the
two free-edge nodes (the ν = 0 strip bends cylindrically, so they move together). Printed:
a markdown table, and for each run the largest difference of the tip's z between ancf and
the peer over the common times, and the lowest tip point of each.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
LENGTH, WIDTH, THICK = 0.4, 0.2, 0.0004
E, RHO, G = 189e9, 7554.0, -9.81
DT, RHO_INF, PEER_NEWTON_RTOL = 1e-3, 0.9, 1e-6


@dataclass
class Run:
    key: str
    label: str
    case: str          # ancf case file in bench/cases/
    t_end: float
    peer: str          # "cable" or "plate"
    elements: int
    tip_mass: float = 0.0


RUNS = [
    Run("strip6", "strip 6 × 1, 5 s", "strip_6x1.toml", 5.0, "cable", 6),
    Run("plate6", "strip 6 × 1, 0.5 s", "strip_6x1.toml", 0.5, "plate", 6),
    Run("strip12m", "strip 12 × 1 + 0.26 kg tip mass, 5 s", "strip_12x1_mass.toml", 5.0, "cable", 12, 0.26),
]
PEER_NAMES = {"cable": "Exudyn ANCF cable", "plate": "Exudyn ANCF thin plate"}


# ---------------------------------------------------------------- ancf side (in a worker)

def run_ancf(case_file, t_end, out):
    """Wall time of ancf.run on the case, and the tip's (t, z)."""
    import dataclasses

    import ancf
    case = ancf.load_case(str(HERE / "cases" / case_file))
    case = dataclasses.replace(case, solver=dataclasses.replace(case.solver, t_end=t_end),
                               output=dataclasses.replace(case.output, vtk_every=0, plot=False))
    run = ancf.run          # the library imported before the clock starts, as Exudyn is
    t0 = time.perf_counter()
    run(case, out=out, progress=False)
    wall = time.perf_counter() - t0
    data = np.genfromtxt(Path(out) / "points.csv", delimiter=",", names=True)
    return wall, data["t"], data["z1"]


# ---------------------------------------------------------------- Exudyn side (in a worker)

def _clamp(mbs, eii, node, n_coords):
    """Fix every coordinate of a node to its reference value."""
    ground = mbs.AddNode(eii.NodePointGround())
    m_ground = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    for k in range(n_coords):
        m = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=node, coordinate=k))
        mbs.AddObject(eii.CoordinateConstraint(markerNumbers=[m_ground, m]))


def _gravity(mbs, eii, body):
    m = mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=body))
    mbs.AddLoad(eii.LoadMassProportional(markerNumber=m, loadVector=[0.0, 0.0, G]))


def build_cable(mbs, eii, n_el, tip_mass):
    """The strip as n_el 3D ANCF cable elements along x; returns the node(s) of the tip."""
    area, inertia = WIDTH * THICK, WIDTH * THICK ** 3 / 12
    le = LENGTH / n_el
    nodes = [mbs.AddNode(eii.NodePointSlope1(referenceCoordinates=[i * le, 0, 0, 1, 0, 0]))
             for i in range(n_el + 1)]
    for i in range(n_el):
        el = mbs.AddObject(eii.ObjectANCFCable(
            length=le, massPerLength=RHO * area, bendingStiffness=E * inertia, axialStiffness=E * area,
            nodeNumbers=[nodes[i], nodes[i + 1]]))
        _gravity(mbs, eii, el)
    _clamp(mbs, eii, nodes[0], 6)
    if tip_mass:   # a point mass on its own node, joined to the tip by a spherical joint
        mass_node = mbs.AddNode(eii.NodePoint(referenceCoordinates=[LENGTH, 0, 0]))
        body = mbs.AddObject(eii.ObjectMassPoint(mass=tip_mass, nodeNumber=mass_node))
        _gravity(mbs, eii, body)
        markers = [mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=n)) for n in (nodes[-1], mass_node)]
        mbs.AddObject(eii.ObjectJointSpherical(markerNumbers=markers))
    return [nodes[-1]]


def build_plate(mbs, eii, exu, n1):
    """The strip as n1 × 1 of Exudyn's ANCF thin plates; returns the two free-edge nodes."""
    def node(i, j):
        return mbs.AddNode(eii.NodePointSlope12(
            referenceCoordinates=[i * LENGTH / n1, j * WIDTH, 0, 1, 0, 0, 0, 1, 0]))
    grid = [[node(i, j) for i in range(n1 + 1)] for j in range(2)]
    nu = 0.0
    plane = np.array([[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu) / 2]]) / (1 - nu ** 2)
    d_strain, d_curv = exu.Matrix3DList(), exu.Matrix3DList()
    d_strain.Append(E * THICK * plane)
    d_curv.Append(E * THICK ** 3 / 12 * plane)
    for i in range(n1):
        el = mbs.AddObject(eii.ObjectANCFThinPlate(
            nodeNumbers=[grid[0][i], grid[0][i + 1], grid[1][i + 1], grid[1][i]], thickness=[THICK],
            density=RHO, strainCoefficients=d_strain, curvatureCoefficients=d_curv))
        _gravity(mbs, eii, el)
    for j in range(2):
        _clamp(mbs, eii, grid[j][0], 9)
    return [grid[0][-1], grid[1][-1]]


def run_exudyn(peer, n_el, tip_mass, t_end):
    """Wall time of building and solving the peer model, and the tip's (t, z)."""
    import exudyn as exu
    import exudyn.itemInterface as eii
    t0 = time.perf_counter()
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    tips = build_cable(mbs, eii, n_el, tip_mass) if peer == "cable" else build_plate(mbs, eii, exu, n_el)
    sensors = [mbs.AddSensor(eii.SensorNode(nodeNumber=n, storeInternal=True, writeToFile=False,
                                            outputVariableType=exu.OutputVariableType.Position))
               for n in tips]
    mbs.Assemble()
    s = exu.SimulationSettings()
    s.timeIntegration.endTime = t_end
    s.timeIntegration.numberOfSteps = int(round(t_end / DT))
    s.timeIntegration.generalizedAlpha.spectralRadius = RHO_INF
    s.timeIntegration.newton.relativeTolerance = PEER_NEWTON_RTOL
    s.timeIntegration.verboseMode = 0
    s.parallel.numberOfThreads = 1
    s.solution.file.write = False
    s.solution.sensors.writePeriod = DT
    s.show.computationTime = False
    s.show.statistics = False
    ok = exu.SolveDynamic(mbs, s, solverType=exu.DynamicSolverType.GeneralizedAlpha)
    wall = time.perf_counter() - t0
    if not ok:
        raise RuntimeError(f"Exudyn {peer} ({n_el} elements) did not finish")
    data = [mbs.GetSensorStoredData(k) for k in sensors]
    z = np.mean([d[:, 3] for d in data], axis=0)
    return wall, data[0][:, 0], z


# ---------------------------------------------------------------- driver

def worker(spec):
    if spec["side"] == "ancf":
        with tempfile.TemporaryDirectory() as out:
            wall, t, z = run_ancf(spec["case"], spec["t_end"], out)
    else:
        wall, t, z = run_exudyn(spec["peer"], spec["elements"], spec["tip_mass"], spec["t_end"])
    Path(spec["result"]).write_text(json.dumps({"wall": wall, "t": list(t), "z": list(z)}))


class RunFailed(RuntimeError):
    pass


def in_subprocess(spec, threads):
    """One timing in a fresh interpreter, with OMP_NUM_THREADS set before anything imports."""
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    with tempfile.TemporaryDirectory() as tmp:
        spec = dict(spec, result=str(Path(tmp) / "result.json"))
        p = subprocess.run([sys.executable, __file__, "--worker", json.dumps(spec)], env=env,
                           stderr=subprocess.PIPE, text=True)
        if p.returncode:
            sys.stderr.write(p.stderr)
            last = (p.stderr.strip().splitlines() or ["no message"])[-1]
            raise RunFailed(f"{spec['side']} ({threads} thread(s)) failed: {last[:120]}")
        r = json.loads(Path(spec["result"]).read_text())
    return r["wall"], np.array(r["t"]), np.array(r["z"])


def fastest(spec, threads, repeat):
    """The fastest of `repeat` runs, each in a fresh interpreter (wall-clock noise on a shared
    machine only ever adds time), and its tip history (the same in every run)."""
    runs = [in_subprocess(spec, threads) for _ in range(repeat)]
    return min(runs, key=lambda r: r[0])


def compare(run, scale, repeat=1):
    t_end = run.t_end * scale
    spec = {"case": run.case, "t_end": t_end, "peer": run.peer, "elements": run.elements,
            "tip_mass": run.tip_mass}
    w1, t, z = fastest(dict(spec, side="ancf"), 1, repeat)
    w2, _, _ = fastest(dict(spec, side="ancf"), 2, repeat)
    wp, tp, zp = fastest(dict(spec, side="exudyn"), 1, repeat)
    common = t[(t >= tp[0]) & (t <= tp[-1] + 1e-12)]
    dz = np.abs(np.interp(common, t, z) - np.interp(common, tp, zp))
    return {"run": run.label, "t_end": t_end, "peer": f"{PEER_NAMES[run.peer]}, {run.elements} el."
            + (" + point mass" if run.tip_mass else ""), "ancf_1": w1, "ancf_2": w2, "peer_wall": wp,
            "low_ancf": (z.min(), t[z.argmin()]), "low_peer": (zp.min(), tp[zp.argmin()]),
            "max_dz": dz.max(), "t_max_dz": common[dz.argmax()]}


def ratio(ancf_wall, peer_wall):
    """ancf wall / peer wall, and where ancf is faster also how many times."""
    r = ancf_wall / peer_wall
    return f"{r:.2f}×" if r >= 0.5 else f"{r:.3f}× ({1 / r:.0f}× faster)"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="1/10 of the time spans (a smoke run)")
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs of each side and thread count, the fastest kept (default 1)")
    ap.add_argument("--runs", default=",".join(r.key for r in RUNS),
                    help="comma-separated subset of " + ", ".join(r.key for r in RUNS))
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        return worker(json.loads(args.worker))
    import exudyn
    keys = args.runs.split(",")
    unknown = sorted(set(keys) - {r.key for r in RUNS})
    if unknown:
        ap.error(f"--runs: unknown {unknown}; choose from {[r.key for r in RUNS]}")
    scale = 0.1 if args.quick else 1.0
    print(f"Exudyn {exudyn.__version__}; dt = {DT * 1e3:g} ms, ρ∞ = {RHO_INF}, Exudyn Newton rtol "
          f"{PEER_NEWTON_RTOL:g}; ratio = ancf wall / peer wall; fastest of {max(1, args.repeat)} run(s) "
          "each\n")
    print("| run | peer | ancf wall, 1 thread (s) | ancf wall, 2 threads (s) | peer wall (s) | "
          "ratio (1, 2 threads) | lowest tip z: ancf (m, at s) | lowest tip z: peer (m, at s) | "
          "max abs tip z difference (m, at s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for run in (r for r in RUNS if r.key in keys):
        try:
            c = compare(run, scale, max(1, args.repeat))
        except RunFailed as err:     # one failed run does not take the others with it
            print(f"| {run.label} | {PEER_NAMES[run.peer]} | {err} | | | | | | |", flush=True)
            continue
        label = c["run"] if scale == 1.0 else f"{c['run']} (--quick: {c['t_end']:g} s)"
        print(f"| {label} | {c['peer']} | {c['ancf_1']:.3f} | {c['ancf_2']:.3f} | {c['peer_wall']:.2f} | "
              f"{ratio(c['ancf_1'], c['peer_wall'])}, {ratio(c['ancf_2'], c['peer_wall'])} | "
              f"{c['low_ancf'][0]:.5f} at {c['low_ancf'][1]:.3f} | {c['low_peer'][0]:.5f} at {c['low_peer'][1]:.3f} | "
              f"{c['max_dz']:.2e} at {c['t_max_dz']:.3f} |", flush=True)


if __name__ == "__main__":
    main()
