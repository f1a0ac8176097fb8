"""Figures (PNG and PDF) with provenance in their metadata and a caption file beside each."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Sequence

import matplotlib

matplotlib.use("Agg")  # files only; never a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from luding_analysis.physics import bauer as B  # noqa: E402
from luding_analysis.physics.curves import LOADING, UNLOADING, ep_curve, phases  # noqa: E402
from luding_analysis.physics.paper import EKEP_MAX  # noqa: E402
from luding_analysis.physics.runs import Run, RunFits  # noqa: E402
from luding_analysis.physics.structure import PairCorrelation  # noqa: E402


def save(fig: plt.Figure, out: Path, stem: str, caption: str, provenance: dict[str, Any],
         pdf: bool = True) -> list[Path]:
    """Write stem.png, stem.pdf (unless pdf=False) and stem.caption.md; provenance goes into the
    files' metadata."""
    out.mkdir(parents=True, exist_ok=True)
    prov = json.dumps(provenance, sort_keys=True)
    png, cap = out / f"{stem}.png", out / f"{stem}.caption.md"
    pdf_path = out / f"{stem}.pdf" if pdf else None
    fig.savefig(png, dpi=150, bbox_inches="tight",
                metadata={"Title": stem, "Description": caption, "Software": provenance.get("made_by", ""),
                          "Provenance": prov})
    # PDF info keys are fixed: the caption goes in Subject, provenance JSON in Keywords
    if pdf_path:
        fig.savefig(pdf_path, bbox_inches="tight",
                    metadata={"Title": stem, "Subject": caption, "Keywords": prov,
                              "Creator": provenance.get("made_by", "")})
    plt.close(fig)
    lines = [f"# {stem}", "", caption, "", "## Provenance", ""]
    for r in provenance.get("runs", []):
        lines.append(f"- {r['name']}: deck {r.get('deck') or '?'}, params {json.dumps(r.get('params', {}))}, "
                     f"run commit {r.get('git_commit') or '?'}, LAMMPS {r.get('lammps_version') or '?'}, "
                     f"command `{r.get('command') or '?'}`")
    lines.append(f"- made by {provenance.get('made_by')} at commit {provenance.get('analysis_commit') or '?'}: "
                 f"`{provenance.get('analysis_command') or '?'}`")
    extra = {k: v for k, v in provenance.items() if k not in ("runs", "made_by", "analysis_commit", "analysis_command")}
    if extra:
        lines.append(f"- settings: {json.dumps(extra, sort_keys=True)}")
    cap.write_text("\n".join(lines) + "\n")
    return [png] + ([pdf_path] if pdf_path else []) + [cap]


def _colors(n: int) -> list[Any]:
    cmap = plt.get_cmap("viridis" if n > 10 else "tab10")
    return [cmap(i / max(n - 1, 1)) if n > 10 else cmap(i) for i in range(n)]


def pressure_density(runs: Sequence[Run], out: Path, provenance: dict[str, Any]) -> list[Path]:
    """Fig. 1 of the paper: p d/k against nu, loading solid, unloading dashed, one colour per run."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for run, color in zip(runs, _colors(len(runs))):
        run.log.require(["nu", "pdk"], "the p d/k against nu figure")
        rows = phases(run.log)
        for ph, style, tag in ((LOADING, "-", "loading"), (UNLOADING, "--", "unloading")):
            sel = rows["phase"] == ph
            if sel.any():
                ax.plot(rows["nu"][sel], rows["pdk"][sel], style, color=color, lw=1.2,
                        label=f"{run.label} ({tag})")
    ax.set_xlabel(r"volume fraction $\nu$")
    ax.set_ylabel(r"dimensionless pressure $p\,d/k$")
    ax.legend(fontsize=7, frameon=False)
    ax.grid(alpha=0.3)
    caption = ("Dimensionless pressure p d/k (d = 2a the current diameter, k the contact stiffness) against "
               "volume fraction nu while particles grow (solid) and shrink back (dashed). Every thermo line "
               "is shown (no quasi-static filter).")
    return save(fig, out, "fig1_pdk_nu", caption, provenance)


def pore_number_sweep(runs: Sequence[Run], out: Path, provenance: dict[str, Any], quasistatic: bool = True,
                      ekep_max: float = EKEP_MAX) -> list[Path]:
    """Fig. 2 of the paper: e against p (log p) for a set of runs, loading branch."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    removed = []
    for run, color in zip(runs, _colors(len(runs))):
        c = ep_curve(run.log, "loading", quasistatic, ekep_max)
        removed.append(f"{run.name}: {c.n_removed_qs}")
        ax.plot(c.p, c.e, ".", ms=2.5, color=color, label=run.label)
    ax.set_xscale("log")
    ax.set_xlabel("pressure p [paper units: mg/(cm µs²) = 1e8 Pa]")
    ax.set_ylabel("pore number e = 1/nu - 1")
    ax.legend(fontsize=7, frameon=False, markerscale=3)
    ax.grid(alpha=0.3, which="both")
    qs = f"only states with E_k/E_p < {ekep_max:g} (lines removed: {', '.join(removed)})" if quasistatic \
        else "all states (no quasi-static filter)"
    caption = f"Pore number e against pressure p on the loading branch, {qs}; one colour per run."
    return save(fig, out, "fig2_e_p_sweep", caption, provenance)


def _legend(tag: str, x: B.Fit) -> str:
    (e0, de0), (hs, dhs), (ns, dns) = (x.param(n) for n in ("e0", "hs", "ns"))
    return (f"{tag} [{x.window[0]:.4g}, {x.window[1]:.4g}]: $e_0$={e0:.3f}±{de0:.2g}, "
            f"$h_s$={hs:.4g}±{dhs:.2g}, $n_s$={ns:.3f}±{dns:.2g}")


def bauer_branches(f: RunFits, out: Path, provenance: dict[str, Any], paper: bool = True,
                   stem: str = "fig3_bauer") -> list[Path]:
    """Fig. 3 of the paper: e(p) with the two Bauer branches, their parameters in the legend."""
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    c = f.curve
    ax.plot(c.p, c.e, ".", ms=2.5, color="0.55", label=f"{f.run.label} (E_k/E_p filter removed {c.n_removed_qs})")
    two = f.windows
    pp = np.geomspace(max(c.p.min(), 1e-3), c.p.max(), 300)
    for x, color, tag in ((two.low, "C0", "low"), (two.high, "C3", "high")) if two else ():
        if x.undetermined():   # drawn only where the run determines it
            continue
        inside = (pp >= x.window[0]) & (pp <= x.window[1])
        ax.plot(pp, x.predict(pp), ":", color=color, lw=0.8)
        ax.plot(pp[inside], x.predict(pp[inside]), "-", color=color, lw=2, label=_legend(tag, x))
    if f.search is not None:
        err = f.search.crossover_err
        label = f"searched crossover p = {f.search.crossover:.3g}" + (f" ({err[0]:.3g}–{err[1]:.3g})" if err else "")
        ax.axvline(f.search.crossover, color="k", lw=0.8, ls="--", label=label)
    if paper:
        for i, ls in ((0, (0, (5, 3))), (1, (0, (1, 2)))):
            args = B.paper_branch(i)
            ax.plot(pp, B.bauer(pp, *args), color="0.2", lw=0.8, ls=ls,
                    label=f"paper {'low' if i == 0 else 'high'}: " + ", ".join(f"{a:g}" for a in args))
    ax.set_xscale("log")
    ax.set_xlabel("pressure p [paper units = 1e8 Pa]")
    ax.set_ylabel("pore number e")
    ax.legend(fontsize=6.5, frameon=False, markerscale=3)
    ax.grid(alpha=0.3, which="both")
    caption = ("Pore number against pressure (loading, quasi-static states) with Bauer fits "
               "e = e0 exp(-(p/h_s)^n_s) over two fixed windows (thick inside the window, dotted outside); "
               "errors from a block bootstrap; a branch the run does not determine is not drawn. Thin grey lines: the paper's two branches for comparison.")
    return save(fig, out, stem, caption, provenance)


def pair_correlations(curves: Sequence[tuple[str, PairCorrelation]], out: Path, provenance: dict[str, Any],
                      stem: str = "fig4_gr") -> list[Path]:
    """g(r) at several pressures, offset vertically so that changes in short-range order show."""
    fig, ax = plt.subplots(figsize=(6, 4.8))
    offset = 0.0
    for (label, pc), color in zip(curves, _colors(len(curves))):
        ax.plot(pc.r, pc.g + offset, color=color, lw=1, label=label)
        offset += 1.0
    ax.axhline(1.0, color="0.7", lw=0.6)
    ax.set_xlabel("r / mean diameter")
    ax.set_ylabel("g(r) (curves shifted by 1 each)")
    ax.legend(fontsize=7, frameon=False)
    caption = ("Pair correlation g(r) (periodic, r in units of the mean diameter) at dumps of increasing "
               "pressure; each curve shifted up by 1 from the previous one.")
    return save(fig, out, stem, caption, provenance)
