"""Pictures of a packing: a slab through the periodic box, spheres coloured by their contact number.

Rendered with matplotlib (already a dependency, headless with the Agg backend): each sphere whose
centre lies in a slab of thickness `slab` mean diameters is drawn as a disc of its radius, the
far ones first and lighter, so that the pores between touching, coloured spheres stand out.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from luding_analysis.io.dumps import Frame, list_frames, load_frames
from luding_analysis.physics.curves import is_quasistatic
from luding_analysis.physics.paper import EKEP_MAX
from luding_analysis.physics.runs import Run
from luding_analysis.physics.structure import coordination

MAX_CONTACTS = 10   # the colour scale's top: 10 or more contacts


@dataclass
class Snapshot:
    """One dump frame, its contact numbers, and the thermo state nearest to it."""

    frame: Frame
    contacts: np.ndarray
    p: float
    ek_ep: float

    @property
    def stable(self) -> bool:
        return self.p > 0 and bool(is_quasistatic(self.ek_ep))


def snapshots(run: Run) -> list[Snapshot]:
    """Every loading dump of the run (the deck's dump.load_*), in step order, with its thermo state."""
    files = [f for f in run.files.dumps if f.name.startswith("dump.load")] or list(run.files.dumps)
    steps = sorted({s for s, _ in list_frames(files)})
    rows = run.log.concatenated()
    out = []
    for fr in load_frames(files, steps):
        i = int(np.argmin(np.abs(rows["Step"] - fr.step)))
        co = coordination(fr.positions, fr.radii, fr.box)
        out.append(Snapshot(fr, co.per_particle, float(rows["p"][i]), float(rows["Ek_Ep"][i])))
    return out


def choose(shots: Sequence[Snapshot], count: int = 3) -> list[Snapshot]:
    """The loosest stable snapshot, the densest one, and those between them (up to `count` in all)."""
    stable = [s for s in shots if s.stable]
    if len(stable) <= count:
        return stable
    idx = np.unique(np.linspace(0, len(stable) - 1, count).round().astype(int))
    return [stable[i] for i in idx]


def draw(ax: Any, shot: Snapshot, slab: float = 1.0) -> Any:
    """A slab of `slab` mean diameters about the box's mid-plane z = L/2, viewed along z."""
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle
    import matplotlib.pyplot as plt

    fr = shot.frame
    lx, ly, lz = fr.box
    d = fr.mean_diameter
    depth = fr.positions[:, 2] - 0.5 * lz
    depth -= lz * np.round(depth / lz)
    inside = np.flatnonzero(np.abs(depth) <= 0.5 * slab * d)
    order = inside[np.argsort(depth[inside])]     # the far side (negative z) first
    cmap = plt.get_cmap("viridis", MAX_CONTACTS + 1)
    shade = 0.55 + 0.45 * (depth[order] + 0.5 * slab * d) / (slab * d)   # near: full colour
    colours = cmap(np.minimum(shot.contacts[order], MAX_CONTACTS) / MAX_CONTACTS)
    colours[:, :3] = 1 - shade[:, None] * (1 - colours[:, :3])
    discs = [Circle((fr.positions[i, 0], fr.positions[i, 1]), fr.radii[i]) for i in order]
    ax.add_collection(PatchCollection(discs, facecolors=colours, edgecolors="0.2", linewidths=0.3))
    ax.set_xlim(0, lx)
    ax.set_ylim(0, ly)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(f"ν = {fr.volume_fraction:.3f}, p = {shot.p:.3g}\nC = {shot.contacts.mean():.2f}, "
                 f"E_k/E_p = {shot.ek_ep:.2g}", fontsize=8)
    return plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(-0.5, MAX_CONTACTS + 0.5))


def figure(run: Run, out: Path, provenance: dict[str, Any], count: int = 3, slab: float = 1.0,
           stem: str = "packing") -> list[Path]:
    """The loosest stable state, the densest and one between, side by side (PNG, PDF, caption)."""
    from luding_analysis.errors import DumpError
    from luding_analysis.presentation.figures import plt, save

    if not run.files.dumps:
        raise DumpError(f"no dump files in {run.files.root}: the packing pictures need the run's dumps")
    shots = choose(snapshots(run), count)
    if not shots:
        raise DumpError(f"{run.files.root}: no dump of a quasi-static state (E_k/E_p < {EKEP_MAX:g}, p > 0)")
    fig, axes = plt.subplots(1, len(shots), figsize=(3.2 * len(shots) + 0.8, 3.6), squeeze=False)
    for ax, shot in zip(axes[0], shots):
        mappable = draw(ax, shot, slab)
    bar = fig.colorbar(mappable, ax=list(axes[0]), shrink=0.8, ticks=range(0, MAX_CONTACTS + 1, 2))
    bar.set_label(f"contacts per particle ({MAX_CONTACTS}: {MAX_CONTACTS} or more)")
    caption = (f"{run.name}: slabs {slab:g} mean diameters thick through the middle of the periodic box, "
               "viewed along z (far spheres lighter), coloured by each sphere's contact number, at the loosest "
               f"quasi-static dump (E_k/E_p < {EKEP_MAX:g}), the densest and between.")
    return save(fig, out, stem, caption, provenance)
