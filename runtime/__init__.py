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

import importlib

# Where each public name lives. They are imported on first use (PEP 562), so that `import
# ancf` and `ancf generate` work before the generated kernels are built (the case and the
# models read them at import).
_PUBLIC = {
    "CaseError": "case", "Damping": "case", "bundled_cases": "case", "load_case": "case",
    "parse_case": "case", "modes": "commands", "run": "commands", "simulate": "commands",
    "static": "commands", "Integrator": "dynamic", "PlateElement": "element", "PlateModel": "model",
    "SimulationError": "solvers", "natural_modes": "solvers", "solve_static": "solvers",
}
__all__ = sorted(_PUBLIC)


def __getattr__(name):
    if name not in _PUBLIC:
        raise AttributeError(f"module 'ancf' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"ancf.{_PUBLIC[name]}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_PUBLIC))
