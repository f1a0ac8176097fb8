"""What a RUN_DIR is: one folder with a thermo log, its provenance JSON and dumps.

File names are discovered by the patterns below; each can be overridden (CLI
options --log, --provenance, --dumps). A log file may be given instead of a
folder; the other files are then looked for next to it.
"""

from __future__ import annotations

import fnmatch
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

from luding_analysis.errors import AnalysisError, MissingFileError

#: Log names tried in order; the first pattern with exactly one match wins.
LOG_PATTERNS: tuple[str, ...] = ("log.lammps", "log.liggghts", "log.lammps.gz", "log.liggghts.gz", "*.log", "log.*")
#: Provenance names tried in order ({stem} is the log's name without its suffix).
PROVENANCE_PATTERNS: tuple[str, ...] = ("provenance.json", "{log}.json", "{stem}.provenance.json", "*provenance*.json")
#: Dump names (one file per dump or one file with many frames).
DUMP_PATTERNS: tuple[str, ...] = ("dump.*.lammpstrj", "dump*.lammpstrj", "*.lammpstrj", "dump.*", "*.dump")

# files that match the broad patterns but are never logs or dumps
_NOT_LOG_SUFFIXES = (".json", ".lammpstrj", ".dump", ".png", ".pdf", ".csv", ".md", ".txt", ".py")


@dataclass
class RunDir:
    """Resolved paths of one run."""

    root: Path
    log: Path
    provenance: Path | None
    dumps: list[Path] = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.root.name if self.log.parent == self.root else self.log.stem


def _glob(folder: Path, pattern: str) -> list[Path]:
    return sorted(p for p in folder.iterdir() if p.is_file() and fnmatch.fnmatch(p.name, pattern))


def find_log(folder: Path, patterns: Sequence[str] = LOG_PATTERNS) -> Path:
    """The thermo log in `folder`; error if none, or several without a clear choice."""
    looked: list[str] = []
    for pattern in patterns:
        hits = [p for p in _glob(folder, pattern) if not p.name.endswith(_NOT_LOG_SUFFIXES)
                and not fnmatch.fnmatch(p.name, "dump*")]
        looked.append(pattern)
        if len(hits) == 1:
            return hits[0]
        if len(hits) > 1:
            raise AnalysisError(f"several logs in {folder} match {pattern!r}: "
                                f"{', '.join(p.name for p in hits)}; choose one with --log NAME")
    raise MissingFileError(f"no log file in {folder} (looked for {', '.join(looked)}; use --log NAME)")


def find_provenance(folder: Path, log: Path, patterns: Sequence[str] = PROVENANCE_PATTERNS) -> Path | None:
    for pattern in patterns:
        pattern = pattern.format(log=log.name, stem=log.stem)
        hits = _glob(folder, pattern)
        if hits:
            return hits[0]
    return None


def find_dumps(folder: Path, patterns: Sequence[str] = DUMP_PATTERNS) -> list[Path]:
    for pattern in patterns:
        hits = _glob(folder, pattern)
        if hits:
            return hits
    return []


def resolve(path: str | os.PathLike[str], log: str | None = None, provenance: str | None = None,
            dumps: str | None = None) -> RunDir:
    """Find log, provenance and dumps of a run given its folder (or its log file)."""
    path = Path(path)
    if not path.exists():
        raise MissingFileError(f"no such run directory or log file: {path}")
    if path.is_file():
        folder, log_path = path.parent, path
    else:
        folder = path
        if log is not None:
            log_path = Path(log) if Path(log).is_absolute() else folder / log
            if not log_path.is_file():
                raise MissingFileError(f"log file not found: {log_path}")
        else:
            log_path = find_log(folder)
    if provenance is not None:
        prov: Path | None = Path(provenance) if Path(provenance).is_absolute() else folder / provenance
        if not prov.is_file():
            raise MissingFileError(f"provenance file not found: {prov}")
    else:
        prov = find_provenance(folder, log_path)
    dump_paths = find_dumps(folder, (dumps,) if dumps else DUMP_PATTERNS)
    return RunDir(root=folder, log=log_path, provenance=prov, dumps=dump_paths)
