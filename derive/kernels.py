"""Plain kernel specs for the templates: one CSE per kernel, printed (lhs, rhs) strings.

A spec is a dict of strings and numbers only, so templates do no SymPy work and the
input hash stamped on each generated file can be taken over its JSON form.
"""
import sympy as sp

from . import energy, hermite, mass, rigid, strain, van_der_pol
from .printer import KernelPrinter, flop_count

DEFAULT_OPTIONS = {"curvature_normalization": "cubed"}
# The element loop's stack buffers hold up to this many Gauss points along each side.
MAX_GAUSS = 10
# Gauss points the force loop evaluates ∂W at together (a SIMD register of doubles, AVX2):
# the pointwise gradient is straight-line scalar code, which the compiler puts on the vector
# lanes only when it is a loop over points.
LANES = 4
# The element loop holds its points' local vectors and gradients as rows of this many
# ([slot][point], all points of the rule padded to whole batches of LANES): the lanes kernels
# read and write them at a stride known to the compiler.
POINTS = -(-MAX_GAUSS * MAX_GAUSS // LANES) * LANES
# Gauss rules (points along p1, p2) the element loop is also compiled for, its short loops along
# a side unrolled: every square rule a plate element can have ([solver] gauss), the default
# 5 × 5 first. The loop for any rule (tables of other shapes, through ancf.kernels) runs at
# half their speed: its loops along a side have a length known only at run time.
FIXED_RULES = ((5, 5), (4, 4)) + tuple((n, n) for n in range(2, MAX_GAUSS + 1) if n not in (4, 5))
# Rows of the element tangent that each point's rank-5 update adds at once (divides the 16 shape
# functions).
K_BLOCK = 4
# Component pairs (c, cc), c <= cc, of the symmetric tangent's 3×3 blocks: the element loop
# computes these and mirrors the rest.
COMPONENT_PAIRS = tuple((c, c) for c in range(3)) + tuple((c, cc) for c in range(3) for cc in range(c + 1, 3))


def pointwise(name, args, outputs, slots, doc, lanes=None):
    """CSE the outputs [(lhs, expr)] together and print them against the slot map.

    `args` is the C argument list of the emitted function (inputs, then outputs). With
    `lanes` = (count, lane_slots, lane_lhs), the same CSE is printed a second time for
    `count` points at once: lane_slots maps the point's symbols to slots indexed by the
    loop variable `lane`, lane_lhs are the outputs' slots likewise.
    """
    lhs = [l for l, _ in outputs]
    exprs = [e for _, e in outputs]
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("t"), order="none")
    printer = KernelPrinter(slots)
    ops = sum(flop_count(e) for _, e in temps) + sum(flop_count(e) for e in reduced)
    spec = {
        "name": name,
        "args": args,
        "doc": doc,
        "temporaries": [[printer.doprint(s), printer.doprint(e)] for s, e in temps],
        "outputs": [[l, printer.doprint(e)] for l, e in zip(lhs, reduced)],
        "ops": int(ops),
    }
    if lanes:
        count, lane_slots, lane_lhs = lanes
        lp = KernelPrinter(lane_slots)
        spec["lanes"] = {"count": count,
                         "temporaries": [[lp.doprint(s), lp.doprint(e)] for s, e in temps],
                         "outputs": [[l, lp.doprint(e)] for l, e in zip(lane_lhs, reduced)]}
    return spec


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
    lane_slots = {**{s: f"q[{i * POINTS} + lane]" for i, s in enumerate(q)}, **_slots(params, "P")}
    return [
        pointwise("energy_density", QP + "double* W", [("W[0]", W)], slots, "W(q; P)",
                  lanes=(LANES, lane_slots, ["W[lane]"])),
        pointwise("energy_gradient", QP + "double* g", [(f"g[{i}]", e) for i, e in enumerate(grad)], slots,
                  "∂W/∂q (15)", lanes=(LANES, lane_slots, [f"g[{i * POINTS} + lane]" for i in range(n)])),
        pointwise("energy_hessian", QP + "double* g, double* H",
                  [(f"g[{i}]", e) for i, e in enumerate(grad)] + upper, slots,
                  "∂W/∂q (15) and ∂²W/∂q² (15×15, row-major, symmetric)",
                  lanes=(LANES, lane_slots, [f"g[{i * POINTS} + lane]" for i in range(n)] + [
                      (f"H[{(i * n + j) * LANES} + lane] = H[{(j * n + i) * LANES} + lane]" if i != j
                       else f"H[{(i * n + j) * LANES} + lane]") for (i, j) in hess])),
    ]


def strain_kernel(normalization):
    q, r = energy.local_vectors()
    vals = strain.green_strain(r[0], r[1]) + strain.curvature(*r, normalization)
    return pointwise("strain_curvature", "const double* q, double* out",
                     [(f"out[{i}]", v) for i, v in enumerate(vals)],
                     _slots(q, "q"), "(ε11, ε22, ε12, κ11, κ22, κ12)")


def hermite_kernel():
    p, l = sp.symbols("p l", positive=True)
    s = hermite.beam_functions(p, l)
    rows = [sp.diff(f, p, order) for order in range(3) for f in s]
    return pointwise("hermite", "double p, double l, double* out",
                     [(f"out[{i}]", sp.expand(e)) for i, e in enumerate(rows)],
                     {p: "p", l: "l"}, "s_k, s_k', s_k'' at p (12, order-major)")


def mass_kernels():
    a, b, mu = sp.symbols("a b mu", positive=True)
    M = mass.plate_mass(a, b, mu)
    upper = [(f"M[{k * 16 + m}] = M[{m * 16 + k}]" if k != m else f"M[{k * 17}]", M[k, m])
             for k in range(16) for m in range(k, 16)]
    sbar = mass.plate_load(a, b)
    slots = {a: "a", b: "b", mu: "mu"}
    return [
        pointwise("mass16", "double a, double b, double mu, double* M", upper, slots,
                  "μ M̂_a ⊗ M̂_b (16×16); M = this ⊗ I3"),
        pointwise("load16", "double a, double b, double* out", [(f"out[{k}]", sbar[k]) for k in range(16)],
                  slots,
                  "S̄ = ∫∫ S dP (16); Q_g = μ S̄ ⊗ g"),
    ]


def rigidity_kernel():
    E11, E22, G12, nu12, h = sp.symbols("E11 E22 G12 nu12 h", positive=True)
    D = energy.rigidities(E11, E22, G12, nu12, h)
    return pointwise("rigidities",
                     "double E11, double E22, double G12, double nu12, double h, double* out",
                     [(f"out[{i}]", d) for i, d in enumerate(D)],
                     {E11: "E11", E22: "E22", G12: "G12", nu12: "nu12", h: "h"},
                     "(D11, D22, D12, D1122) of an orthotropic plate")


# Body orientation parametrisations: kernel-name suffix, coordinate count.
ORIENTATIONS = {"euler-parameters": ("", 4), "cardan": ("_cardan", 3)}


def _orientation(kind):
    suffix, n = ORIENTATIONS[kind]
    q, qd, qdd = (sp.symbols(f"{name}0:{n}", real=True) for name in ("p", "pd", "pdd"))
    J = sp.symbols("J0:3", positive=True)
    if kind == "euler-parameters":
        A, T = rigid.rotation(sp.Matrix(q)), rigid.rotational_kinetic_energy(list(q), list(qd), J)
    else:
        A, T = rigid.cardan_rotation(q), rigid.cardan_kinetic_energy(q, qd, J)
    return suffix, n, q, qd, qdd, J, A, T


def body_kernels(kind):
    """Rotational dynamics: the inertia force and its three Jacobians, the frame and T."""
    suffix, n, p, pd, pdd, J, A, T = _orientation(kind)
    slots = {**_slots(p, "p"), **_slots(pd, "pd"), **_slots(pdd, "pdd"), **_slots(J, "J")}
    F = rigid.rotational_inertia_force(list(p), list(pd), list(pdd), J, T)
    outs = [(f"F[{i}]", f) for i, f in enumerate(F)]
    for name, wrt in (("Fq", p), ("Fv", pd), ("Fa", pdd)):
        outs += [(f"{name}[{n * i + j}]", sp.diff(F[i], wrt[j])) for i in range(n) for j in range(n)]
    return [
        pointwise(f"body_inertia{suffix}", "const double* p, const double* pd, const double* pdd, "
                  "const double* J, double* F, double* Fq, double* Fv, double* Fa", outs, slots,
                  f"{kind}: F = d/dt ∂T/∂q̇ − ∂T/∂q and ∂F/∂q, ∂F/∂q̇, ∂F/∂q̈ ({n}×{n} each)"),
        pointwise(f"body_frame{suffix}",
                  "const double* p, const double* pd, const double* J, double* A, double* T",
                  [(f"A[{i}]", A[i // 3, i % 3]) for i in range(9)] + [("T[0]", T)], slots,
                  f"{kind}: A (3×3, row-major) and the rotational kinetic energy"),
    ]


def joint_kernel(kind):
    """The eleven joint rows and their exact Jacobian in x = (r_i, τ1, τ2, r_j, orientation)."""
    suffix, n, p, *_ , A, _ = _orientation(kind)
    x = sp.symbols(f"x0:{12 + n}", real=True)
    c = sp.symbols("c0:12", real=True)
    ri, t1, t2, rj = (sp.Matrix(x[3 * k:3 * k + 3]) for k in range(4))
    offset, c1, c2, axis = (sp.Matrix(c[3 * k:3 * k + 3]) for k in range(4))
    Aj = A.subs(dict(zip(p, x[12:])))
    rows = rigid.joint_constraints(ri, t1, t2, rj, Aj, offset, c1, c2, axis)
    outs = [(f"phi[{i}]", f) for i, f in enumerate(rows)]
    outs += [(f"Jx[{(12 + n) * i + j}]", sp.diff(f, x[j])) for i, f in enumerate(rows) for j in range(12 + n)]
    kernel = pointwise(f"joint{suffix}", "const double* x, const double* c, double* phi, double* Jx", outs,
                       {**_slots(x, "x"), **_slots(c, "c")},
                       f"{kind}: joint rows f1 (3), f2 (3), revolute (2), body closure (3) and ∂/∂x "
                       f"(11×{12 + n}); c = (r_ij, c1, c2, axis)")
    kernel["rows"] = len(rows)
    return kernel


def _plate_group(norm):
    return energy_kernels(norm) + [strain_kernel(norm), hermite_kernel(), rigidity_kernel()] + mass_kernels()


# Independent pieces of the derivation, dearest first, so that a pool of workers
# (one per core) finishes them together.
_TASKS = (("multibody", body_kernels, ("cardan",)), ("multibody", joint_kernel, ("euler-parameters",)),
          ("multibody", joint_kernel, ("cardan",)), ("kernels", _plate_group, None),
          ("multibody", body_kernels, ("euler-parameters",)))


def _run(task, norm):
    _, fn, args = task
    out = fn(*(args if args is not None else (norm,)))
    return out if isinstance(out, list) else [out]


def plate_spec(options=None, workers=1):
    """Everything the templates render, as plain data; `workers` > 1 derives the
    independent kernels in that many processes (the result is the same)."""
    opts = {**DEFAULT_OPTIONS, **(options or {})}
    norm = opts["curvature_normalization"]
    if norm not in strain.NORMALIZATIONS:
        raise ValueError(f"curvature_normalization {norm!r}: expected one of {strain.NORMALIZATIONS}")
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor
        with ProcessPoolExecutor(workers) as pool:
            results = list(pool.map(_run, _TASKS, [norm] * len(_TASKS)))
    else:
        results = [_run(t, norm) for t in _TASKS]
    groups = {"kernels": [], "multibody": []}
    for (group, _, _), kernels in zip(_TASKS, results):
        groups[group] += kernels
    order = {"kernels": None, "multibody": [f"{k}{s}" for s, _ in ORIENTATIONS.values()
                                            for k in ("body_inertia", "body_frame", "joint")]}
    multibody = {k["name"]: k for k in groups["multibody"]}
    return {
        "options": opts,
        "n_local": 15,
        "n_params": 5,
        "orders": [list(o) for o in hermite.LOCAL_VECTOR_ORDERS],
        "node_map": [[*hermite.node_of(k)[0], hermite.node_of(k)[1]] for k in range(16)],
        "max_gauss": MAX_GAUSS,
        "lanes": LANES,
        "points": POINTS,
        "fixed_rules": [list(r) for r in FIXED_RULES],
        "k_block": K_BLOCK,
        "pairs": [list(p) for p in COMPONENT_PAIRS],
        "buffers": element_loop(),
        "kernels": {k["name"]: k for k in groups["kernels"]},
        "multibody": {name: multibody[name] for name in order["multibody"]},
        "orientations": [{"kind": kind, "suffix": sfx, "n": n} for kind, (sfx, n) in ORIENTATIONS.items()],
        "joints": {kind: list(rows) for kind, rows in rigid.JOINT_ROW_GROUPS.items()},
        # Exact rationals of the damping model's auxiliary problem (sect. 4.1).
        "constants": {"mass_coefficient": _fraction(van_der_pol.mass_coefficient()),
                      "cubic_coefficient": _fraction(van_der_pol.cubic_coefficient()),
                      "drag_ratio": _fraction(van_der_pol.drag_ratio())},
    }


def element_loop():
    """The sizes of the element loop's buffers, named for the template: N[d][k] (B = N ⊗ I3
    at a point), HB[d][pair][l], and the tangent Kl[k][pair][l] in rows of `pair_row`."""
    shape, vectors, pairs = hermite.N_SHAPE, len(hermite.LOCAL_VECTOR_ORDERS), len(COMPONENT_PAIRS)
    return {"n_shape": shape, "n_vectors": vectors, "pair_row": pairs * shape,
            "N": vectors * shape, "HB": vectors * pairs * shape, "Kl": shape * pairs * shape}


def _fraction(r):
    r = sp.Rational(r)
    return [int(r.p), int(r.q)]
