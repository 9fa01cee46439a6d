# generated — do not edit. Change derive/ or templates/ and run `ancf generate`.
# template: init.py.jinja
# inputs: sha256 d3052e65848b4415c8dd2c380c175ed546bb4971f2143a00bcb26faf37d4e2d7
# operations: energy_density=95, energy_gradient=431, energy_hessian=2259, strain_curvature=64, hermite=53, rigidities=15, mass16=70, load16=13, body_inertia=836, body_frame=78, joint=2040, body_inertia_cardan=2701, body_frame_cardan=104, joint_cardan=2137

"""Compiled kernels emitted from ancf.derive (plate_kernels, multibody_kernels), and the
exact constants of the derivation that the runtime uses."""
MASS_COEFFICIENT = 104 / 405
CUBIC_COEFFICIENT = 2336 / 12285
DRAG_RATIO = 876 / 1183
