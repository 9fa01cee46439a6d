# generated — do not edit. Change derive/ or templates/ and run `ancf generate`.
# template: init.py.jinja
# inputs: sha256 7817ed7b5f9aad5f38e7eb89b7b768cb1a4d2d927772a2a92fc6fb1fe8248c8f
# operations: energy_density=95, energy_gradient=431, energy_hessian=2259, strain_curvature=64, hermite=53, rigidities=15, mass16=70, load16=13, body_inertia=836, body_frame=78, joint=1995

"""Compiled kernels emitted from ancf.derive; see plate_kernels.pyx."""
