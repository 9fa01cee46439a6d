"""Damping of the plate (DESIGN.md section 2, (a)-(c); Yoo et al. 2004, sect. 4.1): the
models a case may name, and their forces Q_d(v) with ∂Q_d/∂v, from the case's `Damping`.

The compiled step (runtime/stepper.pyx) has the same forces and numbers the models in the
order of DAMPING_MODELS: append a new model, never reorder.
"""
import numpy as np

DAMPING_MODELS = ("none", "mass-proportional", "quadratic", "quadratic-mass")
# The parameters each model takes (a case gives exactly these; the others stay 0).
DAMPING_PARAMS = {"none": (), "mass-proportional": ("alpha",),
                  "quadratic": ("alpha1", "alpha2"), "quadratic-mass": ("beta1", "beta2")}


def check(damping):
    if damping.model not in DAMPING_MODELS:
        raise ValueError(f"damping model {damping.model!r}: expected one of {', '.join(DAMPING_MODELS)}")


def code(damping):
    """The model's number in the compiled step."""
    return DAMPING_MODELS.index(damping.model)


def coefficients(damping):
    return damping.alpha, damping.alpha1, damping.alpha2, damping.beta1, damping.beta2


def symmetric(damping):
    """Whether ∂Q_d/∂v is symmetric (the quadratic mass-weighted drag's is not)."""
    return damping.model != "quadratic-mass"


class DampingForces:
    """Q_d(v) and ∂Q_d/∂v of a plate (an ancf.model.PlateModel) under a `Damping` record."""

    def __init__(self, damping, plate):
        check(damping)
        self.damping, self.plate = damping, plate
        self.sbar = np.kron(plate.element.load(), np.eye(3))      # (3, 48)

    def __call__(self, v, jacobian=True):
        """(Q_d, ∂Q_d/∂v or None); v is the velocity of the plate's unknowns."""
        d, plate = self.damping, self.plate
        if d.model == "none":
            return np.zeros(plate.n), None
        if d.model == "mass-proportional":
            return d.alpha * (plate.M @ v), (d.alpha * plate.M if jacobian else None)
        mesh, sbar, assembler = plate.mesh, self.sbar, plate.assembler
        vfull = np.zeros(mesh.n_dof)
        vfull[plate.free] = v
        ve = vfull[mesh.dofs]                                       # (ne, 48)
        area = mesh.da * mesh.db
        vc = ve @ sbar.T / area                                     # mean velocity (ne, 3)
        speed = np.linalg.norm(vc, axis=1)
        unit = np.divide(vc, speed[:, None], out=np.zeros_like(vc), where=speed[:, None] > 0)
        if d.model == "quadratic":
            f = (d.alpha1 + d.alpha2 * speed)[:, None] * vc
            Q = f @ sbar
            if not jacobian:
                return assembler.vector(Q), None
            dfdv = ((d.alpha1 + d.alpha2 * speed)[:, None, None] * np.eye(3)
                    + d.alpha2 * speed[:, None, None] * unit[:, :, None] * unit[:, None, :])
            J = (sbar.T @ dfdv @ sbar) / area
        else:
            Mv = ve @ plate.element_mass                            # symmetric mass
            Q = (d.beta1 + d.beta2 * speed)[:, None] * Mv
            if not jacobian:
                return assembler.vector(Q), None
            J = ((d.beta1 + d.beta2 * speed)[:, None, None] * plate.element_mass
                 + d.beta2 * Mv[:, :, None] * (unit @ sbar)[:, None, :] / area)
        return assembler.vector(Q), assembler.matrix(J)
