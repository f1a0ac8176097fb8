"""A real LIGGGHTS 3.8.0 log of inputs/liggghts/in.compress_liggghts is read without aliases."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from luding_analysis.io.logs import read_log
from luding_analysis.physics.curves import ep_curve, phases
from luding_analysis.physics.runs import load_run

REAL = Path(__file__).resolve().parent / "fixtures" / "real_liggghts"


def test_real_liggghts_log_columns_runs_and_provenance() -> None:
    run = load_run(REAL)
    log = run.log
    assert run.files.log.name == "log.liggghts"
    assert log.program == "LIGGGHTS" and "3.8.0" in log.version
    # LIGGGHTS prints v_nu as "nu": the header is already the canonical one
    assert log.names[:12] == ["Step", "Time", "nu", "e", "p", "pdk", "C", "Ek", "Ep", "Ek_Ep", "Ncontact", "grow"]
    assert len(log.runs) >= 6 and all(r.complete for r in log.runs)   # disorder, chunks, last leg, run 0
    rows = phases(log)
    steps = rows["Step"]
    assert np.all(np.diff(steps) > 0)           # repeated first lines of the chunks dropped
    assert run.prov.params["mu"] == 0.01 and run.prov.params["g_r"] == 2.0
    assert run.prov.lammps_version.startswith("Version LIGGGHTS-PUBLIC 3.8.0")
    assert run.prov.raw["units"]["si"]["gamma_n"] == pytest.approx(2e-4)


def test_real_liggghts_log_e_of_p() -> None:
    log = load_run(REAL).log
    curve = ep_curve(log, quasistatic=False)
    assert len(curve) > 50
    assert curve.nu.max() == pytest.approx(0.75, abs=1e-5)
    assert np.allclose(curve.e, 1 / curve.nu - 1, rtol=1e-8)
    hold = phases(log)["phase"] == 0
    assert hold.sum() >= 1                       # the disordering and the last `run 0` are not loading


def test_real_liggghts_timing_breakdown_is_read(tmp_path: Path) -> None:
    """LIGGGHTS writes LAMMPS-2013's breakdown ("Pair  time (%) = 1.2 (34.5)"): the percentages of
    the last loop are read as LAMMPS' table is (bench/frozen.py takes Pair time from them)."""
    log = load_run(REAL).log
    # the last loop is the closing `run 0`: everything in "Other"
    assert log.timing == {"Pair": 0.0, "Neigh": 0.0, "Comm": 0.0, "Outpt": 0.0, "Other": 100.0}
    one = tmp_path / "log.liggghts"
    one.write_text("Step Atoms\n0 10\n100 10\nLoop time of 2.5 on 1 procs for 100 steps with 10 atoms, "
                   "finish time Fri Dec 25 2026\n\nPair  time (%) = 1.5 (60)\nNeigh time (%) = 0.25 (10)\n"
                   "Other time (%) = 0.75 (30)\n\nNeighs:    27353.5 ave 27382 max 27325 min\n")
    got = read_log(one)
    assert got.timing == {"Pair": 60.0, "Neigh": 10.0, "Other": 30.0}
    assert got.loops == [(2.5, 100, 10)] and got.per_rank["Neighs"] == 27353.5
