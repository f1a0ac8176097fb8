"""The record's generated files: results/index.csv (one row per kept run: its studies, ranks,
non-default knobs, the commit it ran at and its state) and a study's one compact data file,
results/<study>/curves.csv.gz (the quasi-static e(p) of its runs, with a run column).  Both are
written byte for byte the same when nothing changed (sorted rows, gzip without a time stamp)."""

from __future__ import annotations

import csv
import gzip
import io
import json
from dataclasses import dataclass
from pathlib import Path

from luding_analysis.errors import MissingFileError
from luding_analysis.io.provenance import read_provenance

INDEX_COLUMNS = ("run", "studies", "np", "knobs", "commit", "modified_files", "state")
CURVE_COLUMNS = ("run", "branch", "Step", "nu", "p", "e")


@dataclass(frozen=True)
class IndexRow:
    run: str
    studies: tuple[str, ...]
    np: int
    knobs: str           # the knobs that differ from the deck's defaults, "name=value" joined by spaces
    state: str


def write_index(rows: list[IndexRow], results: Path, out: Path) -> Path:
    """results/index.csv; the commit and its count of modified files from each run's provenance."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(INDEX_COLUMNS)
    for r in sorted(rows, key=lambda r: r.run):
        prov = read_provenance(results / r.run / "provenance.json")
        modified = prov.raw.get("git_modified_files", "")
        w.writerow([r.run, " ".join(r.studies), r.np, r.knobs, (prov.git_commit or "")[:12], modified, r.state])
    out.write_text(buf.getvalue())
    return out


def _curve_rows(run: str, result: Path) -> list[list[str]]:
    rows = []
    for branch in ("loading", "unloading"):
        path = result / f"e_p_{branch}.csv"
        if not path.is_file():
            if branch == "loading":
                raise MissingFileError(f"{path} not found: run `make results` (luding-analysis derive) first")
            continue
        with open(path, newline="") as fh:
            reader = csv.reader(fh)
            head = next(reader)
            if tuple(head) != CURVE_COLUMNS[2:]:
                raise MissingFileError(f"{path}: columns {head}, expected {list(CURVE_COLUMNS[2:])}")
            rows += [[run, branch, *line] for line in reader]
    return rows


def write_study_curves(runs: list[tuple[str, Path]], out: Path) -> Path:
    """out (…/curves.csv.gz): every run's e_p_loading.csv and e_p_unloading.csv stacked, sorted by run."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CURVE_COLUMNS)
    for run, result in sorted(dict(runs).items()):
        w.writerows(_curve_rows(run, result))
    out.parent.mkdir(parents=True, exist_ok=True)
    with gzip.GzipFile(out, "wb", mtime=0) as fh:
        fh.write(buf.getvalue().encode())
    return out


def read_study_curves(path: Path) -> dict[str, list[list[str]]]:
    """curves.csv.gz back as {run: rows as written}."""
    with gzip.open(path, "rt", newline="") as fh:
        reader = csv.reader(fh)
        next(reader)
        out: dict[str, list[list[str]]] = {}
        for row in reader:
            out.setdefault(row[0], []).append(row)
    return out


def curves_match(path: Path, runs: list[tuple[str, Path]]) -> list[str]:
    """The runs whose derived curves differ from (or are missing in) a study's curves.csv.gz."""
    kept = read_study_curves(path)
    return [run for run, result in sorted(dict(runs).items()) if kept.get(run) != _curve_rows(run, result)]


def knobs_text(knobs: dict, defaults: dict) -> str:
    return " ".join(f"{k}={json.dumps(v) if isinstance(v, str) and ' ' in v else v}"
                    for k, v in sorted(knobs.items()) if k in defaults and v != defaults[k])
