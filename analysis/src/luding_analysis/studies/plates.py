"""Spheres between plates (inputs/in.plates, fix wall/luding): the rows the deck writes
(plates.csv: phase, time, H, e, the plates' and lateral stresses, K0, C, E_k/E_p), the
consolidated state of a die compaction, the tensile strength of a pull between plates, and
their figures."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from luding_analysis.errors import AnalysisError
from luding_analysis.io.provenance import read_provenance

PHASES = ("load", "hold", "unload", "pull")


@dataclass
class PlatesRun:
    path: Path
    params: dict
    phase: np.ndarray               # one of PHASES per row
    columns: dict[str, np.ndarray]  # time, H, e, sigma_top, sigma_bottom, sigma_xx, sigma_yy, K0, C, Ek_Ep

    def rows(self, phase: str) -> dict[str, np.ndarray]:
        keep = self.phase == phase
        return {k: v[keep] for k, v in self.columns.items()}

    @property
    def consolidated(self) -> dict[str, float]:
        """The state held at the target stress: e, sigma_top, sigma_bottom / sigma_top, K0, C."""
        hold = self.rows("hold")
        if len(hold["e"]) != 1:
            raise AnalysisError(f"{self.path}: plates.csv has {len(hold['e'])} hold rows, expected 1")
        return {"e": float(hold["e"][0]), "sigma_top": float(hold["sigma_top"][0]),
                "bottom_over_top": float(hold["sigma_bottom"][0] / hold["sigma_top"][0]),
                "K0": float(hold["K0"][0]), "C": float(hold["C"][0])}

    @property
    def tensile_strength(self) -> float:
        """sigma_t: the largest tensile stress on the pulled plate (0 when it never pulls)."""
        pull = self.rows("pull")
        if not len(pull["sigma_top"]):
            return float("nan")
        return float(max(0.0, -np.min(pull["sigma_top"])))

    @property
    def strain_at_peak(self) -> float:
        pull = self.rows("pull")
        h_c = self.rows("unload")["H"][-1]
        return float((pull["H"][int(np.argmin(pull["sigma_top"]))] - h_c) / h_c)

    def loading_curve(self) -> tuple[np.ndarray, np.ndarray]:
        """e against the piston's stress on loading, in increasing σ_top: the rows where σ_top
        exceeds every earlier one (the loading front; the stress of a freshly touched packing
        wobbles), for a comparison on a common stress grid."""
        load = self.rows("load")
        s, e = load["sigma_top"], load["e"]
        front = s > np.maximum.accumulate(np.concatenate(([0.0], s[:-1])))
        return s[front], e[front]

    def loading_wall_friction(self, above: float = 0.1) -> float:
        """Mean sigma_bottom / sigma_top while the piston loads, over the rows above `above` of
        the target stress: 1 without side walls, below 1 where the side walls carry load."""
        load = self.rows("load")
        keep = load["sigma_top"] > above * float(self.params.get("ptarget", 0.0))
        return float(np.mean(load["sigma_bottom"][keep] / load["sigma_top"][keep]))


def read_plates(run: Path) -> PlatesRun:
    """A run folder (or its reduced copy) of inputs/in.plates: plates.csv and provenance.json."""
    run = Path(run)
    path = run / "plates.csv"
    try:
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
    except OSError as exc:
        raise AnalysisError(f"cannot read {path}: {exc}") from exc
    if not rows:
        raise AnalysisError(f"{path} has no rows")
    phase = np.array([r["phase"] for r in rows])
    unknown = set(phase) - set(PHASES)
    if unknown:
        raise AnalysisError(f"{path}: unknown phases {sorted(unknown)}")
    columns = {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "phase"}
    prov = run / "provenance.json"
    params = read_provenance(prov).params if prov.is_file() else {}   # through in.plates' names
    return PlatesRun(run, params, phase, columns)


def plates_figure(die: dict[str, Sequence[Path]], tension: dict[str, Sequence[Path]], out: Path,
                  stem: str, caption: str) -> list[Path]:
    """Two panels: e against the piston's stress (loading and unloading; one colour per group of
    die compactions) and the pulled plate's tensile stress against strain (one colour per group)."""
    from luding_analysis.presentation.figures import plt, save
    from luding_analysis.io.provenance import product_provenance

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
    used = []
    for i, (label, group) in enumerate(die.items()):
        for k, path in enumerate(group):
            r = read_plates(path)
            for phase, style in (("load", "-"), ("unload", ":")):
                rows = r.rows(phase)
                keep = rows["sigma_top"] > 0
                left.plot(rows["sigma_top"][keep], rows["e"][keep], style, color=f"C{i}", lw=1,
                          label=label if (k == 0 and phase == "load") else None)
            used.append(Path(path))
    left.set_xscale("log")
    left.set_xlabel("piston stress σ_top (paper units)")
    left.set_ylabel("void ratio e")
    left.legend(fontsize=7)
    left.set_title("die compaction (unloading dotted)", fontsize=9)
    for i, (label, group) in enumerate(tension.items()):
        for k, path in enumerate(group):
            r = read_plates(path)
            pull = r.rows("pull")
            h_c = r.rows("unload")["H"][-1]
            right.plot((pull["H"] - h_c) / h_c, -pull["sigma_top"], color=f"C{i}", lw=1,
                       label=label if k == 0 else None)
            used.append(Path(path))
    right.axhline(0, color="0.5", lw=0.5)
    right.set_xlabel("strain (H − H_c)/H_c")
    right.set_ylabel("tensile stress on the pulled plate")
    right.legend(fontsize=7)
    right.set_title("tension between plates", fontsize=9)
    prov = product_provenance([(p.name, read_provenance(p / "provenance.json")) for p in used])
    return save(fig, out, stem, caption, prov, pdf=False)
