"""The documentation's knob tables, made from the decks' schemas (luding_analysis.io.decks), and
their sections in the docs rewritten in place between marker comments
(`<!-- knobs:NAME begin -->` ... `<!-- knobs:NAME end -->`), so that the tables cannot drift
from the decks: `luding-analysis knobs --write` after a schema changes; a test compares them."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from luding_analysis.errors import AnalysisError
from luding_analysis.io.decks import COMPRESS, PLATES, Knob, Schema, fmt


def _default(k: Knob) -> str:
    text = fmt(k.default)
    return f"`{text}`" if text else '`""`'


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def run_id_table(schema: Schema = COMPRESS) -> str:
    """The parts of a run id in order: the head always, the others where the knob differs from
    its default, then the ranks."""
    head = "_".join(f"{k.token}<{k.name}>" for k in schema.knobs if k.head)
    lines = [f"A run id is `{head}`, then `_<part>` for each knob below that differs from its default, "
             "in this order (a list such as `stargets` joined by `-`), then `_np<ranks>` above one MPI rank; "
             "everything not named is at the deck's default.", "",
             "| part | knob | default | meaning |", "|---|---|---|---|"]
    for k in schema.knobs:
        if k.token is None:
            continue
        part = f"{k.token}<{k.name}>" if (k.head or k.joins) else f"_{k.token}<{k.name}>"
        where = " (always)" if k.head else f" (right after `{schema.by_name[k.joins].token}`)" if k.joins else ""
        lines.append(f"| `{part}`{where} | `{k.name}` | {_default(k)} | {_cell(k.doc)} |")
    lines.append("| `_np<ranks>` | | `1` | MPI ranks |")
    return "\n".join(lines)


def knob_table(schema: Schema) -> str:
    """Every knob of a deck: its name in run ids (if any), in provenance.json, its default and meaning."""
    ids = any(k.token for k in schema.knobs)
    head = ["deck knob"] + (["run id"] if ids else []) + ["provenance", "default", "meaning"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for k in schema.knobs:
        row = [f"`{k.name}`" if k.deck else f"`{k.name}` (catalogue)"]
        if ids:
            row.append(f"`{k.token}`" if k.token else "")
        row += [f"`{k.provenance}`" if k.provenance else "—", _default(k), _cell(k.doc)]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


@dataclass(frozen=True)
class Section:
    """A generated section: the file (from the repository root), its marker name, its text."""

    path: str
    name: str
    make: Callable[[], str]

    @property
    def begin(self) -> str:
        return f"<!-- knobs:{self.name} begin (made by `luding-analysis knobs --write` from luding_analysis.io.decks) -->"

    @property
    def end(self) -> str:
        return f"<!-- knobs:{self.name} end -->"


SECTIONS: tuple[Section, ...] = (
    Section("results/README.md", "run-ids", lambda: run_id_table(COMPRESS)),
    Section("docs/scene.md", "compress", lambda: knob_table(COMPRESS)),
    Section("docs/scene.md", "plates", lambda: knob_table(PLATES)),
)


def _span(text: str, section: Section, path: Path) -> re.Match:
    m = re.search(rf"^<!-- knobs:{re.escape(section.name)} begin\b.*?-->\n(.*?)^{re.escape(section.end)}$",
                  text, re.M | re.S)
    if not m:
        raise AnalysisError(f"{path}: no section between {section.begin} and {section.end}")
    return m


def current(root: Path, section: Section) -> str:
    """The text a section holds now in its file."""
    path = root / section.path
    return _span(path.read_text(), section, path)[1].rstrip("\n")


def rewrite(root: Path, sections: tuple[Section, ...] = SECTIONS) -> list[Path]:
    """Each section's text made anew in its file; the files that changed."""
    changed = []
    for section in sections:
        path = root / section.path
        text = path.read_text()
        m = _span(text, section, path)
        new = text[:m.start()] + f"{section.begin}\n{section.make()}\n{section.end}" + text[m.end():]
        if new != text:
            path.write_text(new)
            if path not in changed:
                changed.append(path)
    return changed
