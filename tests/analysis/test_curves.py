"""Loading/unloading split and the quasi-static filter of the e(p) curve."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from luding_analysis.physics.curves import e_at, ep_curve, phases
from luding_analysis.io.logs import read_log


def test_phases_from_nu(fixtures: Path) -> None:
    rows = phases(read_log(fixtures / "log.compress.lammps"))
    ph = rows["phase"]
    # 60 loading lines, hold of 5 new lines, 11 new unloading lines
    assert ph[:60].tolist() == [1] * 60
    assert ph[60:65].tolist() == [0] * 5
    assert ph[65:].tolist() == [-1] * 11


def test_phases_from_grow_column(fixtures: Path) -> None:
    rows = phases(read_log(fixtures / "log.grow.lammps"))
    # first run has no grow column: nu rises there, so loading too
    assert rows["phase"].tolist() == [1] * 44 + [-1] * 7


def test_quasistatic_filter_counts(fixtures: Path) -> None:
    log = read_log(fixtures / "log.compress.lammps")
    c = ep_curve(log)
    raw = log.runs[0]
    expect_kept = int(np.sum(raw["Ek_Ep"] < 0.1))
    assert len(c) == expect_kept and c.n_removed_qs == 60 - expect_kept and c.n_branch == 60
    assert np.all(np.diff(c.nu) > 0)
    off = ep_curve(log, quasistatic=False)
    assert len(off) == 60 and off.n_removed_qs == 0
    unl = ep_curve(log, branch="unloading", quasistatic=False)
    assert len(unl) == 11 and np.all(np.diff(unl.nu) < 0)
    assert "removed" in c.describe()
    with pytest.raises(ValueError, match="branch"):
        ep_curve(log, branch="sideways")


def test_e_at_fixed_pressures() -> None:
    p = np.geomspace(10, 3000, 500)
    e = 0.6 - 0.05 * np.log(p)
    got = e_at(p, e, [20, 100, 1500, 5000])
    np.testing.assert_allclose(got[:3], 0.6 - 0.05 * np.log([20, 100, 1500]), atol=1e-12)
    assert np.isnan(got[3])  # no extrapolation
