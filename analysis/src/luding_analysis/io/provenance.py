"""Provenance of runs (the deck's JSON) and of the analysis products made from them."""

from __future__ import annotations

import json
import shlex
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from luding_analysis import __version__
from luding_analysis.errors import AnalysisError
from luding_analysis.io.decks import COMPRESS, schema_for

# the deck's JSON key names are not fixed yet: accept the usual spellings
_KEYS = {
    "params": ("params", "parameters", "vars", "variables"),
    "lammps_version": ("lammps_version", "lammps", "version", "program_version"),
    "git_commit": ("git_commit", "commit", "git", "git_sha"),
    "command": ("command", "cmd", "command_line"),
    "deck": ("deck", "input", "input_file", "script"),
}
#: inputs/in.compress's knob -> provenance names where they differ (gr -> g_r), from its schema
#: (luding_analysis.io.decks, docs/scene.md): a provenance that names no deck is read through them.
PARAM_ALIASES: dict[str, str] = dict(COMPRESS.aliases)
#: Parameters shown in run labels, in this order, when the provenance has them.
LABEL_KEYS: tuple[str, ...] = ("g_r", "mu", "mu_r", "seed")
#: Parameters that only tell repetitions apart (ignored when grouping runs into ensembles).
SEED_KEYS: tuple[str, ...] = ("seed", "rng_seed", "random_seed", "vseed")


@dataclass
class Provenance:
    """What is known about how a run was made."""

    source: str | None
    params: dict[str, Any] = field(default_factory=dict)
    lammps_version: str = ""
    git_commit: str = ""
    command: str = ""
    deck: str = ""
    raw: dict[str, Any] = field(default_factory=dict)

    def label(self, fallback: str) -> str:
        """Short legend label such as 'g_r=0.2 mu=1 mu_r=0.1 seed=3'."""
        parts = [f"{k}={self.params[k]:g}" if isinstance(self.params[k], (int, float)) else f"{k}={self.params[k]}"
                 for k in LABEL_KEYS if k in self.params]
        return " ".join(parts) if parts else fallback

    def group_key(self) -> tuple[tuple[str, str], ...]:
        """Parameters without seeds: runs with equal keys are repetitions."""
        return tuple(sorted((k, repr(v)) for k, v in self.params.items() if k not in SEED_KEYS))

    def summary(self) -> dict[str, Any]:
        return {"source": self.source, "deck": self.deck, "params": self.params,
                "lammps_version": self.lammps_version, "git_commit": self.git_commit, "command": self.command}


def _pick(d: dict[str, Any], names: tuple[str, ...]) -> Any:
    lower = {k.lower(): v for k, v in d.items()}
    for n in names:
        if n in lower:
            return lower[n]
    return None


def read_provenance(path: Path | None) -> Provenance:
    """Read the deck's provenance JSON; a missing file gives an empty record."""
    if path is None:
        return Provenance(source=None)
    try:
        raw = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise AnalysisError(f"cannot read provenance {path}: {exc}") from exc
    if not isinstance(raw, dict):
        raise AnalysisError(f"provenance {path} is not a JSON object")
    params = _pick(raw, _KEYS["params"]) or {}
    if not isinstance(params, dict):
        params = {}
    deck = str(_pick(raw, _KEYS["deck"]) or "")
    aliases = param_aliases(deck)
    params = {aliases.get(k, k): v for k, v in params.items()}
    return Provenance(
        source=str(path), params=dict(params),
        lammps_version=str(_pick(raw, _KEYS["lammps_version"]) or ""),
        git_commit=str(_pick(raw, _KEYS["git_commit"]) or ""),
        command=str(_pick(raw, _KEYS["command"]) or ""),
        deck=deck, raw=raw,
    )


def param_aliases(deck: str) -> dict[str, str]:
    """The knob -> provenance renames of the deck a provenance names: each deck's own (in.plates'
    tmax is not in.compress' tmax), none for a deck without a schema (LIGGGHTS' writes provenance
    names), in.compress' for a provenance that names no deck (what the analysis was first for)."""
    if not deck:
        return PARAM_ALIASES
    schema = schema_for(deck)
    return schema.aliases if schema else {}


def analysis_commit(start: Path | None = None) -> str:
    """Git commit of the checkout the analysis runs from ('' outside git)."""
    try:
        out = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=start or Path(__file__).parent,
                             capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return ""
    return out.stdout.strip() if out.returncode == 0 else ""


def product_provenance(runs: list[tuple[str, Provenance]], extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """Provenance block stored in every figure and table made from `runs`."""
    return {
        "made_by": f"luding-analysis {__version__}",
        "analysis_commit": analysis_commit(),
        "analysis_command": shlex.join([Path(sys.argv[0]).name, *sys.argv[1:]]),
        "runs": [{"name": name, **prov.summary()} for name, prov in runs],
        **(extra or {}),
    }
