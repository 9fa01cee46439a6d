"""Builds the committed generated/*.pyx; metadata lives in pyproject.toml.

ANCF_CFLAGS overrides the optimisation flags (default: -O3 -march=native, OpenMP on);
ANCF_EXTENSIONS (comma-separated) builds only some of the modules.
"""
import os
import shlex

from Cython.Build import cythonize
from setuptools import Extension, setup

cflags = shlex.split(os.environ.get("ANCF_CFLAGS", "-O3 -march=native")) + ["-fopenmp"]
extensions = [
    Extension(f"ancf.generated.{name}", [f"generated/{name}.pyx"],
              extra_compile_args=cflags, extra_link_args=["-fopenmp"])
    for name in os.environ.get("ANCF_EXTENSIONS", "plate_kernels,multibody_kernels").split(",")
]
setup(ext_modules=cythonize(extensions, compiler_directives={"language_level": 3}, quiet=True))
