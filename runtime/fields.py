"""Fields of the plate at material points, and the rigid bodies' frames, for output.

Strain and curvature come from the generated kernel (strain_curvature_many: the same
expressions as the element's energy); forces and moments apply the law of that energy,
W = (6/h²) Q(ε) + ½ Q(κ) (derive/energy.py), as N = ∂W/∂ε and M = ∂W/∂κ in tensor
components (W = ½ Σ_ij N_ij ε_ij + ½ Σ_ij M_ij κ_ij, with ε21 = ε12, κ21 = κ12):

    M11 = D11 κ11 + D¹¹₂₂ κ22,   M22 = D¹¹₂₂ κ11 + D22 κ22,   M12 = D12 κ12,
    N = (12/h²) × the same law on ε.

The stress through the thickness is the plane-stress law on the Kirchhoff strain
ε − ζ κ at the distance ζ along the normal n = r_,1 × r_,2: σ(ζ) = N/h − 12 ζ M/h³, so
the top surface (ζ = +h/2, the side n points to) carries N/h − 6M/h² and the bottom
N/h + 6M/h². All tensor components are in the material directions p1, p2 (second
Piola–Kirchhoff: at the plate's small strains, the stress in the deformed plate's frame).
"""
import numpy as np

from ancf.kernels import ORDERS, strain_curvature_many

VECTOR = ("x", "y", "z")
# name: (components, unit, what it is). Scalars have components (), vectors x, y, z.
FIELDS = {
    "displacement": (VECTOR, "m", "r − r0 of the mid-surface"),
    "velocity": (VECTOR, "m/s", "ṙ of the mid-surface"),
    "eps11": ((), "1", "Green membrane strain (r_,1·r_,1 − 1)/2"),
    "eps22": ((), "1", "Green membrane strain (r_,2·r_,2 − 1)/2"),
    "eps12": ((), "1", "Green membrane shear strain r_,1·r_,2/2 (tensor: half the angle change)"),
    "kappa11": ((), "1/m", "curvature r_,11·n/|n|³ (|n| with the unit normalisation)"),
    "kappa22": ((), "1/m", "curvature r_,22·n/|n|³"),
    "kappa12": ((), "1/m", "twist r_,12·n/|n|³"),
    "N11": ((), "N/m", "membrane force per unit length (12/h²)(D11 ε11 + D¹¹₂₂ ε22)"),
    "N22": ((), "N/m", "membrane force per unit length (12/h²)(D¹¹₂₂ ε11 + D22 ε22)"),
    "N12": ((), "N/m", "membrane shear force per unit length (12/h²) D12 ε12"),
    "M11": ((), "N·m/m", "bending moment per unit length D11 κ11 + D¹¹₂₂ κ22"),
    "M22": ((), "N·m/m", "bending moment per unit length D¹¹₂₂ κ11 + D22 κ22"),
    "M12": ((), "N·m/m", "twisting moment per unit length D12 κ12"),
    "von_mises_top": ((), "Pa", "von Mises stress of N/h − 6M/h² (surface on the side of n)"),
    "von_mises_bottom": ((), "Pa", "von Mises stress of N/h + 6M/h²"),
}


def columns(name):
    """Column names of a field: the name itself, or name_x, name_y, name_z."""
    comps = FIELDS[name][0]
    return [f"{name}_{c}" for c in comps] if comps else [name]


def velocity_of(model, v):
    """Global coordinate velocities: v where free, 0 where a boundary condition fixes them
    (full() is affine, x0 at the fixed coordinates, so the difference removes x0)."""
    return model.full(v) - model.full(np.zeros_like(v))


def resultants(law, v):
    """The energy's law on (n, 3) components (11, 22, 12): Σ D_ijkl v_kl per row."""
    D11, D22, D12, D1122 = law
    return np.stack([D11 * v[:, 0] + D1122 * v[:, 1], D1122 * v[:, 0] + D22 * v[:, 1], D12 * v[:, 2]], axis=1)


def von_mises(s):
    """Plane-stress von Mises of (n, 3) components (σ11, σ22, σ12)."""
    return np.sqrt(s[:, 0] ** 2 - s[:, 0] * s[:, 1] + s[:, 1] ** 2 + 3 * s[:, 2] ** 2)


class Positions:
    """x ↦ P x for a sparse point map P (ancf.model.PlateModel.point_matrix), through the few
    columns P uses as a dense block: a row a step is recorded, and a sparse product costs
    more than the rest of writing it."""

    DENSE_MAX = 200_000      # entries of the dense block; beyond, the sparse product

    def __init__(self, P):
        self.cols = np.unique(P.indices)
        small = P.shape[0] * len(self.cols) <= self.DENSE_MAX
        self.block = P[:, self.cols].toarray() if small else P[:, self.cols].tocsr()

    def __call__(self, x):
        return (self.block @ x[self.cols]).reshape(-1, 3)


class FieldSampler:
    """All FIELDS at fixed material points of a model (a PlateModel or a Mechanism)."""

    def __init__(self, model, points):
        self.model = model
        plate = model.plate
        self.n = len(points)
        self.h, self.law = plate.h, tuple(float(d) for d in plate.rigidities)
        self.P = plate.point_matrix(points)
        # The kernel's local vectors q = (r_,1, r_,2, r_,11, r_,12, r_,22), in its ORDERS.
        self.Q = [plate.point_matrix(points, order) for order in ORDERS]
        self.positions = Positions(self.P)
        self.ref = self.positions(plate.x0)

    def evaluate(self, x, xdot=None):
        """{name: (n,) or (n, 3)} at global coordinates x (and their velocities xdot, when
        given: without them there is no "velocity")."""
        q = np.ascontiguousarray(np.hstack([(B @ x).reshape(-1, 3) for B in self.Q]))
        sc = np.empty((self.n, 6))
        strain_curvature_many(q, sc)
        eps, kap = sc[:, :3], sc[:, 3:]
        N = 12.0 / self.h**2 * resultants(self.law, eps)
        M = resultants(self.law, kap)
        out = {"displacement": self.positions(x) - self.ref}
        if xdot is not None:
            out["velocity"] = self.positions(xdot)
        for k, c in enumerate(("11", "22", "12")):
            out["eps" + c], out["kappa" + c] = eps[:, k], kap[:, k]
            out["N" + c], out["M" + c] = N[:, k], M[:, k]
        out["von_mises_top"] = von_mises(N / self.h - 6.0 * M / self.h**2)
        out["von_mises_bottom"] = von_mises(N / self.h + 6.0 * M / self.h**2)
        return out


def body_frames(model, q):
    """[(origin = centre of mass, A with the body axes as columns, size or None)] of the
    model's rigid bodies at coordinates q (none for a bare plate)."""
    bodies = model.bodies
    if not bodies:
        return []
    return list(zip(model.body_positions(q), model.body_rotations(q), [b.size for b in bodies]))


# The 8 corners of a box in VTK hexahedron order (bottom face counter-clockwise, then top).
_CORNERS = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                     [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=float) / 2


def body_mesh(frames, axis_length):
    """The bodies as one meshio.Mesh: per body its origin (a vertex), its three axes (lines
    of length axis_length, or the box's largest edge) and, with a size, its box (a
    hexahedron). Point data "body" (1, 2, ...) and "axis" (0 at the origin and box corners,
    1-3 at the axis ends) tell the points apart; e1, e2, e3 hold the axes at every point."""
    import meshio
    pts, vert, lines, hexes, body, axis, e = [], [], [], [], [], [], []
    for k, (origin, A, size) in enumerate(frames):
        base = len(pts)
        length = max(size) if size else axis_length
        block = [origin] + [origin + length * A[:, i] for i in range(3)]
        vert.append([base])
        lines += [[base, base + i] for i in (1, 2, 3)]
        ids = [0, 1, 2, 3]
        if size:
            hexes.append(list(base + 4 + np.arange(8)))
            block += list(origin + (_CORNERS * np.asarray(size)) @ A.T)
            ids += [0] * 8
        pts += block
        body += [k + 1] * len(block)
        axis += ids
        e += [A.T] * len(block)
    cells = [("vertex", np.array(vert)),
             ("line", np.array(lines))] + ([("hexahedron", np.array(hexes))] if hexes else [])
    e = np.array(e)
    return meshio.Mesh(np.array(pts), cells, point_data={
        "body": np.array(body, dtype=np.int32), "axis": np.array(axis, dtype=np.int32),
        "e1": e[:, 0], "e2": e[:, 1], "e3": e[:, 2]})
