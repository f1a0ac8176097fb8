"""A deck's run folders as the driver of its runs (luding_analysis.jobs.runner) reads and writes
them: the wrapper's command line, the thermo line that says how far a run is, the words that say
it finished, its restart files (which resume it, which to keep) and how a run that continues
another one (unloading after the same loading) is seeded from that run's folder.

One adapter per deck.  COMPRESS_RUNS is inputs/in.compress's, run by its wrapper
inputs/run_compress.sh; the wrapper's path is not here, the catalogue that runs the deck gives it
(luding_analysis.jobs.runner.Catalogue.wrapper).
"""

from __future__ import annotations

import json
import re
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Mapping, Sequence

from luding_analysis.io.decks import fmt


@dataclass(frozen=True)
class DeckRuns:
    """What a deck's run folder says and how its wrapper is called.

    thermo: a thermo line of the log, its step, time, nu and p in the groups `columns`; done: the
    words the log ends with when the deck finished (a run seeded from another one has them
    rewritten to `seeded_done`); stages: the numbered restart series restart.<stage>.<step> (the
    newest `keep` of each are kept); final: the restart file at the end of loading (with
    final + '.step' its step) after which the first stage's series is of no use; spacing_knob: the
    deck variable of the steps between restart files, restart_spacing(knobs, ranks) its value
    for a run; stop_knob: the variable that ends loading at a volume fraction (--check);
    continues: the knobs that, at 0, make this run the run it continues (unload, gru: unloading
    goes on from the loading run's final restart), provenance_update(knobs) what the seeded run's
    provenance.json params then say."""

    deck: str
    thermo: re.Pattern
    columns: tuple[int, int, int, int]
    done: str
    seeded_done: str
    restart_spacing: Callable[[Mapping, int], int]
    provenance_update: Callable[[Mapping], dict]
    log: str = "log.lammps"
    stages: tuple[str, ...] = ("load", "unload")
    final: str = "restart.numax"
    keep: int = 2
    spacing_knob: str = "rsteps"
    stop_knob: str = "stopnu"
    continues: tuple[str, ...] = ("unload", "gru")
    dumps: str = "dump.*.lammpstrj"

    # ------------------------------------------------------------ the wrapper's command line

    def command(self, wrapper: Path, out: Path, np: int, knobs: Sequence[str], rsteps: int | None = None,
                extra: Sequence[str] = (), resume: bool = False) -> list[str]:
        """The wrapper's command line: the run folder, its ranks, the knobs (-var NAME VALUE ...),
        the restart spacing, anything else, and --resume to continue from its newest restart file."""
        cmd = ["bash", str(wrapper), str(out)] + (["--np", str(np)] if np > 1 else [])
        cmd += list(knobs)
        if rsteps is not None:
            cmd += ["-var", self.spacing_knob, str(rsteps)]
        cmd += list(extra)
        if resume:
            cmd.append("--resume")
        return cmd

    def stop_at(self, nu: float) -> list[str]:
        """The knobs that end loading at volume fraction nu (a prefix of the same trajectory)."""
        return ["-var", self.stop_knob, fmt(nu)]

    # ------------------------------------------------------------ what the run folder says

    def last_thermo(self, log: Path) -> tuple[int, float, float, float] | None:
        """(step, time, nu, p) of the log's last complete thermo line."""
        try:
            with open(log, "rb") as f:
                f.seek(0, 2)
                f.seek(max(0, f.tell() - 20000))
                tail = f.read().decode(errors="replace").splitlines()
        except OSError:
            return None
        step, time, nu, p = self.columns
        for line in reversed(tail[:-1] if tail and not tail[-1].endswith("\n") else tail):
            m = self.thermo.match(line)
            if m:
                try:
                    return int(m[step]), float(m[time]), float(m[nu]), float(m[p])
                except ValueError:
                    continue
        return None

    def is_done(self, d: Path) -> bool:
        """The deck finished in run folder d (its log says so)."""
        log = d / self.log
        return log.is_file() and self.done in log.read_text(errors="replace")

    def restart_files(self, d: Path) -> list[Path]:
        """The restart files a run in d could resume from."""
        out = [f for stage in self.stages for f in sorted(d.glob(f"restart.{stage}.*"))]
        return out + ([d / self.final] if (d / self.final).is_file() else [])

    def resumable(self, d: Path) -> bool:
        """d holds a run to resume: restart files, and its log does not say done."""
        return bool(self.restart_files(d)) and not self.is_done(d)

    def prune_restarts(self, d: Path) -> None:
        """Keep the newest `keep` restart files of each stage, none of the first stage's once the
        final one is written."""
        for stage in self.stages:
            files = sorted(d.glob(f"restart.{stage}.*"), key=lambda p: int(p.suffix[1:]) if p.suffix[1:].isdigit() else -1)
            for f in files[:-self.keep]:
                f.unlink(missing_ok=True)
        if (d / self.final).is_file():
            for f in d.glob(f"restart.{self.stages[0]}.*"):
                f.unlink(missing_ok=True)

    # ------------------------------------------------------------ a run that continues another

    def continued(self, knobs: Mapping) -> dict | None:
        """The knobs of the run whose trajectory this one continues (its `continues` knobs at 0),
        or None when it continues none."""
        if not knobs[self.continues[0]]:
            return None
        return {**knobs, **{name: 0.0 for name in self.continues}}

    def seed(self, parent: Path, d: Path, knobs: Mapping, parent_name: str) -> bool:
        """Start the run folder d (knobs) from the finished folder `parent` of the run it continues:
        its log, final restart and dumps copied, its provenance told where it came from, the log's
        last words rewritten so that d is not done. False (nothing made) when parent has not
        finished with its final restart file."""
        step = parent / f"{self.final}.step"
        if not (self.is_done(parent) and (parent / self.final).is_file() and step.is_file()):
            return False
        d.mkdir(parents=True)
        for name in (self.log, self.final, step.name):
            if (parent / name).is_file():
                shutil.copy(parent / name, d / name)
        for f in parent.glob(self.dumps):
            shutil.copy(f, d / f.name)
        prov = json.loads((parent / "provenance.json").read_text())
        prov["params"].update(self.provenance_update(knobs))
        prov["seeded_from"] = {"run": parent_name, "restart": self.final,
                               "note": f"loading copied from that run; unloading resumed from its {self.final}"}
        (d / "provenance.json").write_text(json.dumps(prov, indent=2) + "\n")
        # the log ends with the loading run's last words: the continuation goes on from them
        log = (d / self.log).read_text()
        (d / self.log).write_text(log.replace(self.done, self.seeded_done))
        return True


# inputs/in.compress's thermo line: step time nu e p pdk C Ek Ep Ek_Ep Nc Ns grow (13 columns; p may be
# nan or inf; the tension stage's longer lines do not match)
COMPRESS_THERMO = re.compile(r"^\s*(\d+)\s+([-+.\deE]+)\s+([-+.\deE]+)\s+([-+.\deE]+)\s+([-+.\deEnaif]+)(\s+\S+){8}\s*$")

COMPRESS_RUNS = DeckRuns(
    deck="inputs/in.compress",
    thermo=COMPRESS_THERMO,
    columns=(1, 2, 3, 5),
    done="compress: done at nu",
    seeded_done="compress: loading done at nu",
    # about a minute or two of wall time between restart files on one core (N^3 spheres)
    restart_spacing=lambda k, np: max(20000, int(200000 * (12 / k["N"]) ** 3 * np)),
    provenance_update=lambda k: {"unload": k["unload"], "g_r_unload": k["gru"] or k["gr"]},
)
