"""The analysis package on a real log of the project's short deck (fixtures/real)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from luding_analysis.physics.curves import ep_curve
from luding_analysis.io.logs import read_log

REAL = Path(__file__).resolve().parent / "fixtures" / "real"
HEADER = "Step Time nu e p pdk C Ek Ep Ek_Ep Ncontact Nslide grow".split()


def test_real_log_reads_whole():
    log = read_log(REAL / "log.lammps")
    assert (log.program, log.version) == ("LAMMPS", "4 Feb 2025")
    assert len(log.runs) >= 3 and all(r.complete for r in log.runs)
    assert log.names == HEADER
    rows = log.concatenated()
    assert np.all(np.diff(rows["Step"]) > 0)
    grow = rows["grow"]
    assert {0.0, 1.0, -1.0} <= set(grow.tolist())  # gas, loading and unloading are all there
    np.testing.assert_allclose(rows["e"], 1 / rows["nu"] - 1, rtol=1e-8)


def test_real_log_killed_mid_line(tmp_path):
    text = (REAL / "log.lammps").read_text()
    cut = tmp_path / "log.lammps"
    cut.write_text(text[: int(0.6 * len(text))])  # a run killed while writing a line
    log = read_log(cut)
    assert not log.runs[-1].complete
    full = read_log(REAL / "log.lammps")
    assert 0 < len(log.concatenated()["Step"]) < len(full.concatenated()["Step"])


def test_real_loading_curve_and_fit_command(tmp_path):
    log = read_log(REAL / "log.lammps")
    curve = ep_curve(log)
    p, e = curve.p, curve.e
    assert len(p) > 50 and np.all(np.diff(p) > 0) and np.all(np.diff(e) < 0)  # e falls as p rises
    run = tmp_path / "run"
    shutil.copytree(REAL, run)
    proc = subprocess.run([sys.executable, "-m", "luding_analysis.cli", "fit", str(run)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "e at fixed pressures" in proc.stdout
    assert (run / "analysis" / "fit.json").exists()
