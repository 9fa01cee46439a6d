"""The large-system branch of DirectSolver: CHOLMOD's sparse Cholesky (ancf.sparse_cholesky)."""
import dataclasses

import numpy as np
import pytest
import scipy.sparse as sps
import scipy.sparse.linalg as spla

import ancf
import ancf.solvers as solvers
from ancf.case import Mesh
from ancf.dynamic import coefficients
from ancf.solvers import DirectSolver
from ancf.sparse_cholesky import SparseCholesky


def plate_newton_matrix(n1, n2, dt=2e-3):
    """β′M + K of the free plate at rest, flat, for a generalized-α step of dt (ρ∞ = 0.8)."""
    case = ancf.load_case("free_plate")     # 0.4 × 0.2 × 0.0004 m, ν = 0.3, clamped at p1 = 0
    model = ancf.PlateModel.from_case(dataclasses.replace(case, mesh=Mesh(n1, n2)))
    am, af, _, beta = coefficients("generalized-alpha", 0.8)
    bp = (1 - am) / (beta * dt * dt * (1 - af))
    zero = np.zeros(model.n)
    return model.residual(model.u0(), zero, zero, np.zeros(0), bp, 0.0, True).A


def laplacian(m):
    """The 5-point Laplacian of an m × m grid: SPD, band m, so n·band² grows as m⁴."""
    d = sps.diags([-1.0, 2.0, -1.0], [-1, 0, 1], shape=(m, m))
    eye = sps.identity(m)
    return (sps.kron(d, eye) + sps.kron(eye, d)).tocsr()


def relative_residual(A, x, b):
    return np.linalg.norm(A @ x - b) / np.linalg.norm(b)


@pytest.fixture(scope="module")
def plate_32x16():
    A = plate_newton_matrix(32, 16)
    A.sort_indices()
    return A


def test_solves_the_plate_newton_matrix_as_superlu_does(plate_32x16, monkeypatch):
    A = plate_32x16
    assert A.shape[0] == 6528
    # At 32 × 16 the band is narrow enough for the banded Cholesky; lower the limit so
    # that the same real matrix goes down the sparse branch.
    monkeypatch.setattr(solvers, "BAND_FLOPS_LIMIT", 1.0)
    solver = DirectSolver(symmetric=True)
    b = np.random.default_rng(0).standard_normal(A.shape[0])
    x = solver.factorize(A)(b)
    assert solver.method == "sparse Cholesky"
    assert relative_residual(A, x, b) < 1e-10
    x_lu = spla.splu(A.tocsc()).solve(b)
    # The matrix spans 14 decades (slopes' mass against membrane stiffness), so two direct
    # solves agree to its condition number times round-off, not to 1e-16.
    assert np.linalg.norm(x - x_lu) / np.linalg.norm(x_lu) < 1e-6


def test_large_wide_band_system_is_selected_without_help():
    A = laplacian(270)          # 72,900 unknowns, n·(band+1)² = 5.4e9 > BAND_FLOPS_LIMIT
    solver = DirectSolver(symmetric=True)
    b = np.ones(A.shape[0])
    x = solver.factorize(A)(b)
    assert solver.method == "sparse Cholesky"
    assert relative_residual(A, x, b) < 1e-10
    # Narrow band: the banded branch stays.
    narrow = DirectSolver(symmetric=True)
    narrow.factorize(laplacian(40))
    assert narrow.method == "banded"


def test_not_positive_definite_falls_back_to_superlu(monkeypatch):
    monkeypatch.setattr(solvers, "BAND_FLOPS_LIMIT", 1.0)
    A = (laplacian(40) - 0.5 * sps.identity(1600)).tocsr()    # indefinite: eigenvalues from −0.49 to 7.5
    b = np.ones(1600)
    solver = DirectSolver(symmetric=True)
    x = solver.factorize(A)(b)
    assert solver.method == "sparse Cholesky"                  # planned, then refused by CHOLMOD
    assert relative_residual(A, x, b) < 1e-10
    with pytest.raises(ArithmeticError):
        SparseCholesky(A).factorize(A)


def test_each_solve_function_keeps_its_own_matrix():
    # CHOLMOD refactorises in place; three live solve functions of one pattern must each
    # still answer for their own matrix.
    A = laplacian(30)
    A.sort_indices()
    chol = SparseCholesky(A)
    b = np.arange(A.shape[0], dtype=float)
    mats = [(A + s * sps.identity(A.shape[0])).tocsr() for s in (0.0, 1.0, 10.0)]
    solves = [chol.factorize(M) for M in mats]
    for M, solve in zip(mats, solves):
        assert relative_residual(M, solve(b), b) < 1e-12
    # Dropped solve functions let their factors be reused (no new analysis every time).
    for M in mats * 2:
        x = chol.factorize(M)(b)
        assert relative_residual(M, x, b) < 1e-12
    B = np.stack([b, 2 * b], axis=1)                          # several right-hand sides at once
    assert np.allclose(chol.factorize(A)(B)[:, 1], 2 * spla.spsolve(A.tocsc(), b))
