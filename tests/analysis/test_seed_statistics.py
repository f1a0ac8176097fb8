"""The one seed statistic (physics.stats.seed_mean), the one quasi-static filter
(physics.curves.is_quasistatic) and the one reader of a reduced run's curves
(physics.curves.loading_states)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from luding_analysis.jobs.results import P_NU_COLUMNS
from luding_analysis.physics.curves import is_quasistatic, loading_states, run_states
from luding_analysis.physics.paper import EKEP_MAX
from luding_analysis.physics.stats import seed_mean

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "analysis" / "src" / "luding_analysis"


def test_seed_mean_is_the_mean_and_its_standard_error():
    m, s = seed_mean([1.0, 2.0, 4.0])
    assert m == pytest.approx(7 / 3)
    assert s == pytest.approx(np.std([1.0, 2.0, 4.0], ddof=1) / math.sqrt(3))
    assert isinstance(m, float) and isinstance(s, float)


def test_seed_mean_of_one_seed_has_no_error_and_of_none_nothing():
    m, s = seed_mean([0.5])
    assert m == 0.5 and math.isnan(s)
    assert all(math.isnan(x) for x in seed_mean([]))


def test_seed_mean_nan_propagates_unless_omitted():
    assert all(math.isnan(x) for x in seed_mean([1.0, math.nan, 3.0]))
    m, s = seed_mean([1.0, math.nan, 3.0], omit_nan=True)
    assert m == 2.0 and s == pytest.approx(math.sqrt(2) / math.sqrt(2))
    m, s = seed_mean([math.nan, 3.0], omit_nan=True)
    assert m == 3.0 and math.isnan(s)


def test_seed_mean_along_an_axis_counts_each_columns_finite_values():
    v = np.array([[1.0, 2.0, math.nan], [3.0, math.nan, math.nan], [5.0, 4.0, 7.0]])
    m, s = seed_mean(v, axis=0, omit_nan=True)
    np.testing.assert_allclose(m, [3.0, 3.0, 7.0])
    assert s[0] == pytest.approx(2 / math.sqrt(3)) and s[1] == pytest.approx(math.sqrt(2) / math.sqrt(2))
    assert math.isnan(s[2])
    m, s = seed_mean(v[:, :1], axis=0)
    assert m.shape == (1,) and m[0] == 3.0 and s[0] == pytest.approx(2 / math.sqrt(3))
    m, s = seed_mean(v[:1], axis=0)   # one seed: errors nan
    assert np.all(np.isnan(s))


def test_the_quasistatic_filter_is_strict_and_drops_unknown_states():
    np.testing.assert_array_equal(is_quasistatic([0.0, EKEP_MAX * 0.999, EKEP_MAX, 1.0, math.nan]),
                                  [True, True, False, False, False])
    assert bool(is_quasistatic(0.05, ekep_max=0.01)) is False


def test_loading_states_are_the_quasistatic_loading_lines_of_p_nu(tmp_path: Path):
    # columns Step Time nu e p pdk C Ek_Ep Ncontact Nslide phase
    rows = [
        (0, 0, 0.30, 2.33, 5.0, 1e-4, 6, 0.01, 100, 20, 1),      # kept
        (1, 0, 0.31, 2.22, 6.0, 1e-4, 6, EKEP_MAX, 100, 20, 1),  # not quasi-static (strict)
        (2, 0, 0.32, 2.12, 7.0, 1e-4, 6, math.nan, 100, 20, 1),  # E_k/E_p unknown
        (3, 0, 0.33, 2.03, 0.0, 0.0, 6, 0.01, 100, 20, 1),       # p = 0
        (4, 0, 0.34, 1.94, 8.0, 1e-4, 6, 0.01, 100, 20, 0),      # hold
        (5, 0, 0.33, 2.03, 7.0, 1e-4, 6, 0.01, 0, 0, -1),        # unloading
        (6, 0, 0.35, 1.86, 9.0, 1e-4, 6, 0.02, 0, 0, 1),         # kept, no contacts: slide nan
    ]
    d = tmp_path / "run"
    d.mkdir()
    with open(d / "p_nu.csv", "w") as fh:
        fh.write(",".join(P_NU_COLUMNS) + "\n")
        for r in rows:
            fh.write(",".join(f"{x:.10g}" for x in r) + "\n")
    s = loading_states(d)
    np.testing.assert_array_equal(s["Step"], [0, 6])
    assert s["slide"][0] == pytest.approx(0.2) and math.isnan(s["slide"][1])
    assert set(s) == set(P_NU_COLUMNS) | {"slide"}
    assert len(run_states(d)["Step"]) == len(rows)


# the filter in one place: no other module compares E_k/E_p with a threshold of its own
COMPARISON = re.compile(r"""(Ek_Ep|ek_ep)["'\]]{0,3}\s*<|<\s*(EKEP_MAX|ekep_max|0\.1\b.*Ek_Ep)""")


def test_no_module_but_curves_applies_the_quasistatic_filter():
    sources = [*PACKAGE.rglob("*.py"), *(ROOT / "inputs").rglob("*.py"), *(ROOT / "bench").rglob("*.py")]
    offenders = [f"{p.relative_to(ROOT)}:{i}: {line.strip()}"
                 for p in sources if p != PACKAGE / "physics" / "curves.py"
                 for i, line in enumerate(p.read_text().splitlines(), 1)
                 if COMPARISON.search(line) and not line.lstrip().startswith("#")]
    assert not offenders, "compare E_k/E_p through physics.curves.is_quasistatic:\n" + "\n".join(offenders)
