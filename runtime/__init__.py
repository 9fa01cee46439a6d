"""ancf: flexible multibody dynamics with the absolute nodal coordinate formulation.

The Python API does everything the command line does:

    import ancf
    case = ancf.load_case("free_plate")          # or ancf.parse_case({...})
    model = ancf.PlateModel.from_case(case)      # or ancf.PlateModel(a, b, h, n1, n2, ...)
    u = ancf.solve_static(model).u
    f = ancf.natural_modes(model, 6).frequencies_hz
    ancf.run(case, out="out")                    # ancf.static(...), ancf.modes(...)
"""
__version__ = "0.1.0"

from ancf.case import CaseError, Damping, bundled_cases, load_case, parse_case  # noqa: E402
from ancf.commands import modes, run, simulate, static  # noqa: E402
from ancf.dynamic import Integrator  # noqa: E402
from ancf.element import PlateElement  # noqa: E402
from ancf.model import PlateModel  # noqa: E402
from ancf.solvers import SimulationError, natural_modes, solve_static  # noqa: E402

__all__ = ["CaseError", "Damping", "Integrator", "PlateElement", "PlateModel", "SimulationError",
           "bundled_cases", "load_case", "modes", "natural_modes", "parse_case", "run", "simulate",
           "solve_static", "static"]
