"""Reading inputs/in.plates' output (luding_analysis.studies.plates) on hand-made rows."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from luding_analysis.errors import AnalysisError
from luding_analysis.studies.plates import plates_figure, read_plates

HEADER = "phase,time,H,e,sigma_top,sigma_bottom,sigma_xx,sigma_yy,K0,C,Ek_Ep"


def plates_run(root: Path, name: str, peak: float = 40.0, friction: float = 1.0) -> Path:
    """Loading to 100 (sigma_bottom = friction * sigma_top), a hold, unloading to 10, and a pull whose
    tensile stress rises to `peak` at strain 0.05 and falls."""
    rows = []
    for k, s in enumerate(np.linspace(1, 100, 20)):
        rows.append(("load", k * 0.01, 1.0 - 0.01 * k, 2.0 - 0.02 * k, s, friction * s, 0.3 * s, 0.3 * s, 0.3, 4, 0.1))
    rows.append(("hold", 0.3, 0.8, 1.6, 100.0, 99.0, 30.0, 30.0, 0.3, 5.0, 1e-4))
    rows.append(("unload", 0.31, 0.801, 1.602, 10.0, 10.0, 3.0, 3.0, 0.3, 5.0, 1e-3))
    for k, strain in enumerate(np.linspace(0, 0.1, 21)):
        stress = -peak * np.exp(-((strain - 0.05) / 0.02) ** 2)
        rows.append(("pull", 0.32 + k * 0.01, 0.801 * (1 + strain), 1.6, stress, stress, 0, 0, 0, 4.0, 0.1))
    d = root / name
    d.mkdir(parents=True)
    (d / "plates.csv").write_text(HEADER + "\n" + "\n".join(",".join(str(v) for v in r) for r in rows) + "\n")
    (d / "provenance.json").write_text(json.dumps({"deck": "inputs/in.plates", "params": {"ptarget": 100}}))
    return d


def test_consolidated_state_and_tensile_strength(tmp_path):
    r = read_plates(plates_run(tmp_path, "a", peak=40.0))
    c = r.consolidated
    assert c["e"] == 1.6 and c["sigma_top"] == 100 and c["bottom_over_top"] == pytest.approx(0.99)
    assert r.tensile_strength == pytest.approx(40.0)
    assert r.strain_at_peak == pytest.approx(0.05, abs=1e-9)


def test_wall_friction_while_loading(tmp_path):
    assert read_plates(plates_run(tmp_path, "free")).loading_wall_friction() == pytest.approx(1.0)
    assert read_plates(plates_run(tmp_path, "walls", friction=0.8)).loading_wall_friction() == pytest.approx(0.8)


def test_no_pull_has_no_strength_and_bad_files_are_refused(tmp_path):
    d = plates_run(tmp_path, "a")
    text = (d / "plates.csv").read_text().splitlines()
    (d / "plates.csv").write_text("\n".join(line for line in text if not line.startswith("pull")) + "\n")
    assert np.isnan(read_plates(d).tensile_strength)
    (d / "plates.csv").write_text(HEADER + "\nshear,0,1,1,1,1,1,1,1,1,1\n")
    with pytest.raises(AnalysisError, match="unknown phases"):
        read_plates(d)
    with pytest.raises(AnalysisError, match="cannot read"):
        read_plates(tmp_path / "missing")


def test_figure_is_written_with_provenance(tmp_path):
    runs = [plates_run(tmp_path, f"r{k}") for k in range(2)]
    made = plates_figure({"periodic": runs[:1]}, {"p_c = 100": runs[1:]}, tmp_path / "out", "plates", "caption")
    assert (tmp_path / "out" / "plates.png").is_file()
    assert "inputs/in.plates" in (tmp_path / "out" / "plates.caption.md").read_text()
    assert any(p.suffix == ".png" for p in made)
