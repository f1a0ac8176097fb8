"""Reader for LAMMPS (and LIGGGHTS) thermo logs: one columnar block per `run`.

LAMMPS ships ``lammps.formats.LogFile``, but it drops a run that was killed (no
``Loop time`` line), raises on a truncated last line and is not installed in the
project's venv, so this module has its own small reader. It handles the one-line
thermo style (``thermo_style custom``/``one``); ``multi`` and ``yaml`` styles are
reported as unsupported.
"""

from __future__ import annotations

import gzip
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping

import numpy as np

from luding_analysis.errors import LogReadError, MissingColumnsError, MissingFileError

#: Column names the analysis uses (header of inputs/in.compress, thermo_modify colname).
CANONICAL_COLUMNS: tuple[str, ...] = (
    "Step", "Time", "nu", "e", "p", "pdk", "C", "Ek", "Ep", "Ek_Ep", "Ncontact", "Nslide", "grow",
)

#: Default raw -> canonical renames, for LIGGGHTS or decks without thermo_modify colname.
#: Besides these, a ``v_``/``c_``/``f_`` prefix is stripped when what remains is canonical.
DEFAULT_ALIASES: dict[str, str] = {
    "step": "Step",
    "time": "Time",
    "v_p": "p",
    "f_grow[1]": "nu",
    "f_grow[2]": "grow",
    "v_pdk": "pdk",
    "v_ekep": "Ek_Ep",
    "v_Ek_Ep": "Ek_Ep",
    "c_coord": "C",
}

_PREFIXES = ("v_", "c_", "f_")
_VERSION_RE = re.compile(r"^\s*(LAMMPS|LIGGGHTS)\s*\((.*)\)\s*$")
_LOOP_RE = re.compile(r"^Loop time of ([-+.\deE]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
# the timing breakdown after a run ("Comm    | min | avg | max | %varavg | %total") and the
# per-rank statistics ("Nghost:    1234 ave ...")
_TIMING_RE = re.compile(r"^(\w+)\s*\|[^|]*\|[^|]*\|[^|]*\|[^|]*\|\s*([-+.\deE]+)\s*$")
# LIGGGHTS 3.8 (LAMMPS of 2013) writes it as "Pair  time (%) = 43.37 (60.55)"
_OLD_TIMING_RE = re.compile(r"^(\w+)\s+time \(%\) = [-+.\deE]+ \(([-+.\deE]+)\)\s*$")
_WALL_RE = re.compile(r"^Total wall time: (\d+):(\d+):(\d+)")
_PER_RANK_RE = re.compile(r"^(Nlocal|Nghost|Neighs|FullNghs):\s+([-+.\deE]+) ave")


@dataclass
class ThermoRun:
    """Thermo output of one `run`: columns by name (after aliasing), in log order."""

    columns: dict[str, np.ndarray]
    raw_names: list[str]
    index: int
    first_line: int
    complete: bool
    skipped_lines: int = 0
    renamed: dict[str, str] = field(default_factory=dict)
    derived: list[str] = field(default_factory=list)

    @property
    def names(self) -> list[str]:
        return list(self.columns)

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def __contains__(self, name: str) -> bool:
        return name in self.columns

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]


@dataclass
class ThermoLog:
    """All runs of one log file plus what the reader noticed on the way."""

    path: Path
    runs: list[ThermoRun]
    program: str = ""
    version: str = ""
    warnings: list[tuple[int, str]] = field(default_factory=list)
    errors: list[tuple[int, str]] = field(default_factory=list)
    truncated_last_line: bool = False
    loop_steps: int = 0          # steps integrated, summed over the 'Loop time' lines
    loop_seconds: float = 0.0    # their wall time
    loops: list[tuple[float, int, int]] = field(default_factory=list)   # each loop's (seconds, steps, atoms)
    procs: int = 0               # MPI ranks of the last 'Loop time' line
    atoms: int = 0               # atoms of the last 'Loop time' line
    wall_seconds: float = 0.0    # 'Total wall time', summed over the segments of a resumed run
    timing: dict[str, float] = field(default_factory=dict)      # section -> % of the last loop
    per_rank: dict[str, float] = field(default_factory=dict)    # Nlocal, Nghost, ...: average per rank

    @property
    def names(self) -> list[str]:
        """Union of column names over all runs, first-seen order."""
        seen: dict[str, None] = {}
        for run in self.runs:
            for name in run.columns:
                seen.setdefault(name, None)
        return list(seen)

    def require(self, needed: Iterable[str], purpose: str) -> None:
        """Raise MissingColumnsError unless every run with data that has any of the `needed`
        columns has all of them, and one run has them (a set-up run with another thermo style,
        such as a deck's `run 0` before its own thermo output, is not the scene's output)."""
        needed = list(needed)
        runs = [r for r in self.runs if len(r) and any(n in r for n in needed)]
        missing = sorted({n for r in runs for n in needed if n not in r}, key=needed.index) if runs else needed
        if missing:
            raise MissingColumnsError(str(self.path), missing, self.names, purpose)

    def concatenated(self, names: Iterable[str] | None = None) -> dict[str, np.ndarray]:
        """Rows of all runs in order; a column absent from a run is NaN there.

        LAMMPS repeats the last thermo line of a run as step 0 of the next run;
        that duplicate (same Step as the previous row) is dropped.
        """
        names = list(names) if names is not None else self.names
        parts: dict[str, list[np.ndarray]] = {n: [] for n in names}
        parts["run"] = []
        last_step: float | None = None
        for run in self.runs:
            n = len(run)
            if n == 0:
                continue
            start = 0
            if last_step is not None and "Step" in run and run["Step"][0] == last_step:
                start = 1
            for name in names:
                col = run.columns.get(name)
                parts[name].append(col[start:].astype(float) if col is not None else np.full(n - start, np.nan))
            parts["run"].append(np.full(n - start, run.index))
            if "Step" in run:
                last_step = run["Step"][-1]
        return {k: (np.concatenate(v) if v else np.empty(0)) for k, v in parts.items()}


def parse_aliases(items: Iterable[str]) -> dict[str, str]:
    """Turn ``RAW=NAME`` strings (command line) into a mapping."""
    out: dict[str, str] = {}
    for item in items:
        raw, sep, name = item.partition("=")
        if not sep or not raw.strip() or not name.strip():
            raise ValueError(f"alias {item!r} is not of the form RAW=NAME")
        out[raw.strip()] = name.strip()
    return out


def _is_float(tok: str) -> bool:
    try:
        float(tok)
    except ValueError:
        return False
    return True


def _rename(raw: list[str], user: Mapping[str, str]) -> tuple[list[str], dict[str, str]]:
    """Canonical names for one header: user aliases first, then defaults, then prefix stripping."""
    names = list(raw)
    renamed: dict[str, str] = {}
    taken = set(raw)
    for i, name in enumerate(raw):
        target = user.get(name)
        if target is None:
            target = DEFAULT_ALIASES.get(name)
            if target is None and name.startswith(_PREFIXES) and name[2:] in CANONICAL_COLUMNS:
                target = name[2:]
            # a default must never hide a column the deck already names canonically
            if target is not None and target in taken:
                target = None
        if target is not None and target != name:
            names[i] = target
            renamed[name] = target
            taken.add(target)
    return names, renamed


def _derive(columns: dict[str, np.ndarray]) -> list[str]:
    """Fill columns that follow from others (e = 1/nu - 1 and back, Ek_Ep = Ek/Ep)."""
    derived = []
    with np.errstate(divide="ignore", invalid="ignore"):
        if "e" not in columns and "nu" in columns:
            columns["e"] = 1.0 / columns["nu"] - 1.0
            derived.append("e")
        if "nu" not in columns and "e" in columns:
            columns["nu"] = 1.0 / (1.0 + columns["e"])
            derived.append("nu")
        if "Ek_Ep" not in columns and "Ek" in columns and "Ep" in columns:
            columns["Ek_Ep"] = columns["Ek"] / columns["Ep"]
            derived.append("Ek_Ep")
    return derived


def read_log(path: str | os.PathLike[str], aliases: Mapping[str, str] | None = None) -> ThermoLog:
    """Read every thermo block of a LAMMPS/LIGGGHTS log.

    A gzip-compressed log (``.gz``) is read as it is.  A block starts at a header line whose first word is ``Step`` and ends at
    ``Loop time of``, at the next header, or at the end of the file (a killed
    run, marked ``complete=False``). Inside a block, lines that are not exactly
    one number per column (warnings, fix print output, a line cut short) are
    skipped and counted. A last line without its newline is dropped: the run
    was killed while writing it, so even a parseable one may hold cut numbers.
    """
    path = Path(path)
    user = dict(aliases or {})
    if not path.exists():
        raise MissingFileError(f"log file not found: {path}")
    if path.is_dir():
        raise LogReadError(f"{path} is a directory, not a log file")
    try:
        data = path.read_bytes()
        if path.suffix == ".gz":   # a committed log (results/<run>/log.lammps.gz)
            data = gzip.decompress(data)
    except OSError as exc:
        raise LogReadError(f"cannot read log {path}: {exc.strerror or exc}") from exc
    if not data.strip():
        raise LogReadError(f"log {path} is empty")
    if b"\x00" in data[:4096] and b"Step" not in data:
        raise LogReadError(f"log {path} is not a text file")
    text = data.decode("utf-8", errors="replace")
    lines = text.split("\n")
    truncated = not text.endswith("\n")
    if truncated:
        lines = lines[:-1]  # the cut line; may be parseable but wrong
    elif lines and lines[-1] == "":
        lines = lines[:-1]

    log = ThermoLog(path=path, runs=[], truncated_last_line=truncated)
    raw_names: list[str] | None = None
    rows: list[list[float]] = []
    first_line = 0
    skipped = 0
    unsupported_style = ""

    def close(complete: bool) -> None:
        nonlocal raw_names, rows, skipped
        if raw_names is None:
            return
        names, renamed = _rename(raw_names, user)
        arr = np.array(rows, dtype=float).reshape(len(rows), len(raw_names))
        columns: dict[str, np.ndarray] = {}
        # renamed columns last, so an explicit alias wins over a clashing original
        order = sorted(range(len(names)), key=lambda j: raw_names[j] in renamed)
        for j in order:
            columns[names[j]] = arr[:, j]
        columns = {n: columns[n] for n in dict.fromkeys(names)}
        if "Step" in columns and np.all(np.isfinite(columns["Step"])):
            columns["Step"] = columns["Step"].astype(np.int64)
        derived = _derive(columns)
        log.runs.append(ThermoRun(columns, list(raw_names), len(log.runs), first_line, complete,
                                  skipped, renamed, derived))
        raw_names, rows, skipped = None, [], 0

    for lineno, line in enumerate(lines, start=1):
        stripped = line.strip()
        if lineno <= 3 and not log.program:
            m = _VERSION_RE.match(line)
            if m:
                log.program, log.version = m.group(1), m.group(2)
        if stripped.startswith("WARNING"):
            log.warnings.append((lineno, stripped))
            continue
        if stripped.startswith("ERROR") or "exited on signal" in stripped:
            log.errors.append((lineno, stripped))
            close(False)
            continue
        tokens = stripped.split()
        if tokens and tokens[0] == "Step" and len(tokens) >= 2 and not any(_is_float(t) for t in tokens):
            close(False)  # a header inside a block: the previous run ended without Loop time
            raw_names, rows, first_line, skipped = tokens, [], lineno, 0
            continue
        if raw_names is None:
            if m := _TIMING_RE.match(stripped) or _OLD_TIMING_RE.match(stripped):
                log.timing[m.group(1)] = float(m.group(2))
            elif m := _WALL_RE.match(stripped):
                log.wall_seconds += int(m.group(1)) * 3600 + int(m.group(2)) * 60 + int(m.group(3))
            elif m := _PER_RANK_RE.match(stripped):
                log.per_rank[m.group(1)] = float(m.group(2))
            if stripped.startswith("---------------- Step"):
                unsupported_style = "multi"
            elif stripped.startswith("keywords: ["):
                unsupported_style = "yaml"
            continue
        if stripped.startswith("Loop time of"):
            m = _LOOP_RE.match(stripped)
            if m:
                log.loop_seconds += float(m.group(1))
                log.procs, log.loop_steps = int(m.group(2)), log.loop_steps + int(m.group(3))
                log.atoms = int(m.group(4))
                log.loops.append((float(m.group(1)), int(m.group(3)), int(m.group(4))))
            close(True)
            continue
        if len(tokens) == len(raw_names):
            try:
                rows.append([float(t) for t in tokens])
                continue
            except ValueError:
                pass
        skipped += 1
    close(False)

    if not any(len(r) for r in log.runs):
        if unsupported_style:
            raise LogReadError(f"log {path} uses thermo_style {unsupported_style}; only the one-line "
                               "style (thermo_style custom ...) is supported")
        if not log.runs:
            raise LogReadError(f"log {path} holds no thermo output (no header line starting with 'Step')")
        raise LogReadError(f"log {path} has thermo headers but no complete thermo line")
    return log


def finite_rows(columns: Mapping[str, np.ndarray], names: Iterable[str]) -> np.ndarray:
    """Mask of rows where all `names` are finite (LAMMPS prints nan/inf as such)."""
    names = list(names)
    n = len(next(iter(columns.values())))
    mask = np.ones(n, dtype=bool)
    for name in names:
        mask &= np.isfinite(np.asarray(columns[name], dtype=float))
    return mask


def check_lines(path: str | os.PathLike[str]) -> dict[str, list[float]]:
    """The CHECK lines a deck prints (`CHECK name v1 v2 ...`: name -> numbers) from a LAMMPS log,
    plain or gzip; the last of each name."""
    path = Path(path)
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt", errors="replace") as text:
        return {fields[1]: [float(v) for v in fields[2:]] for fields in (line.split() for line in text)
                if len(fields) > 1 and fields[0] == "CHECK"}
