"""Symbolic formulation of the ANCF thin plate (Yoo et al. 2004), one module per concept.

Nothing here does numerics or file I/O: each function returns SymPy objects, and
`ancf.derive.kernels` turns them into the plain printed specs that the templates render.
"""
