"""The record's layout: a committed run's folder keeps only primary files, and derive() makes the
rest from them: the curves equal its study's curves.csv.gz, the fit and the g(r) picture come
back; the deck is named by its git blob, which the history holds (make check-results does every run)."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from luding_analysis.jobs.record import curves_match, read_study_curves, write_study_curves
from luding_analysis.jobs.results import DERIVED, derive, git_blob, kept_runs

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "results"
RUN = "mu0.01_mur0.1_gr0.2_N12_s4711_dt8e-06_springbefore"   # make run's default case
KEPT = {"log.lammps.gz", "run.json", "provenance.json", "structure"}


def committed(path: Path) -> list[str]:
    out = subprocess.run(["git", "ls-files", str(path)], cwd=ROOT, capture_output=True, text=True, check=True)
    return out.stdout.split()


def test_a_committed_run_keeps_only_primary_files():
    names = {Path(p).relative_to(f"results/{RUN}").parts[0] for p in committed(RESULTS / RUN)}
    assert names == KEPT
    info = json.loads((RESULTS / RUN / "run.json").read_text())
    deck = info["deck"]
    assert deck["path"] == "inputs/in.compress" and deck["version"] == info["key"]["deck_version"]
    # the deck it read is in the history, as a blob
    subprocess.run(["git", "cat-file", "-e", deck["blob"]], cwd=ROOT, check=True)


def test_git_blob_is_git_hash_object(tmp_path: Path):
    f = tmp_path / "deck.in"
    f.write_bytes(b"variable deckv equal 2\n\xce\xbc\n")
    out = subprocess.run(["git", "hash-object", str(f)], capture_output=True, text=True, check=True)
    assert git_blob(f) == out.stdout.strip()


def test_derive_makes_a_runs_curves_fit_and_picture_again(tmp_path: Path):
    copy = tmp_path / RUN
    shutil.copytree(RESULTS / RUN, copy, ignore=shutil.ignore_patterns(*(Path(p).name for p in DERIVED)))
    assert not (copy / "p_nu.csv").exists() and not (copy / "fit").exists()
    assert not list((copy / "structure").glob("gr_*"))
    derive(copy)
    assert curves_match(RESULTS / "figures" / "curves.csv.gz", [(RUN, copy)]) == []
    assert "two fixed windows" in (copy / "fit.txt").read_text()
    fit = json.loads((copy / "fit" / "fit.json").read_text())
    assert fit["two_windows"]["low"]["params"]["e0"] > 0
    assert (copy / "structure" / f"gr_{RUN}.png").stat().st_size > 10_000
    assert kept_runs(tmp_path) == [copy]


def test_study_curves_are_the_same_bytes_when_made_again(tmp_path: Path):
    a, b = tmp_path / "a", tmp_path / "b"
    for d in (a, b):
        d.mkdir()
        (d / "e_p_loading.csv").write_text("Step,nu,p,e\n1,0.6,20,0.66\n2,0.61,30,0.64\n")
    first = write_study_curves([("run_b", b), ("run_a", a)], tmp_path / "one" / "curves.csv.gz")
    again = write_study_curves([("run_a", a), ("run_b", b)], tmp_path / "two" / "curves.csv.gz")
    assert first.read_bytes() == again.read_bytes()
    assert list(read_study_curves(first)) == ["run_a", "run_b"]


def test_a_study_file_without_the_derived_curves_says_what_to_run(tmp_path: Path):
    from luding_analysis.errors import MissingFileError

    with pytest.raises(MissingFileError, match="make results"):
        write_study_curves([("run", tmp_path)], tmp_path / "curves.csv.gz")
