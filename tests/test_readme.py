"""The README's commands are the ones CI runs, and the runtime stays free of SymPy."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    command = [line for line in ci if "pytest" in line]
    assert len(command) == 1
    assert command[0].strip() in readme


def test_the_runtime_never_imports_sympy():
    code = "import sys, ancf; ancf.PlateModel(0.4, 0.2, 4e-4, 2, 1, 7554, 189e9); print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
