"""Plain kernel specs for the templates: one CSE per kernel, printed (lhs, rhs) strings.

A spec is a dict of strings and numbers only, so templates do no SymPy work and the
input hash stamped on each generated file can be taken over its JSON form.
"""
import sympy as sp

from . import energy, hermite, mass, strain
from .printer import KernelPrinter, flop_count

DEFAULT_OPTIONS = {"curvature_normalization": "cubed"}


def pointwise(name, args, outputs, slots, doc):
    """CSE the outputs [(lhs, expr)] together and print them against the slot map.

    `args` is the C argument list of the emitted function (inputs, then outputs).
    """
    lhs = [l for l, _ in outputs]
    exprs = [e for _, e in outputs]
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("t"), order="none")
    printer = KernelPrinter(slots)
    ops = sum(flop_count(e) for _, e in temps) + sum(flop_count(e) for e in reduced)
    return {
        "name": name,
        "args": args,
        "doc": doc,
        "temporaries": [[printer.doprint(s), printer.doprint(e)] for s, e in temps],
        "outputs": [[l, printer.doprint(e)] for l, e in zip(lhs, reduced)],
        "ops": int(ops),
    }


def _slots(symbols, array):
    return {s: f"{array}[{i}]" for i, s in enumerate(symbols)}


QP = "const double* q, const double* P, "


def energy_kernels(normalization):
    """Energy density W, its gradient, and gradient + Hessian at one point."""
    q, params, W, grad, hess = energy.energy_derivatives(normalization)
    slots = {**_slots(q, "q"), **_slots(params, "P")}
    n = len(q)
    upper = [(f"H[{i * n + j}] = H[{j * n + i}]" if i != j else f"H[{i * n + j}]", e)
             for (i, j), e in hess.items()]
    return [
        pointwise("energy_density", QP + "double* W", [("W[0]", W)], slots, "W(q; P)"),
        pointwise("energy_gradient", QP + "double* g", [(f"g[{i}]", e) for i, e in enumerate(grad)], slots,
                  "∂W/∂q (15)"),
        pointwise("energy_hessian", QP + "double* g, double* H",
                  [(f"g[{i}]", e) for i, e in enumerate(grad)] + upper, slots,
                  "∂W/∂q (15) and ∂²W/∂q² (15×15, row-major, symmetric)"),
    ]


def strain_kernel(normalization):
    q, r = energy.local_vectors()
    vals = strain.green_strain(r[0], r[1]) + strain.curvature(*r, normalization)
    return pointwise("strain_curvature", "const double* q, double* out", [(f"out[{i}]", v) for i, v in enumerate(vals)],
                     _slots(q, "q"), "(ε11, ε22, ε12, κ11, κ22, κ12)")


def hermite_kernel():
    p, l = sp.symbols("p l", positive=True)
    s = hermite.beam_functions(p, l)
    rows = [sp.diff(f, p, order) for order in range(3) for f in s]
    return pointwise("hermite", "double p, double l, double* out", [(f"out[{i}]", sp.expand(e)) for i, e in enumerate(rows)],
                     {p: "p", l: "l"}, "s_k, s_k', s_k'' at p (12, order-major)")


def mass_kernels():
    a, b, mu = sp.symbols("a b mu", positive=True)
    M = mass.plate_mass(a, b, mu)
    upper = [(f"M[{k * 16 + m}] = M[{m * 16 + k}]" if k != m else f"M[{k * 17}]", M[k, m])
             for k in range(16) for m in range(k, 16)]
    sbar = mass.plate_load(a, b)
    slots = {a: "a", b: "b", mu: "mu"}
    return [
        pointwise("mass16", "double a, double b, double mu, double* M", upper, slots, "μ M̂_a ⊗ M̂_b (16×16); M = this ⊗ I3"),
        pointwise("load16", "double a, double b, double* out", [(f"out[{k}]", sbar[k]) for k in range(16)], slots,
                  "S̄ = ∫∫ S dP (16); Q_g = μ S̄ ⊗ g"),
    ]


def rigidity_kernel():
    E11, E22, G12, nu12, h = sp.symbols("E11 E22 G12 nu12 h", positive=True)
    D = energy.rigidities(E11, E22, G12, nu12, h)
    return pointwise("rigidities",
                     "double E11, double E22, double G12, double nu12, double h, double* out", [(f"out[{i}]", d) for i, d in enumerate(D)],
                     {E11: "E11", E22: "E22", G12: "G12", nu12: "nu12", h: "h"},
                     "(D11, D22, D12, D1122) of an orthotropic plate")


def plate_spec(options=None):
    """Everything the plate template renders, as plain data."""
    opts = {**DEFAULT_OPTIONS, **(options or {})}
    norm = opts["curvature_normalization"]
    if norm not in strain.NORMALIZATIONS:
        raise ValueError(f"curvature_normalization {norm!r}: expected one of {strain.NORMALIZATIONS}")
    kernels = energy_kernels(norm) + [strain_kernel(norm), hermite_kernel(), rigidity_kernel()]
    kernels += mass_kernels()
    return {
        "options": opts,
        "n_local": 15,
        "n_params": 5,
        "orders": [list(o) for o in hermite.LOCAL_VECTOR_ORDERS],
        "node_map": [[*hermite.node_of(k)[0], hermite.node_of(k)[1]] for k in range(16)],
        "kernels": {k["name"]: k for k in kernels},
    }
