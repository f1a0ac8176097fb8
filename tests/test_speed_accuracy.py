"""The speed/accuracy helpers (luding_analysis.studies.accuracy, used by bench/speed_accuracy.py) on
hand-made curves (the study itself is a benchmark)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from luding_analysis.jobs.results import P_NU_COLUMNS
from luding_analysis.studies import accuracy as sa


def write_curve(root: Path, run: str, p: np.ndarray, e: np.ndarray) -> None:
    """A reduced run's p_nu.csv whose every line is a quasi-static loading state."""
    (root / run).mkdir(parents=True)
    rows = [",".join(P_NU_COLUMNS)] + [f"{i},{i * 1e-3},{1 / (1 + ei)},{ei},{pi},{pi * 1e-5},6,0.01,100,20,1"
                                       for i, (pi, ei) in enumerate(zip(p, e))]
    (root / run / "p_nu.csv").write_text("\n".join(rows) + "\n")


@dataclass
class Costed:
    name: str
    cost: float
    error: float


def test_pareto_keeps_only_undominated_points():
    points = [Costed("slow exact", 100, 0.0), Costed("fast rough", 10, 0.1), Costed("dominated", 50, 0.2),
              Costed("middle", 30, 0.02), Costed("tie loses", 30, 0.05)]
    assert [p.name for p in sa.pareto(points)] == ["fast rough", "middle", "slow exact"]


def test_curve_starts_after_the_last_gap(tmp_path):
    """Quasi-static states of the gas (p ~ 1e-4) are not joined to the dense stretch."""
    p = np.concatenate([[1e-4, 2e-4], np.geomspace(30, 2000, 60)])
    write_curve(tmp_path, "run", p, np.linspace(3, 0.3, len(p)))
    q, _ = sa.curve(tmp_path / "run")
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


def test_relative_error_bound_and_pairing_gain():
    """worst(relative) divides by the reference's e where the gap is largest; bound() adds two
    standard errors; pairing_gain() is how many times the paired error beats the unpaired one."""
    method, reference = synthetic_seeds(6, 0.003, 5e-4, 0.01)
    pe = sa.paired_error(method, reference, (50, 2000))
    worst, err = pe.worst(relative=True)
    e_ref = pe.ref_mean[int(np.argmax(np.abs(pe.mean) / pe.ref_mean))]
    assert worst == pytest.approx(0.003 / e_ref, abs=4 * err)
    assert pe.worst()[0] / e_ref == pytest.approx(pe.worst(relative=True)[0], rel=0.2)
    assert worst < pe.bound() < worst + 4 * pe.sem.max() / pe.ref_mean.min()
    assert pe.pairing_gain() > 10
    # a sub-range: only its grid points count
    low = pe.worst((50, 60))
    assert low[0] <= pe.worst()[0] and pe.grid[pe.grid <= 60].size > 0


def test_unpaired_error_of_independent_ensembles():
    """Other starts (or another system size): a 0.002 offset under a 0.01 seed slant is found
    only with the unpaired error bars, which the scatter sets; a single run needs its scatter given."""
    method, _ = synthetic_seeds(8, 0.02, 5e-4, 0.01, seed=4)
    _, reference = synthetic_seeds(8, 0.0, 5e-4, 0.01, seed=5)
    ue = sa.unpaired_error(method, reference, (50, 2000))
    assert not ue.paired and np.all(ue.sem == ue.sem_unpaired)
    np.testing.assert_allclose(ue.mean, 0.02, atol=4 * ue.sem.max())
    scatter, sd = sa.seed_scatter(reference, (50, 2000))
    # the seeds' slant 0.01 ln(p/100) reaches 0.01 ln 20 = 0.03 at p = 2000 (relative to e ~ 0.2)
    assert 0.03 < scatter < 0.6
    one = sa.unpaired_error(method[:1], reference, (50, 2000), method_scatter=sd)
    assert one.n == 1 and np.all(one.sem > ue.sem.min())
    with pytest.raises(ValueError, match="method_scatter"):
        sa.unpaired_error(method[:1], reference)


def test_bias_resolves_an_offset_the_maximum_cannot_and_the_noise_floor_says_so():
    """Per-point noise 0.5 % (of e ~ 0.3-0.6) on 5 seeds: the largest |mean difference| over 100
    pressures is dominated by noise (the sign-flip floor is of its size), while the average over
    log p finds a 0.1 % offset within its error; with no offset the bias is zero within 2.5 errors."""
    rng = np.random.default_rng(7)
    p = np.geomspace(10, 3000, 200)
    base = 0.6 * np.exp(-(p / 2000) ** 0.8)

    def seeds(offset):
        ref = [(p, base + rng.normal(0, 3e-3, p.size)) for _ in range(5)]
        return [(q, e + offset * base + rng.normal(0, 3e-3, p.size)) for q, e in ref], ref

    method, ref = seeds(0.001)
    pe = sa.paired_error(method, ref, (50, 2000))
    worst, _ = pe.worst(relative=True)
    floor = pe.noise_floor()
    b, sb = pe.bias()
    assert worst < 2 * floor and floor > 0.002           # the maximum: noise
    assert abs(b - 0.001) < 3 * sb and sb < 0.001        # the average: the offset
    same, ref0 = seeds(0.0)
    b0, sb0 = sa.paired_error(same, ref0, (50, 2000)).bias()
    assert abs(b0) < 2.5 * sb0
    with pytest.raises(ValueError, match="paired"):
        sa.unpaired_error(method, ref, (50, 2000)).bias()


def test_a_cost_from_another_machine_comes_through_a_side_by_side_ratio(tmp_path):
    """bench/speed_accuracy.py compares costs on the reference's machine only: a method whose runs
    ran elsewhere takes ratio x the cost of the method it was timed beside there, and without a
    ratio the chart is refused rather than drawn from two machines' seconds."""
    import json

    from lammps_helpers import ROOT, load_script

    S = load_script(ROOT / "bench" / "speed_accuracy.py", "speed_accuracy_bench")

    def run(name: str, cpu: str) -> Path:
        (tmp_path / name).mkdir()
        (tmp_path / name / "run.json").write_text(json.dumps({"machine": {"cpu": cpu}}))
        return tmp_path / name

    ref = S.Method(S.REFERENCE, "dt = t_c/F, springs first", {}, {1: run("ref", "Intel")}, cost=300.0)
    ours = S.Method("dt = 8e-06, springs first", "fixed dt, springs first", {}, {1: run("ours", "Intel")}, cost=100.0)
    peer = S.Method("LAMMPS granular, dt = 8e-06", "peers", {}, {1: run("peer", "AMD EPYC")}, cost=130.0)
    methods = {m.label: m for m in (ref, ours, peer)}
    ratios = tmp_path / "machine_ratios.csv"
    with pytest.raises(SystemExit, match="ran on \\['AMD EPYC'\\], the reference on \\['Intel'\\]"):
        S.on_other_machines(methods, ratios)
    ratios.write_text('method,against,ratio,ratio_sd,machine,rounds\n'
                      '"LAMMPS granular, dt = 8e-06","dt = 8e-06, springs first",0.8,0.02,AMD EPYC,two\n')
    S.on_other_machines(methods, ratios)
    assert peer.cost == pytest.approx(80.0) and peer.cost_sd == pytest.approx(2.0) and "AMD EPYC" in peer.cost_note
    assert ours.cost == 100.0 and not ours.cost_note   # on the reference's machine: its own seconds
