"""The `ancf` command line (DESIGN.md section 5)."""
import argparse
import atexit
import os
import sys
from pathlib import Path


def _generate(args):
    from ancf.derive.generate import GenerateError, generate
    options = {}
    if args.curvature:
        options["curvature_normalization"] = args.curvature
    try:
        return generate(args.root, options, check=args.check, rebuild=not args.no_build)
    except ImportError as err:   # a plain `pip install ancf` has no SymPy / Jinja2
        print(f"ancf generate: needs the derivation extras ({err.name or err} is missing): "
              "pip install 'ancf[derive]'", file=sys.stderr)
        return 2
    except GenerateError as err:
        print(f"ancf generate: {err}", file=sys.stderr)
        return 2


def _cases(args):
    from ancf.case import bundled_cases
    for name, description in bundled_cases():
        print(f"{name:16s} {description}")
    return 0


def mesh_option(text):
    """N1xN2 (e.g. 6x2) as (n1, n2)."""
    try:
        n1, n2 = (int(v) for v in text.lower().split("x"))
        if n1 >= 1 and n2 >= 1:
            return n1, n2
    except ValueError:
        pass
    raise argparse.ArgumentTypeError(f"{text!r}: expected N1xN2 with integers >= 1, e.g. 6x2")


def _simulation(command):
    def run(args):
        # `run` forks its figure process first: Matplotlib's import (1–2 s) then has the idle
        # core while this one imports the rest and builds the model. The VTK writer needs
        # NumPy, SciPy and the model's modules as this process does: forked once they are
        # imported, it does not import them a second time beside the other two processes
        # (0.3 s of the loaded plate's 1.6 s on 2 cores, bench/README.md). Neither
        # fork is from a large process (whose pages the steps would then copy): no model yet.
        from ancf.workers import FigureProcess, WriterProcess
        if command == "run" and "numpy" not in sys.modules:
            # BLAS runs on one thread in a run's steps (ancf.solvers.single_thread_blas): said
            # before NumPy loads it, it needs no threadpoolctl scan of the libraries (15-30 ms)
            for name in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
                os.environ.setdefault(name, "1")
        figures = writer = None
        try:
            if command == "run":
                figures = FigureProcess()
                import ancf.commands  # noqa: F401 (all that the writer imports but meshio)
                writer = WriterProcess()
            return simulation(args, figures, writer)
        finally:
            for process in (figures, writer):
                if process is not None:
                    process.close()     # (done, or not needed: at once)

    def simulation(args, figures, writer):
        import dataclasses

        from ancf import budget
        from ancf.case import CaseError, Mesh, load_case
        from ancf.commands import COMMANDS, SimulationError
        from ancf.guard import (
            Interrupted,
            OutputError,
            collect_warnings,
            describe,
            exit_code,
            output_folder,
            terminate_as_interrupt,
        )
        from ancf.resume import ResumeError

        def say(text):
            print(f"ancf {command}: {text}", file=sys.stderr)
        resume = getattr(args, "resume", None)
        out = args.out or "out"
        try:
            if resume is not None:      # the case is in the folder, read under its lock (ancf.resume)
                from ancf.resume import check_folder
                if args.out is not None and Path(args.out).resolve() != Path(resume).resolve():
                    raise CaseError(f"--resume {resume} goes on in {resume} itself: leave out --out")
                check_folder(resume)
                out, case = resume, None
            elif args.case is None:
                raise CaseError("give a CASE (a bundled case name or a TOML file), or --resume DIR")
            else:
                case = load_case(args.case)
                if getattr(args, "mesh", None):
                    case = dataclasses.replace(case, mesh=Mesh(*args.mesh))
                for mesh in getattr(args, "meshes", None) or [(case.mesh.n1, case.mesh.n2)]:
                    budget.check(dataclasses.replace(case, mesh=Mesh(*mesh)))
        except (CaseError, ResumeError) as err:
            say(err)
            return 2
        extra = ({"meshes": args.meshes, "scheduler": args.scheduler, "workers": args.workers}
                 if command == "convergence" else
                 {"figures": figures, "writer": writer} if command == "run" else {})
        base = ({"command": command, "case": case.source, "title": case.title} if case is not None
                else {"command": command, "resumed": str(out)})
        code, message = 0, None
        with collect_warnings() as caught:
            try:
                with terminate_as_interrupt(), output_folder(out, base):
                    if resume is not None:
                        from ancf.resume import resume as go_on
                        go_on(out, args.case, args.mesh, progress=not args.quiet, figures=figures,
                              writer=writer)
                    else:
                        COMMANDS[command](case, out, progress=not args.quiet, **extra)
            except (OutputError, CaseError, ResumeError) as err:       # nothing was computed
                code, message = 2, str(err)
            except Interrupted as err:
                code, message = exit_code(err.signum), str(err)
            except KeyboardInterrupt as err:             # Ctrl-C or SIGTERM outside the steps
                signum = getattr(err, "signum", 2)
                code, message = exit_code(signum), f"interrupted ({'SIGTERM' if signum == 15 else 'SIGINT'})"
            except SimulationError as err:
                code, message = 1, str(err)
            except OSError as err:                       # a full disk, a folder removed mid-run
                code, message = 1, f"writing the results failed: {describe(err)}"
        for line in caught.lines():
            say(line)
        if message:
            say(message)
        return code
    return run


def _fit_damping(args):
    import csv

    import numpy as np

    from ancf.identify import drag_coefficients, fit_damping, peaks
    try:
        with open(args.csv, newline="") as fh:
            rows = list(csv.reader(fh))
        header = rows[0]
        if "t" not in header or args.column not in header:
            raise ValueError(f"{args.csv}: needs columns 't' and {args.column!r}; it has {', '.join(header)}")
        data = np.array(rows[1:], dtype=float)
        t, z = data[:, header.index("t")], data[:, header.index(args.column)]
        tp, A = peaks(t, z)
        omega0 = args.omega0 or (np.pi / np.mean(np.diff(tp)) if len(tp) > 2 else 0.0)
        fit = fit_damping(tp, A, omega0)
    except (OSError, ValueError) as err:
        print(f"ancf fit-damping: {err}", file=sys.stderr)
        return 2
    print(f"{len(tp)} peaks, omega0 = {fit.omega0:.6g} rad/s, A0 = {fit.A0:.6g}")
    print(f"beta1 = {fit.beta1:.6g} 1/s, beta2 = {fit.beta2:.6g} 1/m (rms misfit {fit.rms:.3g})")
    if args.mu:
        a1, a2 = drag_coefficients(fit.beta1, fit.beta2, args.mu)
        print(f"alpha1 = {a1:.6g} kg/(s m²), alpha2 = {a2:.6g} kg/m³ (mu = {args.mu:g} kg/m², eq. 36)")
    return 0


def _fit_modulus(args):
    from ancf.identify import youngs_modulus
    values = (args.frequency, args.length, args.thickness, args.density)
    if min(values) <= 0:
        print("ancf fit-modulus: --frequency, --length, --thickness and --density must be positive",
              file=sys.stderr)
        return 2
    E = youngs_modulus(*values, mode=args.mode)
    print(f"E = {E:.6g} Pa ({E / 1e9:.4g} GPa)")
    return 0


def _animate(args):
    from ancf.animate import AnimateError, animate
    try:
        path = animate(args.dir, args.field, args.view, args.out, progress=not args.quiet)
    except AnimateError as err:
        print(f"ancf animate: {err}", file=sys.stderr)
        return 2
    print(path)
    return 0


def _study(command, prepare, work):
    """A study command (sweep, fit, paper): prepare(args) validates everything before the
    output folder is touched (bad input: exit 2), work(args, prepared) returns the exit code;
    Ctrl-C / SIGTERM exit 130 / 143."""
    def run(args):
        from ancf.case import CaseError
        from ancf.guard import OutputError, exit_code, output_folder, terminate_as_interrupt
        try:
            prepared = prepare(args)
            with terminate_as_interrupt(), output_folder(args.out, {"command": command}):
                return work(args, prepared)
        except (CaseError, OutputError) as err:
            print(f"ancf {command}: {err}", file=sys.stderr)
            return 2
        except KeyboardInterrupt as err:
            signum = getattr(err, "signum", 2)
            print(f"ancf {command}: interrupted; run the same command again to go on", file=sys.stderr)
            return exit_code(signum)
    return run


def _sweep_points(args):
    from ancf.case import CaseError
    from ancf.study import parse_set
    from ancf.sweep import plan, prepare
    sets = [parse_set(text) for text in args.set or ()]
    # the case's [sweep] table under the command line's options; the sweep records these
    sets, args.sample, args.n, args.seed = plan(args.case, sets, args.sample, args.n, args.seed)
    for key in (args.plot.split(",") if args.plot else []):
        if key not in [k for k, _ in sets]:
            raise CaseError(f"--plot {key}: not a swept key ({', '.join(k for k, _ in sets)})")
    return sets, prepare(args.case, sets, args.sample, args.n, args.seed)


def _sweep(args, prepared):
    from ancf.sweep import sweep
    sets, points = prepared
    along = args.plot.split(",") if args.plot else None
    s = sweep(args.case, sets, args.sample, args.n, args.seed, args.out, args.scheduler, args.workers,
              progress=not args.quiet, along=along, prepared=points)
    print(f"{s['n']} points: {s['ok']} ok, {s['failed']} failed ({s['reused']} reused from an earlier run); "
          f"{args.out}/sweep.csv")
    for i, error in s["errors"].items():
        print(f"ancf sweep: point {i} failed: {error}", file=sys.stderr)
    return 1 if s["failed"] else 0


def _window(text):
    try:
        t0, t1 = (float(v) for v in text.split(","))
        if t0 < t1:
            return t0, t1
    except ValueError:
        pass
    raise argparse.ArgumentTypeError(f"{text!r}: expected T0,T1 with T0 < T1 (s)")


def _fit_problem(args):
    from ancf.fit import Problem, read_measured
    t, y = read_measured(args.data, args.t, args.column, args.window)
    return Problem(args.case, [p.strip() for p in args.params.split(",")], t, y,
                   args.sim_column or args.column,
                   args.out)


def _fit(args, problem):
    from ancf.fit import FitError, fit
    try:
        r = fit(args.case, args.data, args.t, problem.column, problem.params, args.out, args.window,
                args.scheduler, args.workers, progress=not args.quiet, problem=problem)
    except FitError as err:
        print(f"ancf fit: {err}", file=sys.stderr)
        return 1
    for k, v in r["params"].items():
        print(f"{k} = {v:.6g} ± {r['stderr'][k]:.2g}")
    print(f"rms {r['rms']:.4g} after {r['n_simulations']} simulations ({r['message']}); {args.out}/fit.json")
    return 0


def _paper(args, prepared):
    from ancf.paper import paper
    from ancf.solvers import SimulationError
    try:
        n = paper(args.out, args.scheduler, args.workers, short=args.short, progress=not args.quiet)
    except SimulationError as err:
        print(f"ancf paper: {err}", file=sys.stderr)
        return 1
    print(f"{args.out}/report.md ({n['wall_time_s']:.0f} s)")
    return 0


def _cluster_options(s):
    s.add_argument("--scheduler", help="an existing Dask cluster, tcp://HOST:PORT (default: "
                   "$DASK_SCHEDULER_ADDRESS, else a local cluster of one process per core)")
    s.add_argument("--workers", type=int, help="worker processes of the local cluster (default: the cores)")


def parser():
    p = argparse.ArgumentParser(prog="ancf", description="ANCF thin-plate simulation")
    sub = p.add_subparsers(dest="command", required=True)
    for name, text in (("run", "dynamic simulation, with a progress bar"),
                       ("static", "static equilibrium (load steps)"),
                       ("modes", "natural frequencies (Hz) and mode shapes")):
        s = sub.add_parser(name, help=text)
        s.add_argument("case", nargs="?" if name == "run" else None,
                       help="a bundled case name (see `ancf cases`) or a TOML file")
        s.add_argument("--out", default=None if name == "run" else "out", help="output folder (default: out)")
        if name == "run":
            s.add_argument("--resume", metavar="DIR", help="go on with the interrupted or failed run in DIR "
                           "to its t_end (its case is kept in DIR; a CASE given must be the same)")
        s.add_argument("--quiet", action="store_true", help="no progress bar")
        s.add_argument("--mesh", type=mesh_option, help="override [mesh]: N1xN2, e.g. 8x2")
        s.set_defaults(func=_simulation(name))
    s = sub.add_parser("convergence", help="run a case on several meshes and compare (the paper's study)")
    s.add_argument("case", help="a bundled case name or a TOML file")
    s.add_argument("--meshes", type=lambda t: [mesh_option(m) for m in t.split(",")],
                   default=[(2, 2), (4, 2), (6, 2), (8, 2)], help="comma-separated, default 2x2,4x2,6x2,8x2")
    s.add_argument("--out", default="out", help="output folder (default: out)")
    s.add_argument("--quiet", action="store_true", help="no progress bars")
    _cluster_options(s)
    s.set_defaults(func=_simulation("convergence"))
    f = sub.add_parser("fit-damping", help="β1, β2 (and the plate's α1, α2) from a decaying oscillation")
    f.add_argument("csv", help="a CSV with a t column, e.g. a run's points.csv or measured data")
    f.add_argument("--column", default="z1", help="the oscillating column (default z1)")
    f.add_argument("--omega0", type=float, help="natural frequency, rad/s (default: from the peaks)")
    f.add_argument("--mu", type=float, default=None, help="plate mass per area, kg/m² (gives α1, α2)")
    f.set_defaults(func=_fit_damping)
    e = sub.add_parser("fit-modulus", help="Young's modulus from a clamped strip's frequency (eq. 37)")
    e.add_argument("--frequency", type=float, required=True, help="Hz")
    e.add_argument("--length", type=float, required=True, help="m")
    e.add_argument("--thickness", type=float, required=True, help="m")
    e.add_argument("--density", type=float, required=True, help="kg/m³")
    e.add_argument("--mode", type=int, default=1, choices=(1, 2))
    e.set_defaults(func=_fit_modulus)
    g = sub.add_parser("generate", help="regenerate kernels from derive/ + templates/ and rebuild")
    g.add_argument("--check", action="store_true", help="exit 1 when generated/ is stale")
    g.add_argument("--curvature", choices=("cubed", "unit"),
                   help="curvature normalisation |n|³ (paper) or |n|; kept in generated/formulation.json")
    g.add_argument("--root", help="the ancf checkout (default: found from the current folder)")
    g.add_argument("--no-build", action="store_true", help="write generated/ but do not compile")
    g.set_defaults(func=_generate)
    a = sub.add_parser("animate", help="a GIF (or MP4, with ffmpeg) of a run's frames, coloured by a field")
    a.add_argument("dir", help="a run's output folder (with plate.pvd and vtk/)")
    a.add_argument("--field", default="displacement",
                   help="a frame field (README: Fields), a vector's magnitude or name_x|y|z "
                        "(default: displacement)")
    a.add_argument("--view", default="iso", choices=("front", "side", "iso"), help="camera (default: iso)")
    a.add_argument("--out", help="the file, .gif or .mp4 (default: DIR/animation.gif)")
    a.add_argument("--quiet", action="store_true", help="no progress bar")
    a.set_defaults(func=_animate)
    c = sub.add_parser("cases", help="list the bundled cases")
    c.set_defaults(func=_cases)
    w = sub.add_parser("sweep", help="a case over a grid or sample of key values, runs as Dask tasks")
    w.add_argument("case", help="a bundled case name or a TOML file")
    w.add_argument("--set", action="append", metavar="KEY=V1,V2,...",
                   help="a key path (material.E, damping.alpha1, body[0].mass, mesh.n1, solver.dt) and "
                        "its values; LO,HI with --sample random|lhs; repeat for more keys; replaces "
                        "or adds to the case's [sweep.set] (default: the case's [sweep] table)")
    w.add_argument("--sample", choices=("grid", "random", "lhs"),
                   help="grid: every combination (default, or the [sweep] table's); random / lhs: "
                        "--n points in the ranges")
    w.add_argument("--n", type=int, help="points of a random or Latin-hypercube sample")
    w.add_argument("--seed", type=int, help="of the random / lhs sample (default 0, or the [sweep] table's)")
    w.add_argument("--out", default="out", help="output folder (default: out)")
    w.add_argument("--plot", metavar="KEY[,KEY2]",
                   help="the keys sweep.png draws against (default: the first two)")
    w.add_argument("--quiet", action="store_true", help="no progress bar")
    _cluster_options(w)
    w.set_defaults(func=_study("sweep", _sweep_points, _sweep))
    f = sub.add_parser("fit", help="case parameters fitted to a measured history, each residual a simulation")
    f.add_argument("case", help="a bundled case name or a TOML file; its values are the start")
    f.add_argument("--data", required=True, help="the measured CSV (with a header)")
    f.add_argument("--t", default="t", help="its time column (default t)")
    f.add_argument("--column", required=True, help="its measured column, e.g. z1")
    f.add_argument("--sim-column", help="the points.csv column it is compared with (default: --column)")
    f.add_argument("--params", required=True,
                   help="comma-separated key paths, e.g. damping.alpha1,damping.alpha2")
    f.add_argument("--window", type=_window, help="T0,T1: fit only these times (s)")
    f.add_argument("--out", default="out", help="output folder (default: out)")
    f.add_argument("--quiet", action="store_true", help="no progress lines")
    _cluster_options(f)
    f.set_defaults(func=_study("fit", _fit_problem, _fit))
    r = sub.add_parser("paper",
                       help="the paper's study: convergence, free and loaded plate, E and damping; report.md")
    r.add_argument("--out", default="out/paper", help="output folder (default: out/paper)")
    r.add_argument("--short", action="store_true",
                   help="shortened spans (CI): the loaded plate over 0.6 s (its first swing)")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    _cluster_options(r)
    r.set_defaults(func=_study("paper", lambda args: None, _paper))
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    return args.func(args)


def console(argv=None):
    """The `ancf` command (and `python -m ancf.cli`): main(argv), then an exit that skips the
    interpreter's teardown of its modules and objects, 0.1 s on this 2-core VM (most of it
    NumPy's and SciPy's; the loaded plate's whole command takes 1.3 s). Nothing it would do
    is left undone: the atexit handlers run (multiprocessing's, which ends daemonic
    children, among them), the standard streams are flushed (output that cannot be written
    makes the exit code 120, as Python's own exit does), and each file a command writes is
    closed before main returns."""
    try:
        code = main(argv)
    except SystemExit as stop:      # argparse's --help and usage errors
        code = stop.code
    atexit._run_exitfuncs()         # (what sys.exit would run first; CPython has no public name for it)
    if code is not None and not isinstance(code, int):
        print(code, file=sys.stderr)
        code = 1
    for stream in (sys.stdout, sys.stderr):
        try:
            if stream is not None and not stream.closed:
                stream.flush()
        except BrokenPipeError:     # the reader has gone (`ancf cases | head -1`): nothing is lost to it
            pass
        except OSError as err:      # a full disk, say: the output is not whole
            try:
                print(f"ancf: the standard output could not be written: {err}", file=sys.__stderr__)
            except (OSError, AttributeError):
                pass
            code = code or 120
    os._exit(code or 0)


if __name__ == "__main__":
    console()
