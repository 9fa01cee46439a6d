"""What the solvers (ancf.dynamic, ancf.solvers) need of a system, and the system of a case.

A system has coordinates q: the plate's unknowns (the coordinates no boundary condition
fixes), then, with rigid bodies, each body's centre of mass and orientation; and m
constraints Φ(q) = 0 with multipliers λ. `PlateModel` (ancf.model: m = 0, its boundary
conditions eliminated) and `Mechanism` (ancf.multibody: the plate with rigid bodies and
joints) are the two systems.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, Sequence

import numpy as np


@dataclass
class Residual:
    """What a system gives the integrator at one Newton iterate."""
    r: np.ndarray            # M q̈ + f(q, v) + Φ_qᵀ λ − load·F
    phi: np.ndarray          # constraint values Φ(q)
    A: object                # β′ M + γ′ C + K (+ constraint Hessian term), sparse, or None
    J: object                # Φ_q, sparse, or None when there are no constraints
    scale: float             # force scale of this iterate: max(|F|, |Q|, |M q̈|)
    power: float             # damping power Q_dᵀ v
    external: float = 0.0    # |applied loads|: a scale that does not depend on the iterate


class System(Protocol):
    """The contract between a system and the solvers. Arrays are over q (length n) unless
    said otherwise; `plate` is the system's plate (a PlateModel is its own), `bodies` its
    rigid bodies (ancf.multibody.RigidBody; none for a bare plate)."""
    n: int                   # coordinates
    m: int                   # constraints
    length: float            # the plate's size (m): the scale of position tolerances
    symmetric: bool          # whether the Newton matrix is symmetric
    plate: object            # the PlateModel: mesh, point_matrix, surface_grid, x0, ...
    bodies: Sequence

    def q0(self) -> np.ndarray:
        """The reference state (the plate flat, the bodies where attached)."""

    def full(self, q) -> np.ndarray:
        """The plate's global nodal coordinates (fixed ones at their reference values)."""

    def residual(self, q, v, acc, lam, beta_prime, gamma_prime, tangent=True, load=1.0) -> Residual:
        """The equations of motion at an iterate: q, v and acc = q̈ the state, lam the
        multipliers; beta_prime = ∂q̈/∂q and gamma_prime = ∂v/∂q of the integrator weigh the
        Newton matrix A = β′M + γ′C + K; without `tangent` no A is assembled; `load` scales
        the dead loads (static load steps)."""

    def mass_matrix(self, q, v=None):
        """∂(M q̈)/∂q̈ at (q, v), sparse."""

    def initial_acceleration(self, q, v) -> tuple:
        """(q̈, λ, damping power) that the equations require at (q, v)."""

    def energies(self, q, v, stepper=None) -> dict:
        """{"kinetic", "strain", "external"} (J); from the compiled `stepper` when given."""

    def damping_power(self, v) -> float:
        """Q_dᵀ v of the damping forces at velocity v."""

    def increment_weights(self) -> np.ndarray:
        """Per coordinate, the length that turns it into a displacement (m), so that a Newton
        increment's norm is in metres."""

    def position_coordinates(self) -> np.ndarray:
        """Indices in q of positions (not slopes or orientations), for error control."""

    def step_layout(self, storage=None, threads=None) -> dict:
        """Everything the compiled step (ancf.stepper.Stepper) needs of this system."""

    def body_positions(self, q) -> np.ndarray:
        """(len(bodies), 3) centres of mass."""

    def body_rotations(self, q) -> np.ndarray:
        """(len(bodies), 3, 3) rotation matrices, body axes as columns."""


def system_of(case) -> System:
    """The system of a validated case: the plate, or the plate with its bodies and joints."""
    from ancf import budget
    from ancf.model import PlateModel
    from ancf.multibody import Mechanism
    budget.check(case)     # again: --mesh and dataclasses.replace bypass parse_case
    plate = PlateModel.from_case(case)
    return Mechanism.from_case(case, plate) if case.bodies else plate
