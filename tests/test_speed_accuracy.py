"""The speed/accuracy helpers (luding_analysis.accuracy, used by bench/speed_accuracy.py) on
hand-made curves (the study itself is a benchmark)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from luding_analysis import accuracy as sa


def write_curve(root: Path, run: str, p: np.ndarray, e: np.ndarray) -> None:
    (root / run).mkdir(parents=True)
    rows = ["Step,nu,p,e"] + [f"{i},{1 / (1 + ei)},{pi},{ei}" for i, (pi, ei) in enumerate(zip(p, e))]
    (root / run / "e_p_loading.csv").write_text("\n".join(rows) + "\n")


def test_curve_error_is_the_largest_gap_where_both_curves_exist(tmp_path):
    p = np.geomspace(5, 3000, 80)
    write_curve(tmp_path, "ref", p, 0.6 * np.exp(-p / 2000))
    # a bump of 0.03 at p = 100 (inside [20, 2000]) and a far larger one at p = 7 (outside)
    bump = 0.03 * np.exp(-np.log(p / 100) ** 2 / 0.1) + 0.5 * np.exp(-np.log(p / 7) ** 2 / 0.1)
    write_curve(tmp_path, "run", p, 0.6 * np.exp(-p / 2000) + bump)
    assert sa.curve_error(tmp_path, "run", "ref") == pytest.approx(0.03, rel=0.02)
    # a run that starts at p = 500 is compared on [500, 2000] only
    q = p[p > 500]
    write_curve(tmp_path, "late", q, 0.6 * np.exp(-q / 2000) + 0.01)
    assert sa.curve_error(tmp_path, "late", "ref") == pytest.approx(0.01, rel=1e-6)


def test_pareto_keeps_only_undominated_points():
    pt = lambda name, wall, err: sa.Point(name, "m", wall, 1, err, 20.0, {}, {})  # noqa: E731
    points = [pt("slow exact", 100, 0.0), pt("fast rough", 10, 0.1), pt("dominated", 50, 0.2),
              pt("middle", 30, 0.02), pt("tie loses", 30, 0.05)]
    assert [p.run for p in sa.pareto(points)] == ["fast rough", "middle", "slow exact"]


def test_curve_starts_after_the_last_gap(tmp_path):
    """Quasi-static states of the gas (p ~ 1e-4) are not joined to the dense stretch."""
    p = np.concatenate([[1e-4, 2e-4], np.geomspace(30, 2000, 60)])
    write_curve(tmp_path, "run", p, np.linspace(3, 0.3, len(p)))
    q, _ = sa.curve(tmp_path, "run")
    assert q[0] == pytest.approx(30) and len(q) == 60
