"""The committed record comes back from what it keeps (make check-results, not make test): every
kept run derives, and the study tables, results/table.md, results/index.csv and each study
folder's curves.csv.gz made again from the derived files equal the committed ones (but for the
line naming the commit they were made at).  Needs `make results` first (check_results.sh runs it)."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from lammps_helpers import ROOT, load_script
from luding_analysis.jobs.record import curves_match
from luding_analysis.jobs.results import kept_runs

R = load_script(ROOT / "inputs" / "reproduce.py", "reproduce")
RESULTS = ROOT / "results"
COMMIT = re.compile(r"at commit [0-9a-f]{7,40}")


def same_but_commit(made: Path, committed: Path) -> bool:
    return COMMIT.sub("at commit X", made.read_text()) == COMMIT.sub("at commit X", committed.read_text())


def test_every_kept_run_has_its_derived_files():
    runs = kept_runs(RESULTS)
    assert len(runs) >= 549
    missing = [r.name for r in runs if not (r / "p_nu.csv").is_file() or not (r / "e_p_loading.csv").is_file()]
    assert not missing, f"not derived (make results): {missing[:5]}"
    fits = [r for r in runs if (r / "fit.txt").is_file()]
    assert len(fits) >= 543


@pytest.mark.parametrize("folder", sorted(R.STUDIES.folders))
def test_a_study_folders_curves_come_back(folder: str):
    st = R.studies()
    runs = {r.id: R.result_dir(r) for name in R.STUDIES.folders[folder] for r in st[name]
            if (R.result_dir(r) / "run.json").is_file()}
    assert runs
    assert curves_match(RESULTS / folder / "curves.csv.gz", list(runs.items())) == []


def test_a_changed_curve_is_caught(tmp_path: Path):
    """curves_match must see one changed digit in one run's curve."""
    run = next(r for r in kept_runs(RESULTS) if r.parent == RESULTS)
    copy = tmp_path / run.name
    copy.mkdir()
    shutil.copy(run / "e_p_loading.csv", copy / "e_p_loading.csv")
    lines = (copy / "e_p_loading.csv").read_text().splitlines()
    cells = lines[5].split(",")
    cells[-1] = repr(float(cells[-1]) * (1 + 1e-6))
    lines[5] = ",".join(cells)
    (copy / "e_p_loading.csv").write_text("\n".join(lines) + "\n")
    st = R.studies()
    folder = next(f for f in sorted(R.STUDIES.folders) if run.name in {r.id for n in R.STUDIES.folders[f] for r in st[n]})
    assert curves_match(RESULTS / folder / "curves.csv.gz", [(run.name, copy)]) == [run.name]


def test_the_index_comes_back(tmp_path: Path):
    made = R.index(tmp_path / "index.csv")[0]
    assert made.read_bytes() == (RESULTS / "index.csv").read_bytes()


def test_the_table_of_all_results_comes_back(tmp_path: Path):
    made = R.table(tmp_path / "table.md")
    assert made.read_text() == (RESULTS / "table.md").read_text()


def test_the_study_reports_come_back(tmp_path: Path):
    """drivers/, tension/, map/ and ladder/ tables made again from the derived files, into a temp folder."""
    from luding_analysis.studies.ensembles import drivers_report
    from luding_analysis.studies.ladder import ladder_report
    from luding_analysis.studies.sensitivity import map_report
    from luding_analysis.studies.tension import tension_report

    st = R.studies()
    data = {name: [(r.k, RESULTS / r.id) for r in rs] for name, rs in st.items()}
    drivers_report(data["drivers"], tmp_path / "drivers")
    tension_report(data["tension"], tmp_path / "tension")
    map_report(data, tmp_path / "map", R.DEFAULTS, R.MAKE_RUN["dt"])
    ladder_report(data["ladder"] + data["ladder_tension"], tmp_path / "ladder", RESULTS / "ladder" / "cost.csv",
                  RESULTS / "plates", RESULTS / "drum", RESULTS / "hopper")
    tables = ["drivers/table.md", "tension/table.md", "map/table.md", "map/points.csv", "map/cheaper.md",
              "ladder/table.md", "ladder/tension.md", "ladder/die.md", "ladder/drum.md", "ladder/hopper.md", "ladder/verdicts.csv"]
    differ = [t for t in tables if not same_but_commit(tmp_path / t, RESULTS / t)]
    assert not differ, f"made again, these differ from the committed: {differ}"
