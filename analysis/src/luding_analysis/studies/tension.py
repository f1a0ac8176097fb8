"""Uniaxial tension of a consolidated packing (stage 4 of inputs/in.compress, -var tension RATE):
the stress-strain curve the deck writes (tension.csv, in the run folder and in results/<run>/),
its peak, the tensile strength sigma_t, and a figure of several curves."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from luding_analysis.io.csvtable import read_csv
from luding_analysis.physics.stats import seed_mean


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


def tension_report(runs: Sequence[tuple[dict, Path]], out: Path) -> list[Path]:
    """out/table.md and the stress-strain curves of the study `tension` (inputs/in.compress with
    -var drive stress -var stargets P_C -var tension RATE): the tensile strength sigma_t against the
    consolidation pressure p_c, per reading, without adhesion, at half the strain rate and with the
    lateral sides fixed. `runs`: each run's knobs and its reduced folder; those without tension.csv
    are left out (none: nothing written)."""
    from luding_analysis.io.provenance import analysis_commit

    rs = [(k, d) for k, d in runs if (d / "tension.csv").is_file()]
    if not rs:
        return []
    out.mkdir(parents=True, exist_ok=True)
    groups: dict[tuple, list[Path]] = {}
    for k, d in rs:
        variant = ("no adhesion (k_c = 0)" if k["kc"] == 0 else "strain rate 0.1" if k["tension"] != 0.2
                   else "lateral sides fixed" if k["tlateral"] == "fixed" else f"coulomb {k['coulomb']}")
        groups.setdefault((variant, float(k["stargets"])), []).append(d)
    lines = ["# Tensile strength after consolidation (study `tension`)", "",
             f"Made by `inputs/reproduce.py --figures` at commit {analysis_commit()} from the runs of "
             "`inputs/reproduce.py tension` (deck `inputs/in.compress -var drive stress -var stargets P_C "
             "-var tension 0.2`): 1728 spheres, μ = 1, μ_r = 0.1, consolidated by the stress servo at p_c, "
             "unloaded to p = 1, pulled along z at the true strain rate 0.2 with the lateral sides at zero stress "
             "(unless said); σ_t = the peak of σ_zz = −p_zz within a strain of 0.1. Mean ± standard error over "
             "the seeds.", "",
             "| variant | p_c | seeds | σ_t | σ_t / p_c | strain at the peak |", "|---|---:|---:|---:|---:|---:|"]
    for (variant, pc), group in sorted(groups.items(), key=lambda g: (g[0][0], g[0][1])):
        curves = [read_tension(d) for d in group]
        strength, sem = seed_mean([c.strength for c in curves])
        lines.append(f"| {variant} | {pc:g} | {len(curves)} | {strength:.3g} ± {sem:.2g} | "
                     f"{strength / pc:.4f} | {np.mean([c.strain_at_peak for c in curves]):.4f} |")
    (out / "table.md").write_text("\n".join(lines) + "\n")
    curves = {f"{v}, p_c = {pc:g}": g for (v, pc), g in sorted(groups.items())}
    return [out / "table.md"] + tension_figure(curves, out, "tension_curves", "Uniaxial tension after "
                                              "consolidation at p_c: σ_zz against strain (study tension).")
