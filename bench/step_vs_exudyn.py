"""The free plate's step on growing meshes, ancf against Exudyn's ANCF thin plate on the same
mesh, side by side in one run: what a step costs each, and how it grows with the unknowns.

    pip install '.[bench]'                                # Exudyn, the peer
    OMP_NUM_THREADS=1 python bench/step_vs_exudyn.py      # meshes 8x4, 16x8, 32x16, 64x32
    OMP_NUM_THREADS=1 python bench/step_vs_exudyn.py --meshes 32x16,64x32 --peer-meshes 32x16

The plate of cases/free_plate.toml (0.4 × 0.2 × 0.0004 m, E = 189 GPa, ν = 0.3, ρ = 7554
kg/m³, clamped at p1 = 0, released flat under gravity), generalized-α with ρ∞ = 0.8 and dt =
2 ms on both sides. ancf: its defaults (modified Newton, the banded or sparse Cholesky as it
chooses), no VTK, no figures. Exudyn: ObjectANCFThinPlate (36 coordinates an element), its
modified Newton with relative tolerance 1e-6 (its default 1e-8 collapses the step on the
strip, bench/vs_exudyn.py), the sparse LU (EigenSparse: its dense default cannot hold these
meshes), one thread. A step's cost is the difference of two runs (K2 and K1 steps) over
K2 − K1, so that set-up and the first factorisation cancel: for ancf of the steps' own time
(summary.json's timing), for Exudyn of the whole run's wall time.
"""
import argparse
import dataclasses
import tempfile
import time

import numpy as np
from vs_exudyn import _clamp, _gravity

from ancf.case import load_case
from ancf.commands import run

LENGTH, WIDTH, THICK, E, NU, RHO = 0.4, 0.2, 0.0004, 189e9, 0.3, 7554.0
DT, RHO_INF, PEER_NEWTON_RTOL = 2e-3, 0.8, 1e-6


def ancf_wall(n1, n2, steps):
    case = load_case("free_plate")
    case = dataclasses.replace(case, mesh=dataclasses.replace(case.mesh, n1=n1, n2=n2),
                               solver=dataclasses.replace(case.solver, dt=DT, rho_inf=RHO_INF, t_end=steps * DT),
                               output=dataclasses.replace(case.output, vtk_every=0, plot=False))
    with tempfile.TemporaryDirectory() as out:
        s = run(case, out, progress=False)
    tm = s["timing"]        # the steps' own time (the run's set-up is noise at these sizes)
    steps_s = tm["assembly_s"] + tm["factorization_s"] + tm["solve_s"] + tm["python_s"]
    return steps_s, tm["newton_iterations"], s["points"][0]["position"][2]


def exudyn_wall(n1, n2, steps):
    import exudyn as exu
    import exudyn.itemInterface as eii
    t0 = time.perf_counter()
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    grid = [[mbs.AddNode(eii.NodePointSlope12(
        referenceCoordinates=[i * LENGTH / n1, j * WIDTH / n2, 0, 1, 0, 0, 0, 1, 0])) for i in range(n1 + 1)]
        for j in range(n2 + 1)]
    plane = np.array([[1, NU, 0], [NU, 1, 0], [0, 0, (1 - NU) / 2]]) / (1 - NU ** 2)
    d_strain, d_curv = exu.Matrix3DList(), exu.Matrix3DList()
    d_strain.Append(E * THICK * plane)
    d_curv.Append(E * THICK ** 3 / 12 * plane)
    for j in range(n2):
        for i in range(n1):
            el = mbs.AddObject(eii.ObjectANCFThinPlate(
                nodeNumbers=[grid[j][i], grid[j][i + 1], grid[j + 1][i + 1], grid[j + 1][i]], thickness=[THICK],
                density=RHO, strainCoefficients=d_strain, curvatureCoefficients=d_curv))
            _gravity(mbs, eii, el)
    for j in range(n2 + 1):
        _clamp(mbs, eii, grid[j][0], 9)
    tip = grid[n2 // 2][n1]
    sensor = mbs.AddSensor(eii.SensorNode(nodeNumber=tip, storeInternal=True, writeToFile=False,
                                          outputVariableType=exu.OutputVariableType.Position))
    mbs.Assemble()
    s = exu.SimulationSettings()
    s.timeIntegration.endTime = steps * DT
    s.timeIntegration.numberOfSteps = steps
    s.timeIntegration.generalizedAlpha.spectralRadius = RHO_INF
    s.timeIntegration.newton.relativeTolerance = PEER_NEWTON_RTOL
    s.timeIntegration.verboseMode = 0
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.parallel.numberOfThreads = 1
    s.solution.file.write = False
    s.solution.sensors.writePeriod = DT
    s.show.computationTime = False
    s.show.statistics = False
    if not exu.SolveDynamic(mbs, s, solverType=exu.DynamicSolverType.GeneralizedAlpha):
        raise RuntimeError(f"Exudyn {n1}x{n2} did not finish")
    wall = time.perf_counter() - t0
    return wall, mbs.GetSensorStoredData(sensor)[-1, 3]


def per_step(wall, mesh, k1, k2):
    (w1, *r1), (w2, *r2) = wall(*mesh, k1), wall(*mesh, k2)
    return (w2 - w1) / (k2 - k1), r1, r2


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--meshes", default="8x4,16x8,32x16,64x32")
    ap.add_argument("--peer-meshes", default=None, help="meshes Exudyn runs (default: all)")
    ap.add_argument("--steps", default="4,12", help="K1,K2")
    args = ap.parse_args()
    k1, k2 = (int(k) for k in args.steps.split(","))
    meshes = [tuple(int(v) for v in m.split("x")) for m in args.meshes.split(",")]
    peer = meshes if args.peer_meshes is None else [tuple(int(v) for v in m.split("x"))
                                                     for m in args.peer_meshes.split(",")]
    ancf_wall(2, 1, 2)                       # (imports, the kernels' first calls)
    print(f"dt = {DT * 1e3:g} ms, rho_inf = {RHO_INF}, a step = (wall of {k2} steps - wall of {k1}) / {k2 - k1}\n")
    print("| mesh | ancf unknowns | ancf step (ms) | ancf iterations/step | Exudyn coordinates | Exudyn step (ms) "
          f"| Exudyn / ancf | tip z after {k2} steps: ancf, Exudyn (m) |")
    print("|---|---|---|---|---|---|---|---|")
    for n1, n2 in meshes:
        a, (it1, _), (it2, za) = per_step(ancf_wall, (n1, n2), k1, k2)
        unknowns = 12 * (n1 + 1) * (n2 + 1) - 12 * (n2 + 1)
        row = f"| {n1}x{n2} | {unknowns:,} | {a * 1e3:.2f} | {(it2 - it1) / (k2 - k1):.1f} |"
        if (n1, n2) in peer:
            e, _, (ze,) = per_step(exudyn_wall, (n1, n2), k1, k2)
            row += f" {9 * (n1 + 1) * (n2 + 1):,} | {e * 1e3:.1f} | {e / a:.0f}× | {za:.6f}, {ze:.6f} |"
        else:
            row += f" – | – | – | {za:.6f}, – |"
        print(row, flush=True)


if __name__ == "__main__":
    main()
