"""The parameter map's statistics (luding_analysis.studies.sensitivity) on hand-made reduced runs."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from conftest import write_p_nu
from luding_analysis.studies.sensitivity import (MapPoint, cheaper_tables, map_csv, map_figure, map_tables, per_decade,
                                         run_quantities)

def reduced_run(root: Path, name: str, offset: float, seed: int) -> Path:
    """p_nu.csv of a run with e(p) = 0.6 - 0.05 ln(p/100) + offset (+ noise) for p in [0.5, 3000]."""
    rng = np.random.default_rng(seed)
    p = np.geomspace(0.5, 3000, 400)
    return write_p_nu(root, name, p, 0.6 - 0.05 * np.log(p / 100) + offset + rng.normal(0, 1e-3, p.size), p * 1e-5)


def test_one_run_quantities(tmp_path):
    q = run_quantities(reduced_run(tmp_path, "r", 0.0, 1))
    assert q["e(100)"] == pytest.approx(0.6, abs=2e-3)
    assert q["e(1000)"] == pytest.approx(0.6 - 0.05 * math.log(10), abs=2e-3)
    e_at_1 = 0.6 - 0.05 * math.log(1 / 100)
    assert q["nu_min"] == pytest.approx(1 / (1 + e_at_1), abs=2e-3)   # the first state with p >= 1
    assert q["C(100)"] == pytest.approx(6.0) and math.isnan(q["crystal(0.75)"]) and math.isnan(q["p_x"])
    for p in (20, 50, 200, 500, 1500):   # e at the paper's fixed pressures (for the map's csv)
        assert q[f"e({p})"] == pytest.approx(0.6 - 0.05 * math.log(p / 100), abs=2e-3)


def test_a_known_slope_per_decade_and_the_ranking(tmp_path):
    """e(100) rising by 0.1 per decade of k_c and by 0.01 per decade of w: the slopes come back to
    within their errors, k_c ranks first, and the non-adhesive limit (k_c = 0) stays out of the slope."""
    points = []
    for family, slope, values in (("k_c/k_2", 0.1, (0, 0.1, 0.3, 1, 3)), ("w", 0.01, (1, 1.5, 2, 3))):
        for v in values:
            offset = slope * math.log10(v) if v > 0 else -0.3
            runs = [reduced_run(tmp_path, f"{family[0]}{v}_{s}", offset, s + int(100 * v)) for s in range(3)]
            points.append(MapPoint(family, v, "μ = 1, coulomb net", runs).compute())
    adhesion = [p for p in points if p.family == "k_c/k_2"]
    slope, err = per_decade(adhesion)
    assert slope == pytest.approx(0.1, abs=max(3 * err, 2e-3))
    assert per_decade([p for p in points if p.family == "w"])[0] == pytest.approx(0.01, abs=3e-3)
    lines = map_tables(points)
    ranking = [line for line in lines if line.startswith("| 1 |")]
    assert ranking and "k_c/k_2" in ranking[0]
    table = map_csv(points, tmp_path / "points.csv")
    rows = list(csv.DictReader(open(table)))
    assert len(rows) == len(points) and rows[0]["parameter"] == "k_c/k_2" and rows[0]["seeds"] == "3"
    w3 = next(r for r in rows if r["parameter"] == "w" and r["value"] == "3")
    assert float(w3["e(20) mean"]) == pytest.approx(0.6 - 0.05 * math.log(0.2) + 0.01 * math.log10(3), abs=3e-3)
    made = map_figure(points, tmp_path / "out", "map", "caption")
    assert (tmp_path / "out" / "map.png").is_file() and made


def test_a_cheaper_method_is_judged_against_one_runs_scatter(tmp_path):
    """Two cheaper methods against a reference row: one shifted by 0.1 seed sd (within the scatter),
    one by 10 (outside); the table gives the shift in seed sd at each point, the slopes and the speed-up."""
    def row(name: str, shift: float) -> list[MapPoint]:
        pts = []
        for v in (0.1, 1, 3):
            runs = [reduced_run(tmp_path, f"{name}{v}_{s}", 0.1 * math.log10(v) + shift, s + int(10 * v)) for s in range(3)]
            pts.append(MapPoint("k_c/k_2", v, "μ = 1, coulomb net", runs).compute())
        return pts
    reference = row("ref", 0.0)
    sd = max(p.sem["e(100)"] * math.sqrt(3) for p in reference)
    lines = cheaper_tables(reference, {"close": row("close", 0.1 * sd), "far": row("far", 10 * sd)},
                           {"reference": 100.0, "close": 20.0, "far": 10.0}, "s", quantities=("e(100)",))
    rows = [line.split(" | ") for line in lines if line.startswith(("| close", "| far"))]
    summary = {r[0].strip("| "): r for r in rows if r[3] == "k_c/k_2"}   # the detail rows name the parameter second
    assert float(summary["close"][2]) == pytest.approx(5.0) and float(summary["far"][2]) == pytest.approx(10.0)
    assert summary["close"][3] == "k_c/k_2" and int(summary["close"][5]) == 3
    assert float(summary["close"][-1].strip(" |")) < 3 < float(summary["far"][-1].strip(" |"))
    # the slope per decade of both methods is the reference's, 0.1
    assert all(abs(float(summary[m][7].split(" ± ")[0]) - 0.1) < 0.01 for m in ("close", "far"))
    far_points = [float(r[-2]) for r in rows if r[0] == "| far" and r[1] == "k_c/k_2"]
    assert len(far_points) == 3 and all(d >= 10 - 1e-9 for d in far_points)
    # and it is resolved: the difference is many of its standard errors (z)
    assert all(float(r[-1].strip(" |")) > 5 for r in rows if r[0] == "| far" and r[1] == "k_c/k_2")
