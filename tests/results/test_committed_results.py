"""The committed record comes back from what it keeps (make check-results, not make test): every
kept run derives; results/index.csv and each study folder's curves.csv.gz made again equal the
committed ones byte for byte (no arithmetic between the log and them); the study tables and
results/table.md made again from the derived files say what the committed ones say: the same text,
each number within a tenth of its stated error or a unit of its last digit (report_match: fits
and bootstraps end in round-off that differs between CPUs).  Needs `make results` first
(check_results.sh runs it)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from lammps_helpers import ROOT, load_script
from luding_analysis.io.csvtable import read_csv, write_csv
from luding_analysis.jobs.record import curves_match
from luding_analysis.jobs.report_match import report_differences
from luding_analysis.jobs.results import kept_runs

R = load_script(ROOT / "inputs" / "reproduce.py", "reproduce")
RESULTS = ROOT / "results"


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
    assert report_differences(made, RESULTS / "table.md") == []


STUDY_TABLES = ["drivers/table.md", "tension/table.md", "map/table.md", "map/points.csv", "map/cheaper.md",
                "ladder/table.md", "ladder/tension.md", "ladder/die.md", "ladder/drum.md", "ladder/hopper.md",
                "ladder/verdicts.csv"]


def study_reports(out: Path, data: dict[str, list[tuple[dict, Path]]]) -> None:
    """drivers/, tension/, map/ and ladder/ tables made from the derived files of `data`'s runs."""
    from luding_analysis.studies.ensembles import drivers_report
    from luding_analysis.studies.ladder import ladder_report
    from luding_analysis.studies.sensitivity import map_report
    from luding_analysis.studies.tension import tension_report

    drivers_report(data["drivers"], out / "drivers")
    tension_report(data["tension"], out / "tension")
    map_report(data, out / "map", R.DEFAULTS, R.MAKE_RUN["dt"])
    ladder_report(data["ladder"] + data["ladder_tension"], out / "ladder", RESULTS / "ladder" / "cost.csv",
                  RESULTS / "plates", RESULTS / "drum", RESULTS / "hopper")


def committed_data() -> dict[str, list[tuple[dict, Path]]]:
    return {name: [(r.k, RESULTS / r.id) for r in rs] for name, rs in R.studies().items()}


def test_the_study_reports_come_back(tmp_path: Path):
    """drivers/, tension/, map/ and ladder/ tables made again from the derived files, into a temp folder."""
    study_reports(tmp_path, committed_data())
    differ = {t: report_differences(tmp_path / t, RESULTS / t) for t in STUDY_TABLES}
    differ = {t: d[:3] for t, d in differ.items() if d}
    assert not differ, f"made again, these say something else than the committed: {differ}"


def test_the_janssen_table_comes_back(tmp_path: Path):
    """results/janssen/table.md made again from its profiles.json and its runs' knobs."""
    from luding_analysis.studies.janssen import kept_runs, write_products

    runs = kept_runs(RESULTS / "janssen")
    assert len(runs) >= 6
    write_products(tmp_path, runs, {"made_by": "tests/results"})
    assert report_differences(tmp_path / "table.md", RESULTS / "janssen" / "table.md") == []


def test_a_determined_number_that_moved_is_caught(tmp_path: Path):
    """One seed's void ratio raised by 0.5 % (about its seed scatter; the mean of three moves by
    half its standard error) in the drivers study: its table made again no longer matches."""
    from luding_analysis.studies.ensembles import drivers_report

    data = committed_data()["drivers"]
    k, run = next((k, d) for k, d in data if k["drive"] == "grow" and k["mu"] == 0.01 and k["mur"] == 0.1
                  and k["coulomb"] == "repulsive")
    moved = tmp_path / "runs" / run.name
    shutil.copytree(run, moved)
    states = read_csv(run / "p_nu.csv")
    states["e"] = np.asarray(states["e"]) * 1.005
    write_csv([dict(zip(states, row)) for row in zip(*states.values())], moved / "p_nu.csv")
    drivers_report([(k, moved if d == run else d) for k, d in data], tmp_path / "drivers")
    assert report_differences(tmp_path / "drivers" / "table.md", RESULTS / "drivers" / "table.md")
