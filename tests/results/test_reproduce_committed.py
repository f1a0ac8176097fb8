"""inputs/reproduce.py against the committed results (make check-results, not make test): the table
reads every committed result, and make run's default case rerun to nu = 0.7 lies within the measured
scatter of its committed curve (about 2.5 minutes on 2 cores)."""

from __future__ import annotations

import json
import re
import subprocess
import sys

from lammps_helpers import ROOT, _child_env, load_script

R = load_script(ROOT / "inputs" / "reproduce.py", "reproduce")   # the catalogue of studies and runs
PY = sys.executable


def test_check_reruns_the_committed_default_case_within_its_measured_scatter(tmp_path):
    """make run's case (committed with two more seeds, study default_seeds) rerun to nu = 0.7 against
    its committed curve: the tolerance is 1.5 x the windowed p(nu) scatter of those siblings."""
    rid = R.studies()["default"][0].id
    env = _child_env()
    env.update(LUDING_RUNS=str(tmp_path / "runs"))   # the committed results/ are the reference
    p = subprocess.run([PY, str(ROOT / "inputs" / "reproduce.py"), "--check", rid, "--check-numax", "0.7"],
                       cwd=ROOT, capture_output=True, text=True, timeout=600, env=env)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    tol = re.search(r"\[check\] tolerance ([\d.e-]+): 1.5 x the largest windowed difference .* to 2 committed", p.stdout)
    assert tol and 0.01 < float(tol.group(1)) < 0.4, p.stdout   # measured 0.30 (two siblings)
    assert len(re.findall(r"\[check\] nu in .* p committed ([\d.e+]+)", p.stdout)) >= 2
    # 'identical' is said only when every common line is
    same = re.search(r"p identical \(to 1e-8\) on all (\d+) common lines", p.stdout)
    assert same or re.search(r"p differs from step \d+", p.stdout)
    assert "OK" in p.stdout


def test_the_table_reads_every_committed_result(tmp_path, monkeypatch):
    committed = sorted((ROOT / "results").glob("*/run.json"))
    out = R.table(tmp_path / "table.md")
    first = out.read_text().split("## ")[0]
    rows = [line for line in first.splitlines() if line.startswith("| mu")]
    assert len(rows) == len(committed)
    for rj in committed:
        info = json.loads(rj.read_text())
        assert (rj.parent / "p_nu.csv").is_file() and (rj.parent / "e_p_loading.csv").is_file(), rj.parent
        # a fit, or the reason the run's data determine none (derive writes it into fit.txt)
        fitted = (rj.parent / "fit" / "fit.json").is_file()
        assert fitted or (rj.parent / "fit.txt").read_text().startswith("luding-analysis: error:"), rj.parent
        assert R.parse_id(info["id"]) is not None
