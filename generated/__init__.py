# generated — do not edit. Change derive/ or templates/ and run `ancf generate`.
# template: init.py.jinja
# inputs: sha256 b304bba67bd13547782ae9918a1f420108cf14a5509033ef47d2414678d8b3d7
# operations: energy_density=95, energy_gradient=431, energy_hessian=2259, strain_curvature=64, hermite=53, rigidities=15, mass16=70, load16=13

"""Compiled kernels emitted from ancf.derive; see plate_kernels.pyx."""
