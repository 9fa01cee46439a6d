"""Symbolic formulation of the ANCF thin plate (Yoo et al. 2004), one module per concept,
and the pipeline that turns it into the kernels in generated/.

The formulation modules do no numerics or file I/O: each function returns SymPy objects,
and `ancf.derive.kernels` turns them into the plain printed specs that the templates render.
`ancf.derive.generate` (the `ancf generate` command) derives, renders, stamps and checks.
"""
