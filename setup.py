"""Builds the committed generated/*.pyx; metadata lives in pyproject.toml.

ANCF_CFLAGS overrides the optimisation flags (default: -O3 -march=native; -fno-wrapv and OpenMP
always);
ANCF_EXTENSIONS (comma-separated) builds only some of the modules.
"""
import os
import shlex

from Cython.Build import cythonize
from setuptools import Extension, setup

# -fno-wrapv undoes Python's own -fwrapv: with it the compiler may not assume that the loops'
# int index arithmetic never overflows, which left the element loop 1.3-1.5x slower.
cflags = shlex.split(os.environ.get("ANCF_CFLAGS", "-O3 -march=native")) + ["-fno-wrapv", "-fopenmp"]
# Module -> source: the generated kernels, the compiled step and the Python wrappers that call them.
SOURCES = {"plate_kernels": "generated/plate_kernels.pyx",
           "multibody_kernels": "generated/multibody_kernels.pyx",
           "stepper": "runtime/stepper.pyx",
           "kernels": "runtime/kernels.pyx"}
PACKAGE = {"plate_kernels": "ancf.generated", "multibody_kernels": "ancf.generated", "stepper": "ancf",
           "kernels": "ancf"}
extensions = [
    Extension(f"{PACKAGE[name]}.{name}", [SOURCES[name]], extra_compile_args=cflags,
              extra_link_args=["-fopenmp"])
    for name in os.environ.get("ANCF_EXTENSIONS", ",".join(SOURCES)).split(",")
]
setup(ext_modules=cythonize(extensions, compiler_directives={"language_level": 3}, quiet=True))
