"""The compiled step (ancf.stepper) against the Python reference step of ancf.dynamic."""
import numpy as np
import pytest

from ancf.case import TRUNCATION_CAP, TRUNCATION_SHARE, Damping
from ancf.dynamic import Integrator
from ancf.generated import multibody_kernels as mk
from ancf.model import PlateModel
from ancf.multibody import Mechanism, RigidBody
from ancf.solvers import newton_matrix, single_thread_blas
from ancf.stepper import Stepper
from ancf.testing import rotation

rng = np.random.default_rng(5)
DAMPING = {"none": Damping(), "mass-proportional": Damping("mass-proportional", alpha=2.0),
           "quadratic": Damping("quadratic", alpha1=0.53, alpha2=3.61),
           "quadratic-mass": Damping("quadratic-mass", beta1=0.17, beta2=0.85)}


def plate(damping="none", n1=4, n2=2, g=-9.81):
    return PlateModel(0.4, 0.2, 4e-4, n1, n2, 7554, 189e9, boundaries=[("p1=0", "clamped")],
                      gravity=(0, 0, g), damping=DAMPING[damping])


def mechanism(joint="fixed", orientation="euler-parameters", damping="quadratic", axis=(0.0, 1.0, 0.0), n2=2, n1=4):
    p = plate(damping, n1=n1, n2=n2)
    offset = (0.0015, 0.0015, 0.0187)
    body = RigidBody(0.26, (82.1e-6, 72.9e-6, 149e-6), tuple(np.array([0.4, 0.1, 0.0]) + offset), (0.4, 0.1),
                     joint, offset, axis, orientation)
    return Mechanism(p, [body])


def random_state(system, size=1e-3):
    q = system.q0() + size * rng.standard_normal(system.n)
    return q, 0.3 * rng.standard_normal(system.n), 50 * rng.standard_normal(system.n), rng.standard_normal(system.m)


SYSTEMS = [("plate", d) for d in DAMPING] + [("mechanism", j) for j in ("fixed", "spherical", "revolute")] + [
    ("cardan", "fixed")]


def build(kind, variant):
    if kind == "plate":
        return plate(variant)
    return mechanism(variant, "cardan" if kind == "cardan" else "euler-parameters")


def dense_newton_matrix(st, layout, state, bp, gp):
    """(the stepper's whole Newton matrix at state: plate block from its storage, the border,
    the corner, in one; the plate block), dense."""
    S, W, C = st.newton_matrix(*state, bp, gp)
    plate_block = layout["storage"].to_dense(S)
    return (np.block([[plate_block, W], [W.T, C]]) if W.size else plate_block), plate_block


@pytest.mark.parametrize("kind,variant", SYSTEMS)
def test_compiled_residual_and_newton_matrix_equal_the_python_assembly(kind, variant):
    system = build(kind, variant)
    q, v, acc, lam = random_state(system)
    bp, gp = 3.1e5, 1.2e3
    ref = system.residual(q, v, acc, lam, bp, gp, True)
    st = Stepper(system.step_layout())
    r, phi = st.residual(q, v, acc, lam)
    assert np.abs(r - ref.r).max() < 1e-12 * ref.scale
    assert np.abs(phi - ref.phi).max(initial=0.0) < 1e-14
    # The Newton matrix: plate block from the storage, the border, the corner, in one.
    A_ref = newton_matrix(ref, bp)
    A_ref = A_ref if isinstance(A_ref, np.ndarray) else A_ref.toarray()
    A, _ = dense_newton_matrix(st, system.step_layout(), (q, v, acc, lam), bp, gp)
    # Σ λ ∂²Φ is a central difference in both: equal to its round-off, far below the rest.
    assert np.abs(A - A_ref).max() < 1e-9 * np.abs(A_ref).max()


def test_a_symmetric_band_holds_its_upper_triangle_alone():
    # kd + 1 rows a column instead of LU's 3kd + 1; the matrix it holds is the whole one, the
    # Python assembly's, as the general band holds it. The quadratic mass-weighted drag's
    # Jacobian is not symmetric: its band keeps both triangles.
    from ancf.assembly import StorageMap
    system = plate("quadratic", n2=6)
    state, bp, gp = random_state(system), 3.1e5, 1.2e3
    upper = system.step_layout(storage="banded")
    st = upper["storage"]
    general = {**upper, "storage": StorageMap(system.assembler, system.mesh.dofs, system.reduced, "banded")}
    assert st.symmetric and st.size == (st.kd + 1) * system.n
    assert general["storage"].size == (3 * st.kd + 1) * system.n
    A_upper, _ = dense_newton_matrix(Stepper(upper), upper, state, bp, gp)
    A_general, _ = dense_newton_matrix(Stepper(general), general, state, bp, gp)
    A_ref = newton_matrix(system.residual(*state, bp, gp, True), bp).toarray()
    assert np.abs(A_upper - A_general).max() <= 1e-15 * np.abs(A_ref).max()
    assert np.abs(A_upper - A_ref).max() < 1e-12 * np.abs(A_ref).max()
    assert not plate("quadratic-mass", n2=6).step_layout(storage="banded")["storage"].symmetric


@pytest.mark.parametrize("newton", ["full", "modified"])
@pytest.mark.parametrize("storage,n2,body", [("dense", 2, True), ("banded", 2, True), ("banded", 6, True),
                                             ("banded", 6, False), ("sparse", 2, True)])
def test_every_storage_gives_the_same_steps(storage, n2, body, newton):
    # (modified: the turned, accelerated matrix through the half border (dense, banded) and
    # through A⁻¹W with CHOLMOD (sparse) takes the same iterates; a 4 × 2 plate's band, 59,
    # is solved by the stepper's own loops, a 4 × 6 plate's, 95, in single precision, with
    # the body's border or without)
    system = mechanism("fixed", n2=n2) if body else plate("quadratic", n2=n2)
    runs, iterations = {}, {}
    for kind in ("dense", storage):
        integ = Integrator(system, 2e-3, 0.8, newton=newton)
        integ._stepper = Stepper(system.step_layout(storage=kind))
        s = integ.initial_state()
        with single_thread_blas():
            for _ in range(60 if newton == "modified" else 20):
                s = integ.advance(s, 2e-3)
        runs[kind], iterations[kind] = s.u, integ.timing.iterations
    if n2 == 2:
        assert np.abs(runs[storage] - runs["dense"]).max() < 1e-11
    else:
        # A single-precision factor: other iterates, each step within tol·length of its
        # solution; and as good a matrix (a wrong solve would cost iterates, not accuracy).
        assert np.abs(runs[storage] - runs["dense"]).max() < 20 * 1e-8 * system.length
        assert abs(iterations[storage] - iterations["dense"]) <= 0.05 * iterations["dense"]


def falling(system, steps=10):
    """(state after `steps` steps of 2 ms from rest, bp, gp): a Newton matrix as a step has it."""
    integ = Integrator(system, 2e-3, 0.8)
    s = integ.initial_state()
    with single_thread_blas():
        for _ in range(steps):
            s = integ.advance(s, 2e-3)
    return (s.u, s.v, s.acc, s.lam), *integ.newton_factors(2e-3)


def newton_solve_error(system, st, layout, state, bp, gp):
    """max |x − x_ref| / max |x_ref| of the stepper's solution of a Newton system against a
    dense double solve, and the plate block's least eigenvalue (the matrix from a stepper of its
    own, so that st solves from what its step assembles)."""
    A, plate_block = dense_newton_matrix(Stepper(layout), layout, state, bp, gp)
    b = rng.standard_normal(A.shape[0])
    ref = np.linalg.solve(A, b)
    error = np.abs(st.solve_newton(*state, bp, gp, b) - ref).max() / np.abs(ref).max()
    return error, np.linalg.eigvalsh(plate_block).min()


@pytest.mark.parametrize("n1,n2,body", [(4, 2, False), (4, 2, True), (4, 6, False), (4, 6, True), (16, 8, False)])
def test_the_band_factors_solve_newton_systems(n1, n2, body):
    # Bands are factorised by blocks (each block's triangle, the rows right of it through its
    # inverse, the update of the next kd columns): 59 wide by 32 columns in double precision,
    # 107 and 131 by 64 in single precision. A Newton system of a falling plate (after ten
    # steps), with the body's border or without, against a dense double solve: double's
    # round-off (measured below 1e-12 of |x|) or single's (4e-7 to 6e-7), not a block's
    # mistake, which would be of the order of x.
    system = mechanism("fixed", n2=n2) if body else plate("quadratic", n1=n1, n2=n2)
    layout = system.step_layout(storage="banded")
    single = layout["storage"].kd > 64
    st = Stepper(layout)
    error, least = newton_solve_error(system, st, layout, *falling(system))
    assert least > 0
    assert (1e-8 < error < 1e-5) if single else error < 1e-10


@pytest.mark.parametrize("halves", [False, True])
@pytest.mark.parametrize("n1,n2", [(16, 8), (6, 12)])
def test_a_wide_band_s_factor_is_the_same_on_one_thread_and_two(n1, n2, halves):
    # From 128 columns a block's update is done in two parts of equal work, on two threads
    # where there are two: the same parts on one thread, so the same numbers to the last bit.
    # 131 wide (16 × 8: the last blocks' updates narrower than 128, one syrk each) and 155 (6 × 12);
    # in one band, or by halves (each half on a thread, the separator's updates narrower).
    system = plate("quadratic", n1=n1, n2=n2)
    state, bp, gp = falling(system)
    b = rng.standard_normal(system.n)
    x = {}
    for threads in (1, 2):
        layout = system.step_layout(storage="banded", threads=threads)
        layout["band_halves"] = halves
        assert layout["storage"].kd >= 128
        st = Stepper(layout)
        assert (st.halves > 0) == halves
        x[threads] = st.solve_newton(*state, bp, gp, b)
        error, _ = newton_solve_error(system, st, layout, state, bp, gp)
        assert 1e-8 < error < 1e-5
    assert np.array_equal(x[1], x[2])


@pytest.mark.parametrize("n1,n2", [(16, 8), (6, 12)])
def test_a_long_wide_band_is_factorised_by_halves_as_well_as_in_one(n1, n2):
    # Its halves on either side of kd positions (the separator) are factorised and solved on a
    # thread each, the separator last. Against a dense double solve, both ways: single
    # precision's round-off (4e-7 to 1.4e-6 measured), not a misplaced separator term, which
    # would be of the order of x. 16 × 8: n = 1728, kd = 131, the separator at 798; 6 × 12:
    # 936, 155, at 390.
    system = plate("quadratic", n1=n1, n2=n2)
    state, bp, gp = falling(system)
    for halves in (True, False):
        layout = system.step_layout(storage="banded", threads=2)
        layout["band_halves"] = halves
        st = Stepper(layout)
        assert st.halves == ((system.n - layout["storage"].kd) // 2 if halves else 0)
        error, _ = newton_solve_error(system, st, layout, state, bp, gp)
        assert 1e-8 < error < 1e-5


@pytest.mark.parametrize("body", [False, True])
def test_a_band_by_halves_takes_the_same_steps_as_one_band(body):
    # By halves, a new matrix goes into the factor's storage when it is made, not when it is
    # factorised (the stepper then forgets its factor). 40 steps of a falling 16 × 8 plate, with
    # the tip body or without, four of them full Newton, by halves and in one band: each step
    # within tol·length of its solution, and about as many iterations (a factor of another
    # matrix would cost many more).
    system = mechanism("fixed", n1=16, n2=8) if body else plate("quadratic", n1=16, n2=8)
    runs, iterations = {}, {}
    for halves in (True, False):
        integ = Integrator(system, 2e-3, 0.8)
        layout = system.step_layout()
        layout["band_halves"] = halves
        integ._stepper = Stepper(layout)
        assert (integ._stepper.halves > 0) == halves
        s = integ.initial_state()
        with single_thread_blas():
            for k in range(40):
                integ.newton = "full" if 10 <= k < 14 else "modified"
                s = integ.advance(s, 2e-3)
        runs[halves], iterations[halves] = s.u, integ.timing.iterations
    assert np.abs(runs[True] - runs[False]).max() < 20 * 1e-8 * system.length
    assert abs(iterations[True] - iterations[False]) <= 0.05 * iterations[False]


@pytest.mark.parametrize("joint", ["fixed", "revolute"])
def test_a_band_by_halves_solves_a_body_s_border(joint):
    # The tip body's border rows are the right half's own: its Z = U⁻ᵀW is swept over the right
    # half and the separator, and the joint's Hessian goes into the factor's storage with the
    # element blocks. Against a dense double solve: single precision's round-off (1.3e-7 to
    # 4.4e-7 measured); a misplaced Z is of the order of x. With the falling plate's multipliers
    # a million times larger, so that the joint's Hessian shows: without it in the factor,
    # 1.6e-4 (revolute), with it 2.2e-7; the fixed joint's then makes the plate block
    # indefinite, and LU in double solves it from the blocks and the Hessian (4e-11).
    system = mechanism(joint, n1=16, n2=8)
    layout = system.step_layout(storage="banded")
    st = Stepper(layout)
    assert st.halves > 0 and st.nw > 0
    (q, v, acc, lam), bp, gp = falling(system)
    for scale in (1.0, 1e6):
        error, least = newton_solve_error(system, st, layout, (q, v, acc, scale * lam), bp, gp)
        assert (1e-8 < error < 1e-5) if least > 0 else (scale > 1 and error < 1e-9)


def test_only_a_band_long_enough_whose_border_is_at_its_end_goes_by_halves():
    # A body near the clamp: its rows at the band's start would make Z = U⁻ᵀW fill both halves.
    # A band shorter than 4kd keeps one factor (a 4 × 6 plate: n = 336, kd = 107).
    p = plate("quadratic", n1=16, n2=8)
    near = RigidBody(0.26, (82.1e-6, 72.9e-6, 149e-6), (0.05, 0.1, 0.0187), (0.05, 0.1), "fixed",
                     (0.0, 0.0, 0.0187))
    assert Stepper(Mechanism(p, [near]).step_layout(storage="banded")).halves == 0
    assert Stepper(plate(n1=4, n2=6).step_layout(storage="banded")).halves == 0
    assert Stepper(plate(n1=16, n2=8).step_layout(storage="banded")).halves > 0
    assert Stepper(mechanism("fixed", n1=16, n2=8).step_layout(storage="banded")).halves > 0


def test_the_compiled_step_keeps_a_symmetric_band_further_than_the_python_solvers(monkeypatch):
    # Its band's Cholesky factor is single precision, updated on two threads: cheaper than
    # CHOLMOD's up to 128 × 64 (bench/README.md). A general band (LU, in double) and the Python
    # solvers' band stop at BAND_FLOPS_LIMIT.
    from ancf import solvers
    symmetric, general = plate("none", n1=16, n2=8), plate("quadratic-mass", n1=16, n2=8)
    assert symmetric.symmetric and not general.symmetric
    cost = symmetric.n * (symmetric.step_layout()["storage"].kd + 1) ** 2
    monkeypatch.setattr(solvers, "BAND_FLOPS_LIMIT", cost / 2)
    state = (symmetric.q0(), np.zeros(symmetric.n), np.zeros(symmetric.n), np.zeros(0))
    python_solver = solvers.DirectSolver(symmetric=True)
    python_solver.factorize(newton_matrix(symmetric.residual(*state, 1e5, 1e2, True), 1e5))
    assert python_solver.method == "sparse Cholesky"
    assert symmetric.step_layout()["storage"].kind == "banded"
    assert general.step_layout()["storage"].kind == "sparse"
    monkeypatch.setattr(solvers, "STEP_BAND_FLOPS_LIMIT", cost / 2)
    assert symmetric.step_layout()["storage"].kind == "sparse"


@pytest.mark.parametrize("n1,n2", [(4, 2), (4, 6), (16, 8)])
def test_an_indefinite_band_falls_back_to_lu_and_cholesky_comes_back(n1, n2):
    # A random state's Newton matrix is indefinite: Cholesky fails and the band's LU (double)
    # solves it; the falling plate's matrix after it is positive definite, and Cholesky solves
    # it again (its blocks read the zero rows above the band, which LU's storage does not hold).
    # 16 × 8: a band by halves, whose element blocks went straight into its factor's storage:
    # LU's matrix is assembled again from them.
    system = plate("quadratic", n1=n1, n2=n2)
    layout = system.step_layout(storage="banded")
    st = Stepper(layout)
    assert (st.halves > 0) == (n1 == 16)
    q, v, acc, lam = random_state(system)
    error, least = newton_solve_error(system, st, layout, (q, v, acc, lam), 3.1e5, 1.2e3)
    assert least < 0 and error < 1e-9
    error, least = newton_solve_error(system, st, layout, *falling(system))
    assert least > 0 and error < (1e-5 if layout["storage"].kd > 64 else 1e-10)


def tip_history(system, steps, dt, layout=None, **kw):
    """(integrator, tip z after each step); `layout`: step-layout entries to override."""
    integ = Integrator(system, dt, 0.8, **kw)
    if layout:
        integ._stepper = Stepper({**system.step_layout(), **layout})
    P = system.plate.point_matrix([(0.4, 0.1)])
    s = integ.initial_state()
    z = []
    with single_thread_blas():
        for _ in range(steps):
            s = integ.advance(s, dt)
            z.append((P @ system.full(s.u))[2])
    return integ, np.array(z)


@pytest.mark.parametrize("kind,variant", [("plate", "quadratic"), ("plate", "quadratic-mass"),
                                          ("mechanism", "fixed"), ("mechanism", "revolute"),
                                          ("cardan", "fixed")])
def test_compiled_trajectories_follow_the_python_full_newton_ones(kind, variant):
    # The plate, or the paper's weight on it, released flat: 50 steps of 2 ms, a fall of
    # several centimetres at the tip.
    system = build(kind, variant)
    _, ref = tip_history(system, 50, 2e-3, newton="full", compiled=False)
    swing = np.abs(ref).max()
    assert swing > 0.01
    for newton in ("full", "modified"):
        integ, z = tip_history(system, 50, 2e-3, newton=newton)
        # Each step converges to tol·length = 4e-9 m; over 50 steps the two paths agree to
        # what that tolerance lets accumulate.
        assert np.abs(z - ref).max() < 1e-6 * swing, newton
        if newton == "modified":
            assert integ.timing.factorizations < integ.timing.iterations


def test_modified_newton_refreshes_on_a_new_step_size():
    system = plate("none", g=-1e-3)      # a small vibration: the matrix carries over
    integ = Integrator(system, 1e-3, 0.8)
    st = integ._stepper
    s = integ.initial_state()
    with single_thread_blas():
        for _ in range(20):
            s = integ.advance(s, 1e-3)
        carried = st.factorizations
        assert carried <= 2 and st.refreshes_dt == 0
        s = integ.advance(s, 5e-4)
        assert st.refreshes_dt == 1 and st.factorizations == carried + 1
        for _ in range(5):
            s = integ.advance(s, 5e-4)
        assert st.factorizations == carried + 1            # and carries on with the new one


def test_modified_newton_takes_back_increments_that_make_things_worse():
    # The plate falling from flat, its carried matrix not turned with the nodes: the matrix
    # of the last step turns the rotated membrane stiffness against the motion, so its
    # increment is taken back and the matrix refreshed.
    system = plate("none")
    integ, z = tip_history(system, 60, 2e-3, layout={"corotate": False})
    _, ref = tip_history(system, 60, 2e-3, newton="full", compiled=False)
    assert integ._stepper.rollbacks > 0
    assert np.abs(z - ref).max() < 1e-6 * np.abs(ref).max()


def test_a_refresh_s_price_sets_how_long_a_matrix_is_carried():
    # The refresh test weighs the iterates a carried matrix still needs against a new one's
    # price in iterates (layout "refresh_iterates"): priced higher, the matrix is carried
    # longer (fewer factorisations, more iterates); at any price each step ends within its
    # tolerance, so the trajectory stays the full-Newton one.
    system = mechanism("fixed")
    _, ref = tip_history(system, 50, 2e-3, newton="full")
    counts = []
    for price in (0.0, 6.0, 100.0):
        integ, z = tip_history(system, 50, 2e-3, layout={"refresh_iterates": price})
        assert integ._stepper.refresh_iterates == price
        assert np.abs(z - ref).max() < 1e-6 * np.abs(ref).max(), price
        counts.append((integ._stepper.factorizations, integ._stepper.iterations))
    (f0, i0), (f6, i6), (f100, i100) = counts
    assert f0 > f6 > f100 and i0 < i6 < i100, counts


def test_a_kernel_of_another_signature_is_refused():
    layout = plate().step_layout()
    layout["element"] = mk.JOINT
    with pytest.raises(ValueError):
        Stepper(layout)


@pytest.mark.parametrize("kind,variant", [("plate", "none"), ("mechanism", "fixed"), ("mechanism", "revolute"),
                                          ("cardan", "fixed")])
def test_compiled_energies_equal_the_python_sums(kind, variant):
    # (the bodies' part through each orientation's generated frame kernel)
    system = build(kind, variant)
    q, v, _, _ = random_state(system)
    st = Stepper(system.step_layout())
    ref, fast = system.energies(q, v), system.energies(q, v, st)
    for key in ("kinetic", "strain", "external"):
        assert fast[key] == pytest.approx(ref[key], rel=1e-12, abs=1e-12 * max(map(abs, ref.values())))


def test_the_newton_matrix_of_a_turned_plate_is_the_turned_matrix():
    # What turning a carried matrix with the nodes rests on: every ANCF coordinate is a
    # vector, and the strain energy is objective, so at a rigidly turned state S(R q) =
    # R̂ S(q) R̂ᵀ (R̂ = R on each vector), the mass term included. An unsupported plate, bent.
    system = PlateModel(0.4, 0.2, 4e-4, 3, 2, 7554, 189e9, gravity=(0, 0, 0))
    q = system.q0() + 2e-3 * rng.standard_normal(system.n)
    R = rotation((0.3, -1.0, 0.5), 0.7)
    Rhat = np.kron(np.eye(system.n // 3), R)
    zero = np.zeros(system.n)
    st = Stepper(system.step_layout(storage="dense"))
    bp, gp = 3.1e5, 0.0
    S = st.newton_matrix(q, zero, zero, zero[:0], bp, gp)[0].reshape(system.n, system.n).T
    St = st.newton_matrix(Rhat @ q, zero, zero, zero[:0], bp, gp)[0].reshape(system.n, system.n).T
    assert np.abs(St - Rhat @ S @ Rhat.T).max() < 1e-9 * np.abs(S).max()
    assert np.abs(St - S).max() > 0.1 * np.abs(S).max()        # and the turn matters


@pytest.mark.parametrize("option", ["corotate", "anderson"])
def test_a_carried_matrix_turned_and_accelerated_needs_fewer_factorisations(option):
    # The ν = 0 strip of bench/vs_exudyn.py released flat, 0.4 s at dt = 1 ms (tip rotations
    # of ~0.01 rad a step): a carried matrix not turned with the nodes has to be refreshed
    # about every step; turned, every few steps. Anderson acceleration saves iterations and
    # refreshes. Either way the trajectory is the full-Newton one.
    system = PlateModel(0.4, 0.2, 4e-4, 6, 1, 7554, 189e9, nu12=0.0, boundaries=[("p1=0", "clamped")])
    _, ref = tip_history(system, 400, 1e-3, newton="full")
    counts = {}
    for on in (False, True):
        integ, z = tip_history(system, 400, 1e-3, layout={option: on})
        # each step converges to tol·length = 4e-9 m: what 400 of them let accumulate
        assert np.abs(z - ref).max() < 400 * 4e-9
        counts[on] = (integ._stepper.factorizations, integ._stepper.iterations)
    if option == "corotate":
        assert counts[True][0] < 0.5 * counts[False][0], counts
    else:      # a refresh costs about five iterates on this mesh
        assert sum(np.multiply(counts[True], (5, 1))) < sum(np.multiply(counts[False], (5, 1))), counts


@pytest.mark.parametrize("kind", ["strip", "mechanism"])
def test_every_modified_newton_step_ends_within_the_newton_tolerance(kind):
    # From each state of a modified-Newton run (carried, turned, accelerated matrices), the
    # step's exact solution (full Newton to 1e-13) is within tol·length = 4e-9 m of where
    # the step stopped, in the metre-weighted norm of its convergence test. (Increments of
    # a matrix stiffer than the true one in some direction shrink long before the error does:
    # this failed at up to 1e-7 m before the residual was checked too.)
    if kind == "strip":
        system, dt = PlateModel(0.4, 0.2, 4e-4, 6, 1, 7554, 189e9, nu12=0.0,
                                boundaries=[("p1=0", "clamped")]), 1e-3
    else:
        system, dt = mechanism("fixed"), 2e-3
    w = system.increment_weights()
    exact = Integrator(system, dt, 0.8, newton="full", tol=1e-13, max_iter=80)
    integ = Integrator(system, dt, 0.8)
    s, errors = integ.initial_state(), []
    with single_thread_blas():
        for _ in range(200):
            new = integ.advance(s, dt)
            errors.append(np.linalg.norm(w * (new.u - exact.step(s, dt).u)))
            s = new
    assert max(errors) < 1e-8 * system.length
    assert integ._stepper.factorizations < 200 * (0.5 if kind == "strip" else 2.5)   # and was carried


SHARE = {"newton_share": TRUNCATION_SHARE, "newton_cap": TRUNCATION_CAP}     # a case's default


def strip_or_mechanism(kind):
    if kind == "strip":
        return PlateModel(0.4, 0.2, 4e-4, 6, 1, 7554, 189e9, nu12=0.0, boundaries=[("p1=0", "clamped")]), 1e-3
    return mechanism("fixed"), 2e-3


@pytest.mark.parametrize("kind", ["strip", "mechanism"])
def test_with_a_truncation_share_each_step_ends_within_its_own_newton_tolerance(kind):
    # Newton stopped at 0.3 % of each step's truncation error (ancf.case.Solver.truncation_share):
    # from each state, the step's exact solution is within the tolerance the step's own
    # truncation estimate gives (at that exact solution), though it is looser than tol in most
    # steps, which then take fewer iterations.
    system, dt = strip_or_mechanism(kind)
    w = system.increment_weights()
    exact = Integrator(system, dt, 0.8, newton="full", tol=1e-13, max_iter=80)
    integ, plain = Integrator(system, dt, 0.8, **SHARE), Integrator(system, dt, 0.8)
    s, p, ratios, loose = integ.initial_state(), plain.initial_state(), [], 0
    with single_thread_blas():
        for _ in range(200):
            new, x = integ.advance(s, dt), exact.step(s, dt)
            limit = integ._newton_tol(dt, x.acc, s.acc) * system.length
            loose += limit > 2e-8 * system.length
            ratios.append(np.linalg.norm(w * (new.u - x.u)) / limit)
            s, p = new, plain.advance(p, dt)
    assert max(ratios) < 1 and loose > 150      # measured 0.45 and 0.65; 167 and 200 steps
    assert integ._stepper.iterations < 0.95 * plain._stepper.iterations    # 839 / 932, 1382 / 1483


@pytest.mark.parametrize("kind,T", [("strip", 0.5), ("mechanism", 0.4)])
def test_a_truncation_share_moves_the_tip_history_by_a_sliver_of_its_time_error(kind, T):
    # The tip's history with Newton to a share of each step's truncation error against Newton
    # to tol: they differ by a small part of what separates either from a run at dt / 4.
    system, dt = strip_or_mechanism(kind)
    if kind == "strip":
        system = PlateModel(0.4, 0.2, 4e-4, 6, 1, 7554, 189e9, nu12=0.0, boundaries=[("p1=0", "clamped")],
                            gravity=(0, 0, -9.81))
    steps = round(T / dt)
    _, fine = tip_history(system, 4 * steps, dt / 4)
    _, z = tip_history(system, steps, dt)
    _, zs = tip_history(system, steps, dt, **SHARE)
    time_error, moved = np.abs(z - fine[3::4]).max(), np.abs(zs - z).max()
    assert time_error > 1e-5 and 0 < moved < 0.05 * time_error     # measured 0.6 % and 0.1 %


def test_the_python_reference_step_takes_the_same_truncation_share():
    system = mechanism("fixed")
    integ_c, zc = tip_history(system, 40, 2e-3, newton="full", **SHARE)
    integ_p, zp = tip_history(system, 40, 2e-3, newton="full", compiled=False, **SHARE)
    integ_e, ze = tip_history(system, 40, 2e-3, newton="full", compiled=False)
    # each step within cap·length = 4e-8 m of its solution; without the share, to 4e-9 m
    assert np.abs(zc - zp).max() < 40 * 4e-8 and np.abs(zp - ze).max() < 40 * 4e-8
    assert integ_p.timing.iterations < integ_e.timing.iterations


@pytest.mark.parametrize("error", [TypeError, KeyboardInterrupt])
def test_an_exception_of_the_sparse_factoriser_reaches_the_caller(error):
    # The iteration runs without the GIL and takes it back for the sparse factoriser: what
    # that raises (a fault, or Ctrl-C) comes out of the step, not a stale factor.
    system = plate("none")
    layout = system.step_layout(storage="sparse")

    def factorize(values):
        raise error("from the factoriser")
    layout["storage"].factorize = factorize
    integ = Integrator(system, 2e-3, 0.8)
    integ._stepper = Stepper(layout)
    with pytest.raises(error, match="from the factoriser"):
        integ.advance(integ.initial_state(), 2e-3)
    assert not integ._stepper.have_factor
