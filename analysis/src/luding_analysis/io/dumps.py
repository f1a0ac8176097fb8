"""LAMMPS text dumps (``dump custom ... id type x y z radius vx vy vz``) through MDAnalysis."""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, Sequence

import numpy as np

from luding_analysis.errors import DumpError, MissingFileError


@dataclass
class Frame:
    """One dump frame: positions wrapped into [0, L), radii (or None), orthogonal box lengths."""

    step: int
    positions: np.ndarray
    radii: np.ndarray | None
    box: np.ndarray
    source: Path

    @property
    def n(self) -> int:
        return len(self.positions)

    @property
    def volume(self) -> float:
        return float(np.prod(self.box))

    @property
    def volume_fraction(self) -> float:
        if self.radii is None:
            raise DumpError(f"{self.source}: no radius column, volume fraction unknown")
        return float(np.sum(4.0 / 3.0 * np.pi * self.radii ** 3) / self.volume)

    @property
    def mean_diameter(self) -> float:
        if self.radii is None:
            raise DumpError(f"{self.source}: no radius column; give the diameter explicitly")
        return float(2.0 * np.mean(self.radii))


def first_step(path: Path) -> int:
    """Timestep of the first frame, read cheaply (for ordering dump files)."""
    with open(path, "rt", errors="replace") as fh:
        head = [fh.readline() for _ in range(2)]
    if not head[0].startswith("ITEM: TIMESTEP"):
        raise DumpError(f"{path} is not a LAMMPS text dump (first line is not 'ITEM: TIMESTEP')")
    return int(head[1].split()[0])


def read_frames(path: str | os.PathLike[str], steps: Sequence[int] | None = None) -> Iterator[Frame]:
    """Frames of one dump file (all, or those whose step is in `steps`).

    MDAnalysis keeps positions as float32; contact detection needs overlaps of a
    few 1e-9 of the box, so x, y, z are also read as additional (float64) columns.
    """
    import MDAnalysis as mda  # slow import: only when dumps are read

    path = Path(path)
    if not path.is_file():
        raise MissingFileError(f"dump file not found: {path}")
    first_step(path)
    with open(path, "rt", errors="replace") as fh:
        for line in fh:
            if line.startswith("ITEM: ATOMS"):
                cols = line.split()[2:]
                break
        else:
            raise DumpError(f"{path} has no 'ITEM: ATOMS' section")
    extra = [c for c in ("radius", "x", "y", "z") if c in cols]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # guessed masses, missing dt: irrelevant here
            # dt given only to silence the "no dt" warning: times are not used, steps are
            u = mda.Universe(str(path), format="LAMMPSDUMP", additional_columns=extra, dt=1.0)
    except Exception as exc:  # MDAnalysis raises many kinds on malformed files
        raise DumpError(f"MDAnalysis cannot read dump {path}: {exc}") from exc
    wanted = None if steps is None else set(int(s) for s in steps)
    for ts in u.trajectory:
        step = int(ts.data["step"])
        if wanted is not None and step not in wanted:
            continue
        dims = np.asarray(ts.dimensions, dtype=float)
        if not np.allclose(dims[3:], 90.0):
            raise DumpError(f"{path}: triclinic box at step {step}; only orthogonal boxes are supported")
        box = dims[:3].copy()
        if all(c in ts.data for c in ("x", "y", "z")):
            pos = np.column_stack([ts.data["x"], ts.data["y"], ts.data["z"]]).astype(float)
        else:
            pos = ts.positions.astype(float)
        pos = np.mod(pos, box)  # origin shift is irrelevant in a periodic box
        radii = np.asarray(ts.data["radius"], dtype=float).copy() if "radius" in ts.data else None
        yield Frame(step, pos, radii, box, path)


def list_frames(paths: Sequence[Path]) -> list[tuple[int, Path]]:
    """(step, file) of every frame in `paths`, ordered by step; scans only the TIMESTEP lines."""
    out: list[tuple[int, Path]] = []
    for path in paths:
        first_step(path)
        with open(path, "rt", errors="replace") as fh:
            expect = False
            for line in fh:
                if expect:
                    out.append((int(line.split()[0]), path))
                    expect = False
                elif line.startswith("ITEM: TIMESTEP"):
                    expect = True
    return sorted(out)


def load_frames(paths: Sequence[Path], steps: Sequence[int] | None = None) -> list[Frame]:
    """Frames from several files, ordered by step."""
    frames = [f for path in paths for f in read_frames(path, steps)]
    if not frames:
        what = "no frames" if steps is None else f"no frames at steps {', '.join(map(str, steps))}"
        raise DumpError(f"{what} in {', '.join(str(p) for p in paths) or 'no dump files'}")
    return sorted(frames, key=lambda f: f.step)


@dataclass
class Table:
    """One frame of a LAMMPS text dump as its columns: a per-atom dump (`ITEM: ATOMS`) or a local one
    (`ITEM: ENTRIES`, e.g. compute pair/local and property/local), with the box and which of its
    axes are periodic."""

    step: int
    box: np.ndarray                       # (3, 2): lo, hi per axis
    periodic: tuple[bool, bool, bool]
    columns: dict[str, np.ndarray]
    source: Path

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def column(self, name: str) -> np.ndarray:
        if name not in self.columns:
            raise DumpError(f"{self.source}: no column '{name}' at step {self.step} (it has {', '.join(self.columns)})")
        return self.columns[name]


def read_tables(path: str | os.PathLike[str]) -> list[Table]:
    """Every frame of a text dump, per-atom or local, as columns by name (full precision, in file order)."""
    path = Path(path)
    if not path.is_file():
        raise MissingFileError(f"dump file not found: {path}")
    lines = path.read_text(errors="replace").splitlines()
    tables, i = [], 0
    while i < len(lines):
        if not lines[i].startswith("ITEM: TIMESTEP"):
            raise DumpError(f"{path}:{i + 1}: expected 'ITEM: TIMESTEP', got '{lines[i][:40]}'")
        step, count = int(lines[i + 1].split()[0]), int(lines[i + 3].split()[0])
        flags = lines[i + 4].split()[3:6] or ["pp", "pp", "pp"]
        box = np.array([[float(v) for v in lines[i + 5 + k].split()[:2]] for k in range(3)])
        header = lines[i + 8]
        if not (header.startswith("ITEM: ATOMS") or header.startswith("ITEM: ENTRIES")):
            raise DumpError(f"{path}:{i + 9}: expected 'ITEM: ATOMS' or 'ITEM: ENTRIES', got '{header[:40]}'")
        names = header.split()[2:]
        rows = np.array([line.split() for line in lines[i + 9:i + 9 + count]], dtype=float).reshape(count, len(names))
        tables.append(Table(step, box, tuple(f == "pp" for f in flags), {n: rows[:, k] for k, n in enumerate(names)}, path))
        i += 9 + count
    return tables
