"""Ensemble comparison at fixed pressures (luding_analysis.studies.ensembles) on hand-made reduced runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from conftest import write_p_nu
from luding_analysis.studies import ensembles as E

def reduced_run(root: Path, name: str, offset: float, a: float, seed: int) -> Path:
    """p_nu.csv of a run whose e(p) is 0.6 - 0.05 ln(p/100) + offset + noise, p d/k = p 2a/100."""
    rng = np.random.default_rng(seed)
    p = np.geomspace(5, 3000, 300)
    return write_p_nu(root, name, p, 0.6 - 0.05 * np.log(p / 100) + offset + rng.normal(0, 2e-3, p.size),
                      p * 2 * a / 100)


def test_a_known_offset_is_resolved_and_equal_groups_are_the_same(tmp_path):
    grow = [reduced_run(tmp_path, f"g{s}", 0.0, 1e-3, s) for s in range(3)]
    box = [reduced_run(tmp_path, f"b{s}", 0.03, 1e-3, 10 + s) for s in range(3)]
    same = [reduced_run(tmp_path, f"s{s}", 0.0, 1e-3, 20 + s) for s in range(3)]
    x = [50, 100, 500]
    g = E.group_at("grow", grow, np.array(x))
    np.testing.assert_allclose(g.mean["e"], 0.6 - 0.05 * np.log(np.array(x) / 100), atol=2e-3)
    assert np.all(g.sem["e"] < 2e-3) and np.allclose(g.mean["C"], 6) and np.allclose(g.mean["slide"], 0.2)
    d = E.difference(E.group_at("box", box, np.array(x)), g)
    np.testing.assert_allclose(d.rel, 0.03 / g.mean["e"], atol=5e-3)
    assert d.verdict().startswith("differs: Δe/e = +")
    assert E.difference(E.group_at("same", same, np.array(x)), g).verdict().startswith("same within")
    # p d/k: the same runs read at p d/k = p 2a/100, i.e. p = 50 * pdk / 1e-3
    gp = E.group_at("grow", grow, np.array([1e-3]), axis="pdk")
    assert gp.mean["e"][0] == pytest.approx(0.6 - 0.05 * np.log(0.5), abs=2e-3)
    rows = E.comparison_table({"case": {"grow": grow, "box": box}}, "grow", x)
    assert len(rows) == 4 and "reference" in rows[2] and "differs" in rows[3]


def test_held_states_are_fitted_per_window_from_the_loading_targets(tmp_path):
    """Pooled equilibrium points of three stress runs on a planted Bauer law: the fit of each window
    recovers it; unloading targets (below an earlier one) are left out."""
    from luding_analysis.physics.bauer import bauer

    e0, hs, ns = 0.6, 1600.0, 0.77
    targets = [20, 50, 100, 200, 500, 1000, 2000, 500, 100]
    for k in range(3):
        d = tmp_path / f"s{k}"
        d.mkdir()
        rows = ["target,p,nu,e,C,Ek_Ep,held_time"]
        for i, t in enumerate(targets):
            p = t * (1 + 0.002 * k) if t not in (200, 2000) else t   # inside the windows
            e = bauer(np.array([p]), e0, hs, ns)[0] + (0.05 if i >= 7 else 0.0)   # unloading: off the law
            rows.append(f"{t},{p},{1 / (1 + e)},{e},6,0.001,0.1")
        (d / "stress_points.csv").write_text("\n".join(rows) + "\n")
    fits = E.held_states_fit([tmp_path / f"s{k}" for k in range(3)])
    assert [w for w, _ in fits] == [(20.0, 200.0), (500.0, 2000.0)]
    assert [f.n for _, f in fits] == [12, 9]
    for _, f in fits:
        np.testing.assert_allclose(f.params, [e0, hs, ns], rtol=1e-4)
    rows, notes = E.held_states_rows("planted", fits)
    assert not notes and rows[0].startswith("| planted | [20, 200] | 12 | 0.6 ± ")


def test_held_states_an_ill_posed_fit_is_not_printed(tmp_path):
    """A window whose pooled points do not pin the parameters (five noisy points on Bauer's law)
    prints n.d. in every parameter's cell and the rule's reason below, not round-off digits."""
    from luding_analysis.physics.bauer import bauer

    p = np.array([500, 700, 1000, 1400, 2000.0])
    e = bauer(p, 0.5, 2000, 0.8) + 5e-3 * np.random.default_rng(2).standard_normal(5)
    rows = ["target,p,nu,e,C,Ek_Ep,held_time"] + [f"{t},{t},{1 / (1 + x)},{x},6,0.001,0.1" for t, x in zip(p, e)]
    (tmp_path / "s").mkdir()
    (tmp_path / "s" / "stress_points.csv").write_text("\n".join(rows) + "\n")
    table, notes = E.held_states_rows("noisy", E.held_states_fit([tmp_path / "s"]))
    assert table == ["| noisy | [500, 2000] | 5 | n.d. | n.d. | n.d. |"]
    assert len(notes) == 1 and notes[0].endswith("errors above 0.5 of the value: e0, hs, ns")


def test_unloading_slope_of_held_states(tmp_path):
    rows = ["target,p,nu,e,C,Ek_Ep,held_time"]
    for t, e in [(100, 0.7), (1000, 0.5), (100, 0.5 + 0.01 * np.log(10)), (10, 0.5 + 0.01 * np.log(100))]:
        rows.append(f"{t},{t},{1 / (1 + e)},{e},6,0.001,0.1")
    for k in range(2):
        (tmp_path / f"r{k}").mkdir()
        (tmp_path / f"r{k}" / "stress_points.csv").write_text("\n".join(rows) + "\n")
    kappa, err, n = E.unloading_slope([tmp_path / "r0", tmp_path / "r1"])
    assert kappa == pytest.approx(0.01) and n == 2 and err == pytest.approx(0, abs=1e-12)
