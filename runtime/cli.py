"""The `ancf` command line (DESIGN.md section 5)."""
import argparse
import sys


def _generate(args):
    from ancf.generate import GenerateError, generate
    options = {}
    if args.curvature:
        options["curvature_normalization"] = args.curvature
    try:
        return generate(args.root, options, check=args.check, rebuild=not args.no_build)
    except GenerateError as err:
        print(f"ancf generate: {err}", file=sys.stderr)
        return 2


def _cases(args):
    from ancf.case import bundled_cases
    for name, description in bundled_cases():
        print(f"{name:16s} {description}")
    return 0


def _simulation(command):
    def run(args):
        from ancf.case import CaseError, load_case
        from ancf.commands import COMMANDS, SimulationError
        try:
            case = load_case(args.case)
        except CaseError as err:
            print(f"ancf {command}: {err}", file=sys.stderr)
            return 2
        try:
            COMMANDS[command](case, args.out, progress=not args.quiet)
        except (CaseError, SimulationError) as err:
            print(f"ancf {command}: {err}", file=sys.stderr)
            return 1
        return 0
    return run


def parser():
    p = argparse.ArgumentParser(prog="ancf", description="ANCF thin-plate simulation")
    sub = p.add_subparsers(dest="command", required=True)
    for name, text in (("run", "dynamic simulation, with a progress bar"),
                       ("static", "static equilibrium (load steps)"),
                       ("modes", "natural frequencies (Hz) and mode shapes")):
        s = sub.add_parser(name, help=text)
        s.add_argument("case", help="a bundled case name (see `ancf cases`) or a TOML file")
        s.add_argument("--out", default="out", help="output folder (default: out)")
        s.add_argument("--quiet", action="store_true", help="no progress bar")
        s.set_defaults(func=_simulation(name))
    g = sub.add_parser("generate", help="regenerate kernels from derive/ + templates/ and rebuild")
    g.add_argument("--check", action="store_true", help="exit 1 when generated/ is stale")
    g.add_argument("--curvature", choices=("cubed", "unit"),
                   help="curvature normalisation |n|³ (paper) or |n|; kept in generated/formulation.json")
    g.add_argument("--root", help="the ancf checkout (default: found from the current folder)")
    g.add_argument("--no-build", action="store_true", help="write generated/ but do not compile")
    g.set_defaults(func=_generate)
    c = sub.add_parser("cases", help="list the bundled cases")
    c.set_defaults(func=_cases)
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
