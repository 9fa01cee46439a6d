"""Freshness of generated/, operation counts, and regeneration with another formulation."""
import importlib.util
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ancf import kernels
from ancf.derive import generate as gen
from ancf.generated import multibody_kernels, plate_kernels

ROOT = Path(__file__).resolve().parents[1]
# Operation counts after CSE (DESIGN.md section 3): a regression in the derivation or the
# CSE makes a kernel dearer and fails here. Lower counts are welcome: update the budget.
BUDGET = {"energy_density": 95, "energy_gradient": 431, "energy_hessian": 2259,
          "strain_curvature": 64, "hermite": 53, "rigidities": 15, "mass16": 70, "load16": 13,
          "body_inertia": 836, "body_frame": 78, "joint": 2040,
          "body_inertia_cardan": 2701, "body_frame_cardan": 104, "joint_cardan": 2137}


@pytest.fixture(scope="module")
def spec_cache(tmp_path_factory):
    """The derivation's cache, filled once for this module's checkouts."""
    return tmp_path_factory.mktemp("cache")


def checkout(tmp_path, cache=None):
    """A copy of what generation reads and writes, outside the repository."""
    for name in ("derive", "templates", "generated"):
        shutil.copytree(ROOT / name, tmp_path / name,
                        ignore=shutil.ignore_patterns("*.so", "*.c", "__pycache__"))
    if cache is not None:
        (tmp_path / ".ancf-cache").symlink_to(cache, target_is_directory=True)
    return tmp_path


def test_regeneration_reproduces_generated_byte_for_byte(tmp_path, spec_cache):
    root = checkout(tmp_path, spec_cache)
    for f in (root / "generated").iterdir():
        f.unlink()
    (root / "generated" / gen.OPTIONS_FILE).write_text((ROOT / "generated" / gen.OPTIONS_FILE).read_text())
    assert gen.generate(root, rebuild=False, log=lambda s: None) == 0
    for name in gen.TEMPLATES.keys() | {gen.OPTIONS_FILE}:
        assert (root / "generated" / name).read_bytes() == (ROOT / "generated" / name).read_bytes(), name


def test_check_reports_a_stale_file_with_a_diff(tmp_path, spec_cache):
    root = checkout(tmp_path, spec_cache)
    template = root / "templates" / "plate_kernels.pyx.jinja"
    template.write_text(template.read_text() + "# a change\n")
    lines = []
    assert gen.generate(root, check=True, log=lines.append) == 1
    text = "\n".join(lines)
    assert "generated/plate_kernels.pyx is stale" in text and "+# a change" in text
    assert gen.generate(ROOT, check=True, log=lines.append) == 0


# `ancf generate` is how the kernels come to exist: it must start without them.
_WITHOUT_KERNELS = """
import sys, importlib.abc
class Missing(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name in ("ancf.generated.plate_kernels", "ancf.generated.multibody_kernels", "ancf.stepper",
                    "ancf.kernels"):
            raise ImportError(f"no module named {name!r} (not built)")
sys.meta_path.insert(0, Missing())
from ancf.cli import main
code = main(["generate", "--check"])
print(sorted(m for m in sys.modules if m.startswith("ancf")))
sys.exit(code)
"""


def test_generate_starts_without_the_compiled_kernels():
    done = subprocess.run([sys.executable, "-c", _WITHOUT_KERNELS], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "generated/ is fresh" in done.stdout
    assert "'ancf.case'" not in done.stdout and "'ancf.generated.plate_kernels'" not in done.stdout


def test_every_generated_file_is_stamped():
    for name in gen.TEMPLATES:
        head = (ROOT / "generated" / name).read_text().splitlines()[:6]
        text = "\n".join(head)
        assert "generated — do not edit" in text and "template: " in text
        assert "inputs: sha256 " in text and "# operations: " in text


def test_operation_counts_stay_within_budget():
    ops = {**plate_kernels.OPERATIONS, **multibody_kernels.OPERATIONS}
    assert ops == json.loads((ROOT / "generated" / gen.OPTIONS_FILE).read_text())["operations"]
    for name, budget in BUDGET.items():
        assert ops[name] <= budget, f"{name}: {ops[name]} operations, budget {budget}"
    # The paper's |n|³ costs one sqrt at most per kernel that needs it, and no pow().
    for name in ("plate_kernels.pyx", "multibody_kernels.pyx"):
        assert "pow(" not in (ROOT / "generated" / name).read_text()


def test_unit_normal_option_regenerates_a_working_kernel(tmp_path):
    root = checkout(tmp_path)
    shutil.copy(ROOT / "setup.py", root)
    assert gen.generate(root, {"curvature_normalization": "unit"}, rebuild=False, log=lambda s: None) == 0
    assert json.loads((root / "generated" / gen.OPTIONS_FILE).read_text())["options"] == {
        "curvature_normalization": "unit"}
    done = subprocess.run([sys.executable, "setup.py", "-q", "build_ext", "--build-lib", "lib"],
                          cwd=root, capture_output=True, text=True,
                          env={**os.environ, "ANCF_EXTENSIONS": "plate_kernels"})
    assert done.returncode == 0, done.stderr[-2000:]
    path = next((root / "lib").rglob("plate_kernels*.so"))
    spec = importlib.util.spec_from_file_location("plate_kernels", path)
    built = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(built)
    assert built.CURVATURE_NORMALIZATION == "unit"
    unit = kernels.PlateKernels(built)
    D = np.array([1.0, 1.2, 0.4, 0.3, 0.1])
    # A cylinder of radius R stretched by λ along p1: |n| = λ, so the two options differ by λ².
    R, lam, p1 = 0.5, 1.1, 0.3
    c, s = np.cos(p1 / R), np.sin(p1 / R)
    q = np.array([lam * c, 0, lam * s, 0, 1, 0, -lam * s / R, 0, lam * c / R, 0, 0, 0, 0, 0, 0])
    out_u, out_c = np.empty(6), np.empty(6)
    unit.strain_curvature(q, out_u)
    kernels.strain_curvature(q, out_c)
    assert abs(out_u[3] / (lam**2 / R / lam) - 1) < 1e-13
    assert abs(out_c[3] / (lam**2 / R / lam**3) - 1) < 1e-13
    g = np.empty(15)
    H = np.empty((15, 15))
    unit.energy_hessian(q, D, g, H)
    step = 1e-6
    fd = np.array([(unit.energy_density(q + step * d, D) - unit.energy_density(q - step * d, D)) / (2 * step)
                   for d in np.eye(15)])
    assert np.abs(g - fd).max() < 1e-6 * np.abs(g).max()


def test_printer_writes_products_one_sqrt_and_safe_names():
    import sympy as sp

    from ancf.derive.printer import KernelPrinter, flop_count
    x, y, h = sp.symbols("x y h")
    double = sp.Symbol("double")
    p = KernelPrinter({h: "P[4]"})
    assert p.doprint(6 / h**2) == "6.0/(P[4]*P[4])"
    assert p.doprint(x**3) == "(x*x*x)"
    assert p.doprint(x ** sp.Rational(-3, 2)) == "1.0/((x*sqrt(x)))"
    assert p.doprint(double + 1) == "s_double + 1.0"
    assert flop_count(x**3) == 2 and flop_count(x ** sp.Rational(-3, 2)) == 3
    for e in (6 / h**2, (x + y) ** 2 * x ** sp.Rational(5, 2), x / (1 + y**4)):
        f = sp.lambdify((x, y, h), e)
        code = p.doprint(e).replace("P[4]", "h")
        val = eval(code, {"sqrt": np.sqrt, "x": 1.3, "y": 0.7, "h": 0.2})
        assert abs(val / f(1.3, 0.7, 0.2) - 1) < 1e-14


def test_the_generated_modules_hold_no_python_wrappers():
    # The wrappers are ancf.kernels' (runtime/kernels.pyx): a template holds what is generated,
    # its constants and the capsules.
    for name in ("plate_kernels.pyx", "multibody_kernels.pyx"):
        text = (ROOT / "generated" / name).read_text()
        assert not [line for line in text.splitlines() if line.startswith(("def ", "cpdef "))], name


def test_the_wrappers_refuse_a_kernel_of_another_signature():
    # ENERGY_GRADIENT has the C type of ENERGY_DENSITY but another output: the capsule's name tells.
    swapped = dict(vars(plate_kernels), ENERGY_DENSITY=plate_kernels.ENERGY_GRADIENT)
    with pytest.raises(ValueError, match="PyCapsule_GetPointer called with incorrect name"):
        kernels.PlateKernels(type("Module", (), swapped))
    assert kernels.PlateKernels(type("Module", (), dict(vars(plate_kernels)))).n_params == 5
