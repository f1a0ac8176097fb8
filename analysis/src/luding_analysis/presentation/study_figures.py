"""Figures of a study made of reduced runs (results/<run>/): the caller (inputs/reproduce.py, which
knows the studies) says which runs go into which panel; this module reads them, draws them in
one look and saves them with provenance and a caption (figures.save)."""

from __future__ import annotations

import json
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from luding_analysis.physics import bauer as B
from luding_analysis.physics.curves import loading_states, run_states
from luding_analysis.presentation.figures import plt, save
from luding_analysis.io.provenance import product_provenance, read_provenance


@dataclass
class Series:
    """The runs drawn in one colour with one legend entry (the first run carries the label)."""

    label: str
    runs: list[Path]
    color: str = "C0"
    fits: bool = False         # also the run's two-branch Bauer fits where it determines them


@dataclass
class Panel:
    title: str
    series: list[Series] = field(default_factory=list)
    paper: bool = False        # the paper's two branches
    kind: str = "points"       # points: e(p) of every run; mean: mean e(p) +- std per series; pdk: p d/k (nu)


def _ep(result: Path) -> tuple[np.ndarray, np.ndarray]:
    c = loading_states(result)
    keep = c["p"] >= 1   # as the paper's axes
    return c["p"][keep], c["e"][keep]


def _mean(runs: Sequence[Path], grid: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    curves = []
    for r in runs:
        p, e = _ep(r)
        if len(p) > 1:
            curves.append(np.interp(np.log(grid), np.log(p), e, left=np.nan, right=np.nan))
    c = np.array(curves)
    with warnings.catch_warnings():   # pressures no run of the group reached stay NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmean(c, axis=0), (np.nanstd(c, axis=0, ddof=1) if len(c) > 1 else 0 * grid), len(c)


def _fit_lines(ax, result: Path, color: str) -> None:
    fj = result / "fit" / "fit.json"
    if not fj.is_file():
        return
    tw = json.loads(fj.read_text())["two_windows"]
    for b in (x for x in ("low", "high") if tw[x].get("determined", True)):
        par, (lo, hi) = tw[b]["params"], tw[b]["window"]
        q = np.geomspace(lo, hi, 50)
        ax.plot(q, B.bauer(q, par["e0"], par["hs"], par["ns"]), "-", color=color, lw=1.5)


def _draw(ax, panel: Panel) -> None:
    if panel.kind == "pdk":
        for s in panel.series:
            for r in s.runs:
                c = run_states(r)   # every line, quasi-static or not, as the paper's Fig. 1
                for phase, ls, what in ((1, "-", ""), (-1, "--", " (unloading)")):
                    m = c["phase"] == phase
                    ax.plot(c["nu"][m], c["pdk"][m], ls, color=s.color, label=s.label + what if m.any() else None)
        ax.set_xlabel("ν")
        ax.set_xlim(0.3, 0.76)
        ax.set_ylabel("p d / k")
    else:
        grid = np.geomspace(20, 2000, 60)
        for s in panel.series:
            if panel.kind == "mean":
                m, sd, n = _mean(s.runs, grid)
                ax.plot(grid, m, "-", color=s.color, label=f"{s.label} ({n} seeds)")
                ax.fill_between(grid, m - sd, m + sd, color=s.color, alpha=0.2)
                continue
            for j, r in enumerate(s.runs):
                p, e = _ep(r)
                ax.plot(p, e, ".", ms=2, color=s.color, label=s.label if j == 0 else None)
                if s.fits:
                    _fit_lines(ax, r, s.color)
        if panel.paper:
            pp = np.geomspace(1, 2500, 200)
            for k, ls in ((0, "--"), (1, ":")):
                ax.plot(pp, B.bauer(pp, *B.paper_branch(k)), ls, color="k", lw=1,
                        label=f"paper {'low' if k == 0 else 'high'} branch (g_r = 0.02)")
        ax.set_xscale("log")
        ax.set_xlabel("p [paper units]")
        ax.set_ylabel("e (mean over seeds, band: ±1 std)" if panel.kind == "mean" else "e")
    ax.set_title(panel.title, fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=6.5, frameon=False, markerscale=4)
    ax.grid(alpha=0.3, which="both")


def study_figure(panels: Sequence[Panel], out: Path, stem: str, caption: str,
                 size: tuple[float, float] = (5.5, 4.5)) -> list[Path]:
    """One figure of side-by-side panels, saved as stem.png and stem.caption.md (provenance of
    every run drawn) in out."""
    runs = sorted({r for p in panels for s in p.series for r in s.runs})
    fig, axes = plt.subplots(1, len(panels), figsize=(size[0] * len(panels), size[1]), squeeze=False)
    for ax, panel in zip(axes[0], panels):
        _draw(ax, panel)
    fig.tight_layout()
    prov = product_provenance([(r.name, read_provenance(r / "provenance.json")) for r in runs])
    return save(fig, out, stem, caption, prov, pdf=False)
