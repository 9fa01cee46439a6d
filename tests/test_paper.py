"""`ancf paper --short` (issue 9): every figure and the report, with the paper's numbers
beside ours, checked against what the paper states."""
import json

import pytest

from ancf.cli import main
from ancf.paper import FIGURES


def test_paper_short_writes_every_figure_and_the_report(tmp_path):
    out = tmp_path / "paper"
    assert main(["paper", "--short", "--out", str(out), "--workers", "2", "--quiet"]) == 0
    for name, _ in FIGURES:
        assert (out / name).stat().st_size > 10_000, name
    n = json.loads((out / "paper.json").read_text())
    assert n["E_from_paper_frequency"] == pytest.approx(189e9,
                                                        rel=2e-3)           # eq. 37: 2.02 Hz <-> 189 GPa
    assert 2.02 < n["strip_frequency_hz"] < 2.12        # between the beam (ν = 0) and the plate strip (1/(1 − ν²))
    assert n["table_alpha_from_beta"] == pytest.approx([0.17 * 3.0216, 0.85 * 3.0216 * 1183 / 876], rel=1e-4)
    conv = n["convergence"]
    assert n["production_vs_finest"] < 0.01                                        # 6×2 ≈ 8×2
    assert -conv["2x2"]["z"] < 0.9 * -conv["8x2"]["z"]                              # 2×2 too stiff
    assert 0.2 < -conv["6x2"]["z"] < 0.4 and 0.35 < conv["6x2"]["t"] < 0.5           # the first swing's bottom
    d = n["decay"]                                                                  # the Van der Pol route
    assert d["alpha1"] == pytest.approx(0.53, rel=0.25) and d["alpha2"] == pytest.approx(3.61, rel=0.25)
    report = (out / "report.md").read_text()
    for text in ("| 189 GPa |", "2.02 Hz", "about 25 cm", "6×2 within", "0.53 kg/(s·m²)", "3.61 kg/m³"):
        assert text in report
    assert all(f"({name})" in report.replace("./", "") for name, _ in FIGURES)
