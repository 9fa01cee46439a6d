# generated — do not edit. Change derive/ or templates/ and run `ancf generate`.
# template: init.py.jinja
# inputs: sha256 9c7049894d3cfcc4ef7ac2519eb81849287191a057949d3cdd00443a047e2968
# operations: energy_density=95, energy_gradient=431, energy_hessian=2259, strain_curvature=63, hermite=53, rigidities=15, mass16=70, load16=13

"""Compiled kernels emitted from ancf.derive; see plate_kernels.pyx."""
