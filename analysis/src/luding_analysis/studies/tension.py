"""Uniaxial tension of a consolidated packing (stage 4 of inputs/in.compress, -var tension RATE):
the stress-strain curve the deck writes (tension.csv, in the run folder and in results/<run>/),
its peak, the tensile strength sigma_t, and a figure of several curves."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from luding_analysis.io.csvtable import read_csv


@dataclass
class TensionCurve:
    strain: np.ndarray      # ln(L_z / L_z0)
    szz: np.ndarray         # sigma_zz = -p_zz (tension positive), paper units
    lateral: np.ndarray     # (sigma_xx + sigma_yy) / 2

    @property
    def strength(self) -> float:
        """sigma_t: the largest sigma_zz reached (0 when the packing never carries tension)."""
        return float(max(0.0, np.max(self.szz))) if len(self.szz) else float("nan")

    @property
    def strain_at_peak(self) -> float:
        return float(self.strain[int(np.argmax(self.szz))]) if len(self.szz) else float("nan")


def read_tension(run: Path) -> TensionCurve:
    """The tension curve of a run folder or reduced run (its tension.csv)."""
    c = read_csv(Path(run) / "tension.csv")
    return TensionCurve(c["strain"], c["szz"], 0.5 * (c["sxx"] + c["syy"]))


def tension_figure(groups: dict[str, Sequence[Path]], out: Path, stem: str, caption: str) -> list[Path]:
    """sigma_zz against strain, one colour per group, saved with provenance (figures.save)."""
    from luding_analysis.presentation.figures import plt, save
    from luding_analysis.io.provenance import product_provenance, read_provenance

    fig, ax = plt.subplots(figsize=(6, 4.5))
    runs = []
    for i, (label, group) in enumerate(groups.items()):
        for k, run in enumerate(group):
            c = read_tension(run)
            ax.plot(c.strain, c.szz, color=f"C{i}", lw=1, label=label if k == 0 else None)
            runs.append(Path(run))
    ax.axhline(0, color="0.5", lw=0.5)
    ax.set_xlabel("strain ln(L_z/L_z0)")
    ax.set_ylabel("σ_zz (tension positive, paper units)")
    ax.legend(fontsize=7)
    prov = product_provenance([(r.name, read_provenance(r / "provenance.json")) for r in runs])
    return save(fig, out, stem, caption, prov, pdf=False)
