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


def synthetic_seeds(n: int, offset: float, noise: float, shared: float, seed: int = 3):
    """n seeds of a method and a reference on the same starts: each seed's curve deviates by a
    shared, seed-dependent amount (what pairing cancels) plus independent noise; the method is
    shifted by `offset`."""
    rng = np.random.default_rng(seed)
    p = np.geomspace(10, 3000, 200)
    base = 0.6 * np.exp(-(p / 2000) ** 0.8)
    method, reference = [], []
    for _ in range(n):
        common = shared * rng.normal() * np.log(p / 100)   # the seed's own slant
        reference.append((p, base + common + rng.normal(0, noise, p.size)))
        method.append((p, base + common + offset + rng.normal(0, noise, p.size)))
    return method, reference


def test_a_method_against_itself_has_no_paired_error():
    method, _ = synthetic_seeds(5, 0.0, 1e-3, 0.01)
    pe = sa.paired_error(method, method)
    assert np.all(pe.mean == 0) and np.all(pe.sem == 0) and pe.worst() == (0.0, 0.0)


def test_paired_error_finds_a_known_offset_below_the_seed_scatter():
    method, reference = synthetic_seeds(6, 0.002, 5e-4, 0.01)
    pe = sa.paired_error(method, reference, (50, 2000))
    assert pe.grid[0] == pytest.approx(50) and pe.grid[-1] == pytest.approx(2000)
    np.testing.assert_allclose(pe.mean, 0.002, atol=4 * pe.sem.max())
    # the seed-to-seed scatter (0.01 ln(p/100), up to 0.03) hides a 0.002 offset in independent
    # ensembles; pairing cancels it: the paired standard error is far below the unpaired one
    assert pe.sem.max() < 1e-3 and pe.sem.max() < pe.sem_unpaired.max() / 10
    worst, err = pe.worst()
    assert worst == pytest.approx(0.002, abs=4 * err)


def test_paired_error_needs_matching_seeds():
    method, reference = synthetic_seeds(3, 0.0, 1e-3, 0.0)
    with pytest.raises(ValueError, match="same seeds"):
        sa.paired_error(method, reference[:2])
