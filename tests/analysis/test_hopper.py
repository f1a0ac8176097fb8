"""A silo's discharge (luding_analysis.studies.hopper) on planted data: Beverloo's C and k recovered,
a steady rate and its error, a flow that arches."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from luding_analysis.errors import AnalysisError
from luding_analysis.studies.hopper import (arch_time, beverloo, fit_beverloo, fit_beverloo_C, read_discharge,
                                    time_to_precision)

HEADER = "   Step          Time         Atoms         Mout          rho_b          Nsilo            Ek     "


def discharge_log(path: Path, mout, rho_b: float = 0.6, dt_row: float = 0.5) -> Path:
    """A log with in.hopper's discharge columns: M_out(t) as given, one row every dt_row."""
    lines = ["LAMMPS (4 Feb 2025)", HEADER]
    for i, m in enumerate(mout):
        lines.append(f"{i * 500:10d} {i * dt_row:10g} 1000 {m:.10g} {rho_b:g} 900 1.0")
    lines.append(f"Loop time of 1.0 on 2 procs for {500 * (len(mout) - 1)} steps with 1000 atoms")
    path.write_text("\n".join(lines) + "\n")
    return path


def test_beverloo_recovers_planted_C_and_k() -> None:
    D = np.array([4.0, 5.0, 6.5, 8.0, 9.5])
    w = beverloo(D, 0.58, 1.6)
    fit = fit_beverloo(D, w, 0.01 * w)
    assert fit.C == pytest.approx(0.58, rel=1e-6)
    assert fit.k == pytest.approx(1.6, rel=1e-6)
    # a 5/2 law with k = 0 (a wrong exponent or a missing k d) is far off these points
    assert fit_beverloo(D, 0.58 * D ** 2.5, 0.01 * D ** 2.5).k == pytest.approx(0.0, abs=1e-6)
    C, C_err, chi2 = fit_beverloo_C(D, w, 0.01 * w, k=1.6)
    assert C == pytest.approx(0.58, rel=1e-12) and chi2 == pytest.approx(0.0, abs=1e-12)
    assert C_err == pytest.approx(0.01 * 0.58 / np.sqrt(len(D)), rel=1e-9)   # 1 % on each of 5 points
    assert fit_beverloo_C(D, w, 0.01 * w, k=1.0)[2] > 10     # the wrong k does not fit
    with pytest.raises(AnalysisError, match="3 orifice sizes"):
        fit_beverloo(D[:2], w[:2], w[:2])


def test_steady_rate_and_its_error(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    t = np.arange(0, 40.01, 0.5)
    # nothing leaves for 4 time units (the fall to the boundary), then 7 per time unit with noise
    m = np.where(t < 4, 0.0, 7.0 * (t - 4)) + rng.normal(0, 0.3, t.size).cumsum() * (t >= 4)
    q = read_discharge(discharge_log(tmp_path / "log.lammps", m), skip=8.0)
    assert q.flowing and q.rho_b == pytest.approx(0.6)
    assert q.rate == pytest.approx(7.0, rel=0.05)
    assert 0 < q.rate_err < 0.05 * q.rate
    assert q.window == (8.0, 40.0)
    assert time_to_precision(q, 0.03) == pytest.approx(32.0 * (q.rate_err / (0.03 * q.rate)) ** 2)


def test_a_flow_that_arches(tmp_path: Path) -> None:
    t = np.arange(0, 40.01, 0.5)
    m = np.minimum(5.0 * t, 100.0)          # flows, then stops at t = 20
    assert arch_time(t, m, 8.0) == pytest.approx(20.0)
    assert arch_time(t, 5.0 * t, 8.0) is None
    q = read_discharge(discharge_log(tmp_path / "log.lammps", m), skip=8.0)
    assert not q.flowing and q.arched_at == pytest.approx(20.0) and q.rate == 0.0
    assert time_to_precision(q) is None


def test_too_short_a_discharge(tmp_path: Path) -> None:
    with pytest.raises(AnalysisError, match="fewer than"):
        read_discharge(discharge_log(tmp_path / "log.lammps", np.arange(20.0)), skip=8.0)
