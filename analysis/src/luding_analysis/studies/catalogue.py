"""Studies declared as data (inputs/studies.toml): which runs of a deck each study makes.

A study is one block, or several whose runs follow one another (`[[study.NAME]]`):

    [[study.speed]]
    method = "METHOD"                          # a table of [methods], set first
    knobs = {mu = 0.01, mur = 0.1, gr = 0.2}   # fixed knobs (np, the MPI ranks, may be one)
    note = "speed/accuracy: dt = t_c/{dtF:g}"  # str.format of the run's knobs, np and label
    [study.speed.each]                         # axes, their product taken in this order
    dtF = [113, 50, 25]                        # one knob
    "N,np" = [[8, 1], [24, 2]]                 # zipped: one value of each per run
    switch = [{gbr = 0, label = "..."}, {}]    # tables: several knobs per value
    seed = "three"                             # a list of [seeds] by name

`label` is a text for the note only.  A knob may be set once per block (method, knobs or an
axis).  `[study.NAME] union = [...]` is the runs of studies above it without repeats (a shared
run with the note of the last); the study `all` is every study's runs in the file's order
without repeats (a shared run with the note of the first), less those `[all] except` names.
Every value is checked against the deck's schema (luding_analysis.io.decks) as the file is
read: a bad block is an error naming the study, the knob and the value.
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any, Iterator, NamedTuple

try:
    import tomllib
except ImportError:  # Python < 3.11
    import tomli as tomllib  # type: ignore[no-redef]

from luding_analysis.errors import AnalysisError
from luding_analysis.io.decks import COMPRESS, KnobError, Schema, Value

#: Names a block may use besides the deck's knobs.
RANKS, LABEL = "np", "label"


class CatalogueError(AnalysisError):
    """A studies file that names an unknown knob, method or seed list, or a value of the wrong type."""


class Run(NamedTuple):
    """One run of a study: the knobs it sets (the rest at the deck's defaults), its MPI ranks, its note."""

    knobs: dict[str, Value]
    np: int
    note: str


def read_catalogue(path: Path, schema: Schema = COMPRESS) -> Catalogue:
    """The TOML file `path` read and its [seeds] and [methods] checked (its studies: .studies())."""
    try:
        data = tomllib.loads(Path(path).read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise CatalogueError(f"cannot read the studies {path}: {exc}") from exc
    return Catalogue(data, schema, str(path))


def load_catalogue(path: Path, schema: Schema = COMPRESS) -> dict[str, list[Run]]:
    """Every study of the TOML file `path`, and `all`, as lists of runs."""
    return read_catalogue(path, schema).studies()


class Catalogue:
    """The parsed file: its [seeds], its [methods] checked against the schema, its studies."""

    def __init__(self, data: dict[str, Any], schema: Schema, source: str):
        self.schema, self.source = schema, source
        unknown = set(data) - {"seeds", "methods", "study", "all", "folders"}
        if unknown:
            raise CatalogueError(f"{source}: unknown tables {sorted(unknown)} (seeds, methods, study, all, folders)")
        self.seeds: dict[str, list[int]] = {n: [self._value(f"seeds {n!r}", "seed", s) for s in v]
                                            for n, v in data.get("seeds", {}).items()}
        self.methods = {n: {k: self._value(f"method {n!r}", k, v) for k, v in m.items()}
                        for n, m in data.get("methods", {}).items()}
        self.blocks: dict[str, Any] = data.get("study", {})
        self.excluded: list[str] = data.get("all", {}).get("except", [])
        for name in self.excluded:
            if name not in self.blocks:
                raise CatalogueError(f"{source}: [all] except names no study: {name!r}")
        # results/<folder>/ of a study's tables and figures -> the studies whose runs it reads
        self.folders: dict[str, list[str]] = data.get("folders", {})
        for folder, names in self.folders.items():
            missing = [n for n in names if n not in self.blocks]
            if missing:
                raise CatalogueError(f"{source}: [folders] {folder} = {names}: no such study {missing}")

    def _value(self, where: str, name: str, value: object) -> Value | int:
        """A knob's value checked (and as its type), or np's."""
        if name == RANKS:
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise CatalogueError(f"{self.source}: {where}: np = {value!r}: not a positive integer")
            return value
        if name == LABEL:
            if not isinstance(value, str):
                raise CatalogueError(f"{self.source}: {where}: label = {value!r}: not a string")
            return value
        if name not in self.schema.by_name:
            raise CatalogueError(f"{self.source}: {where}: unknown knob {name} = {value!r} "
                                 f"({self.schema.deck} has no such knob)")
        try:
            return self.schema.by_name[name].coerce(value)
        except KnobError as exc:
            raise CatalogueError(f"{self.source}: {where}: {exc}") from None

    def studies(self) -> dict[str, list[Run]]:
        out: dict[str, list[Run]] = {}
        for name, blocks in self.blocks.items():
            if isinstance(blocks, dict) and "union" in blocks:
                missing = [s for s in blocks["union"] if s not in out]
                if missing:
                    raise CatalogueError(f"{self.source}: study {name!r}: union of studies not above it: {missing}")
                out[name] = self._unique((r for s in blocks["union"] for r in out[s]), last=True)
                continue
            runs: list[Run] = []
            for i, block in enumerate(blocks if isinstance(blocks, list) else [blocks]):
                where = f"study {name!r}" + (f" (block {i + 1})" if isinstance(blocks, list) else "")
                runs += self._block(where, block)
            out[name] = runs
        out["all"] = self._unique(r for name, runs in out.items() if name not in self.excluded for r in runs)
        return out

    def _unique(self, runs: Iterator[Run], last: bool = False) -> list[Run]:
        """The runs without repeats (the same knobs, defaults included, and ranks), each where it
        first comes; with `last` as it last comes (its note: a union names a shared run as its
        last part does, the map's Table-2 point as the size axis's 'mono w = 1')."""
        kept: dict[tuple, Run] = {}
        for r in runs:
            key = (tuple(sorted({**self.schema.defaults, **r.knobs}.items())), r.np)
            if last or key not in kept:
                kept[key] = r
        return list(kept.values())

    def _block(self, where: str, block: dict[str, Any]) -> list[Run]:
        unknown = set(block) - {"method", "knobs", "each", "note"}
        if unknown:
            raise CatalogueError(f"{self.source}: {where}: unknown entries {sorted(unknown)} "
                                 "(method, knobs, each, note)")
        fixed: dict[str, Any] = {}
        if "method" in block:
            if block["method"] not in self.methods:
                raise CatalogueError(f"{self.source}: {where}: unknown method {block['method']!r} "
                                     f"(methods: {', '.join(self.methods)})")
            fixed.update(self.methods[block["method"]])
        for k, v in block.get("knobs", {}).items():
            self._set(where, fixed, k, self._value(where, k, v))
        axes = [self._axis(where, k, v) for k, v in block.get("each", {}).items()]
        runs = []
        for combo in itertools.product(*axes):
            knobs = dict(fixed)
            for values in combo:
                for k, v in values.items():
                    self._set(where, knobs, k, v)
            runs.append(self._run(where, knobs, block.get("note", "")))
        return runs

    def _set(self, where: str, knobs: dict[str, Any], name: str, value: Any) -> None:
        if name in knobs:
            raise CatalogueError(f"{self.source}: {where}: {name} is set twice ({knobs[name]!r} and {value!r})")
        knobs[name] = value

    def _axis(self, where: str, key: str, values: Any) -> list[dict[str, Any]]:
        """One axis as the list of what each of its values sets."""
        if key == "seed" and isinstance(values, str):
            if values not in self.seeds:
                raise CatalogueError(f"{self.source}: {where}: seed = {values!r}: no such list in [seeds] "
                                     f"({', '.join(self.seeds)})")
            values = self.seeds[values]
        if not isinstance(values, list) or not values:
            raise CatalogueError(f"{self.source}: {where}: axis {key} = {values!r}: not a list of values")
        if all(isinstance(v, dict) for v in values):    # several knobs per value
            return [{k: self._value(where, k, x) for k, x in v.items()} for v in values]
        names = [n.strip() for n in key.split(",")]
        out = []
        for v in values:
            row = v if len(names) > 1 else [v]
            if not isinstance(row, list) or len(row) != len(names):
                raise CatalogueError(f"{self.source}: {where}: axis {key} = {v!r}: not {len(names)} values")
            out.append({n: self._value(where, n, x) for n, x in zip(names, row)})
        return out

    def _run(self, where: str, knobs: dict[str, Any], note: str) -> Run:
        np_ = knobs.pop(RANKS, 1)
        label = knobs.pop(LABEL, "")
        try:
            text = note.format(**{**self.schema.defaults, **knobs}, np=np_, label=label)
        except (KeyError, ValueError, IndexError) as exc:
            raise CatalogueError(f"{self.source}: {where}: note {note!r}: {exc!r}") from None
        return Run(knobs, np_, text)
