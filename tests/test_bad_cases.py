"""The committed corpus of bad case files, through the real command line: exit code 2, one
line that names the key, no traceback, and no output folder."""
import subprocess
import sys
from pathlib import Path

import pytest

from ancf.cli import main

CORPUS = Path(__file__).parent / "bad_cases"
# file -> what its one line must say (the key, and the reason)
EXPECT = {
    "axis_overflow": "[[body]] #1 axis = [1e+300, 1e+300, 0]: expected a list of 3 numbers",
    "axis_zero": "axis = [0, 0, 0]: expected a non-zero vector",
    "binary": "cannot read the case file",
    "deep_nesting": "nested too deeply",
    "deep_nesting_unclosed": "nested too deeply",
    "dt_denormal": "[solver] dt = 5e-324: expected a positive number of at least 1e-100",
    "dt_underflows": "[solver] dt = 1e-300: expected a positive number of at least 1e-100",
    "empty": "missing table [plate]",
    "float_key_huge_integer": "[plate] thickness = an integer of 401 digits: expected a positive number; numbers must be finite",
    "gravity_nan": "[gravity] g = [0.0, 0.0, nan]",
    "inertia_overflow": "[[body]] #1 inertia = [1e+308, 1e+308, 1e+308]",
    "inf_modulus": "[material] E = inf",
    "max_iter_huge": "[solver] max_iter = 1000000000000000000000000000000: expected an integer ≥ 1 (at most 2147483647)",
    "mesh_float": "[mesh] n1 = 6.5: expected an integer",
    "mesh_huge_integer": "[mesh] n1 = an integer of 401 digits",
    "mesh_int64_max": "[mesh] n1 = 9223372036854775807: expected an integer ≥ 1 (at most 100000)",
    "mesh_long_strip": "[mesh] n1 = 100000, n2 = 2: the 100000 × 2 mesh needs about",
    "mesh_out_of_memory": "[mesh] n1 = 3000, n2 = 3000: the 3000 × 3000 mesh needs about 172 TiB of memory",
    "mesh_ten_million": "[mesh] n1 = 10000000",
    "mesh_zero": "[mesh] n1 = 0",
    "misspelled_key": "[plate] unknown key 'thicknes' (did you mean 'thickness'?)",
    "nan_length": "[plate] length = nan",
    "not_toml": "not valid TOML",
    "sweep_misspelled_key": "[sweep] unknown key 'sampel' (did you mean 'sample'?)",
    "steps_over_budget": "[solver] t_end = 100000, dt = 0.002: 5e+07 time steps, more than the budget of 1e+07; "
                         "use a larger dt or a shorter t_end, or set ANCF_MAX_STEPS=50000000",
    "stiffness_underflow": "[material] E and [plate] thickness: the bending stiffness",
    "t_end_max_float": "[solver] t_end = inf",
    "t_end_never_ends": "[solver] t_end = 1e+300",
    "tol_one": "[solver] tol = 1: expected a relative tolerance in [1e-15, 0.01]",
    "tol_ten": "[solver] tol = 10: expected a relative tolerance in [1e-15, 0.01]",
    "tol_zero": "[solver] tol = 0: expected a relative tolerance",
    "wrong_type": "[solver] t_end = 'one second': expected a positive number",
}


def test_the_corpus_is_what_the_test_expects():
    assert sorted(p.stem for p in CORPUS.glob("*.toml")) == sorted(EXPECT)


@pytest.mark.parametrize("command", ["run", "static", "modes"])
def test_every_bad_case_gets_one_line_and_exit_code_2(command, tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("ANCF_MAX_MEMORY", raising=False)
    monkeypatch.delenv("ANCF_MAX_STEPS", raising=False)
    for name, fragment in EXPECT.items():
        path = CORPUS / f"{name}.toml"
        out = tmp_path / name
        assert main([command, str(path), "--out", str(out), "--quiet"]) == 2, name
        captured = capsys.readouterr()
        lines = captured.err.splitlines()
        assert len(lines) == 1 and captured.out == "", (name, captured.err)
        assert lines[0].startswith(f"ancf {command}: {path}: ") and fragment in lines[0], (name, lines[0])
        assert not out.exists(), name


def test_the_budget_can_be_raised_or_lowered(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("ANCF_MAX_STEPS", "1e8")
    assert main(["modes", str(CORPUS / "steps_over_budget.toml"), "--out", str(tmp_path / "m"),
                 "--quiet"]) == 0
    monkeypatch.setenv("ANCF_MAX_MEMORY", "100M")    # below even the 6 × 2 mesh's estimate
    assert main(["modes", "free_plate", "--out", str(tmp_path / "m2"), "--quiet"]) == 2
    assert "more than the 100 MiB the budget" in capsys.readouterr().err
    monkeypatch.setenv("ANCF_MAX_MEMORY", "lots")
    assert main(["modes", "free_plate", "--out", str(tmp_path / "m3"), "--quiet"]) == 2
    assert "ANCF_MAX_MEMORY = 'lots': expected a size such as 64G" in capsys.readouterr().err
    monkeypatch.delenv("ANCF_MAX_MEMORY")
    assert main(["run", "free_plate", "--mesh", "10000000x2", "--out", str(tmp_path / "r"), "--quiet"]) == 2
    assert "the 10000000 × 2 mesh needs about 4.39 TiB" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["deep_nesting", "float_key_huge_integer", "binary"])
def test_a_real_process_prints_no_traceback(name, tmp_path):
    done = subprocess.run([sys.executable, "-m", "ancf.cli", "run", str(CORPUS / f"{name}.toml"),
                           "--out", str(tmp_path / "o")], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and len(done.stderr.splitlines()) == 1 and "Traceback" not in done.stderr
    assert EXPECT[name] in done.stderr
