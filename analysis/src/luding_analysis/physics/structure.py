"""Structure of a packing: pair correlation g(r), contacts, coordination numbers, rattlers, and the
local bond-orientational order (Steinhardt q6, the crystal-like fraction)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np
from MDAnalysis.lib.distances import self_capped_distance

from luding_analysis.errors import DumpError


@dataclass
class PairCorrelation:
    """g(r) on bins of r/d (d the mean diameter used as unit)."""

    r: np.ndarray        # bin centres, in units of d
    edges: np.ndarray    # bin edges, in units of d
    g: np.ndarray
    counts: np.ndarray   # pairs per bin
    unit: float          # d, in length units
    n: int

    def coordination_integral(self, r_max: float, density: float) -> float:
        """Mean number of neighbours closer than r_max (in units of d), density in particles per d^3."""
        shell = 4.0 / 3.0 * np.pi * (self.edges[1:] ** 3 - self.edges[:-1] ** 3)
        keep = self.edges[1:] <= r_max + 1e-12
        return float(np.sum((self.g * shell * density)[keep]))


def _check_box(box: np.ndarray, r_max: float) -> None:
    if r_max > 0.5 * float(np.min(box)) * (1 + 1e-12):
        raise ValueError(f"r_max = {r_max:g} exceeds half the box ({0.5 * float(np.min(box)):g}): "
                         "minimum-image distances would be wrong")


def pair_correlation(positions: np.ndarray, box: np.ndarray, unit: float, r_max: float = 5.0,
                     n_bins: int = 200, r_min: float = 0.0) -> PairCorrelation:
    """Periodic g(r) of identical particles, r in units of `unit` (the mean diameter).

    Normalised by the ideal-gas pair count N(N-1)/2 * shell/V, so an ideal gas gives
    exactly 1 in expectation for any N (r_max must stay below half the box).
    """
    positions = np.asarray(positions, dtype=float)
    box = np.asarray(box, dtype=float)
    _check_box(box, r_max * unit)
    n = len(positions)
    dims = np.concatenate([box, [90.0, 90.0, 90.0]]).astype(np.float32)
    # MDAnalysis checks the cutoff against a float32 box: stay a hair below half of it
    cutoff = min(r_max * unit, 0.5 * float(np.min(box)) * (1 - 1e-6))
    _, dist = self_capped_distance(positions.astype(np.float32), max_cutoff=cutoff, box=dims)
    edges = np.linspace(r_min, r_max, n_bins + 1)
    counts, _ = np.histogram(np.asarray(dist, dtype=float) / unit, bins=edges)
    shell = 4.0 / 3.0 * np.pi * (edges[1:] ** 3 - edges[:-1] ** 3) * unit ** 3
    ideal = 0.5 * n * (n - 1) * shell / float(np.prod(box))
    return PairCorrelation(0.5 * (edges[1:] + edges[:-1]), edges, counts / ideal, counts, unit, n)


@dataclass
class BondOrder:
    """Steinhardt's q6 of each particle over its 12 nearest neighbours and the crystal-like ones."""

    q6: np.ndarray              # per particle
    crystal_like: np.ndarray    # per particle: at least `solid_bonds` neighbours with d6 > `threshold`

    @property
    def mean_q6(self) -> float:
        return float(np.mean(self.q6))

    @property
    def crystal_fraction(self) -> float:
        return float(np.mean(self.crystal_like))


def bond_order(positions: np.ndarray, box: np.ndarray, neighbours: int = 12, threshold: float = 0.7,
               solid_bonds: int = 7) -> BondOrder:
    """q6 and the crystal-like particles of a periodic packing (freud.order.Steinhardt and SolidLiquid).

    Neighbours are the 12 nearest (a perfect fcc or hcp crystal gives q6 = 0.575 and 0.485, an ideal
    gas 0.29; the project's μ = 0.01 packings at ν = 0.75 about 0.39 with no crystal-like particle); a bond is crystal-like when the normalised
    q6m(i).q6m(j)* exceeds `threshold`, a particle when at least `solid_bonds` of its bonds are
    (ten Wolde, Ruiz-Montero and Frenkel's criterion, 0.7 and 7 of 12)."""
    import freud

    box = np.asarray(box, dtype=float)
    fbox = freud.box.Box(*box)
    # freud's box is centred on the origin
    centred = (np.asarray(positions, dtype=float) % box) - 0.5 * box
    query = {"num_neighbors": neighbours}
    q6 = freud.order.Steinhardt(6)
    q6.compute((fbox, centred), neighbors=query)
    solid = freud.order.SolidLiquid(6, threshold, solid_bonds, normalize_q=True)
    solid.compute((fbox, centred), neighbors=query)
    return BondOrder(np.array(q6.particle_order, dtype=float), np.asarray(solid.num_connections) >= solid_bonds)


def contacts(positions: np.ndarray, radii: np.ndarray, box: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Overlapping pairs (i < j) and their overlaps a_i + a_j - |r_ij| > 0, periodic.

    MDAnalysis finds candidate pairs (in float32) with a slightly generous cutoff;
    the overlap itself is recomputed in float64, as fresh contacts overlap by
    far less than float32 resolves at the box scale.
    """
    positions = np.asarray(positions, dtype=float)
    radii = np.asarray(radii, dtype=float)
    box = np.asarray(box, dtype=float)
    cutoff = 2.0 * float(radii.max()) + 1e-5 * float(box.max())
    _check_box(box, cutoff)
    dims = np.concatenate([box, [90.0, 90.0, 90.0]]).astype(np.float32)
    pairs, _ = self_capped_distance(positions.astype(np.float32), max_cutoff=cutoff, box=dims)
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    d = positions[pairs[:, 1]] - positions[pairs[:, 0]]
    d -= box * np.round(d / box)
    overlap = radii[pairs[:, 0]] + radii[pairs[:, 1]] - np.sqrt(np.sum(d * d, axis=1))
    keep = overlap > 0
    pairs = np.sort(pairs[keep], axis=1)
    return pairs, overlap[keep]


@dataclass
class Coordination:
    """Contacts per particle and what follows from them."""

    per_particle: np.ndarray
    n_contacts: int
    rattler_threshold: int

    @property
    def n(self) -> int:
        return len(self.per_particle)

    @property
    def mean(self) -> float:
        """C = 2 N_contacts / N (as the deck's thermo column C)."""
        return 2.0 * self.n_contacts / self.n

    @property
    def rattler_fraction(self) -> float:
        return float(np.mean(self.per_particle < self.rattler_threshold))

    @property
    def mean_without_rattlers(self) -> float:
        keep = self.per_particle >= self.rattler_threshold
        return float(np.mean(self.per_particle[keep])) if keep.any() else float("nan")

    def distribution(self) -> tuple[np.ndarray, np.ndarray]:
        """(contact number z, fraction of particles with z contacts)."""
        counts = np.bincount(self.per_particle)
        return np.arange(len(counts)), counts / self.n


def coordination(positions: np.ndarray, radii: np.ndarray, box: np.ndarray,
                 rattler_threshold: int = 2) -> Coordination:
    """Coordination numbers from overlapping pairs; rattlers have fewer than `rattler_threshold` contacts."""
    pairs, _ = contacts(positions, radii, box)
    per = np.bincount(pairs.ravel(), minlength=len(positions))
    return Coordination(per, len(pairs), rattler_threshold)


def pick_steps(available: list[int], wanted: Sequence[int] | None, count: int) -> list[int]:
    """The dump steps to analyse: those asked for (all must exist), else `count` spread over all."""
    if wanted:
        missing = sorted(set(wanted) - set(available))
        if missing:
            raise DumpError(f"no dump frame at step(s) {', '.join(map(str, missing))} "
                            f"(frames at {', '.join(map(str, available[:12]))}{' ...' if len(available) > 12 else ''})")
        return sorted(wanted)
    if len(available) <= count:
        return available
    idx = np.unique(np.linspace(0, len(available) - 1, count).round().astype(int))
    return [available[i] for i in idx]


@dataclass
class StructureAnalysis:
    """g(r), coordination and rattlers at chosen dumps of one run, in the shape of MDAnalysis'
    analysis classes: prepare (pick the frames), one call per frame, conclude (compare the frames).
    After run(): rows (one dict per frame), grs ((label, g(r)) per frame), coords ((step, C))."""

    run_: Any                       # a runs.Run (its dumps and log)
    steps: Sequence[int] | None = None
    count: int = 6
    r_max: float = 5.0
    bins: int = 200
    rattler: int = 2
    rows: list[dict[str, Any]] = field(default_factory=list)
    grs: list[tuple[str, PairCorrelation]] = field(default_factory=list)
    coords: list[tuple[int, Coordination]] = field(default_factory=list)

    def run(self) -> "StructureAnalysis":
        frames = self._prepare()
        for fr in frames:
            self._single_frame(fr)
        self._conclude()
        return self

    def _prepare(self) -> list[Any]:
        from luding_analysis.io.dumps import list_frames, load_frames

        files = self.run_.files
        if not files.dumps:
            raise DumpError(f"no dump files in {files.root} (looked for dump.*.lammpstrj, *.lammpstrj, dump.*; "
                            "use --dumps GLOB)")
        available = sorted({s for s, _ in list_frames(files.dumps)})
        self._log = self.run_.log.concatenated()
        return load_frames(files.dumps, pick_steps(available, self.steps, self.count))

    def _single_frame(self, fr: Any) -> None:
        row: dict[str, Any] = {"step": fr.step, "file": fr.source.name, "N": fr.n}
        log = self._log
        if "Step" in log and len(log["Step"]):
            i = int(np.argmin(np.abs(log["Step"] - fr.step)))
            row["log_step"] = int(log["Step"][i])
            for name in ("p", "nu", "C"):
                if name in log:
                    row[f"log_{name}"] = float(log[name][i])
        if fr.radii is None:
            raise DumpError(f"{fr.source}: no radius column (dump custom ... radius) for contacts and g(r) units")
        row["nu"] = fr.volume_fraction
        pc = pair_correlation(fr.positions, fr.box, fr.mean_diameter,
                              r_max=min(self.r_max, 0.5 * fr.box.min() / fr.mean_diameter), n_bins=self.bins)
        co = coordination(fr.positions, fr.radii, fr.box, self.rattler)
        i_peak = int(np.argmax(pc.g))
        order = bond_order(fr.positions, fr.box)
        row.update({"C": co.mean, "C_no_rattlers": co.mean_without_rattlers, "rattler_fraction": co.rattler_fraction,
                    "g_peak_r": float(pc.r[i_peak]), "g_peak": float(pc.g[i_peak]), "q6": order.mean_q6,
                    "crystal_fraction": order.crystal_fraction})
        self.rows.append(row)
        p_label = f"p = {row['log_p']:.3g}" if "log_p" in row else f"step {fr.step}"
        self.grs.append((f"{p_label} (step {fr.step}, nu = {row['nu']:.3f})", pc))
        self.coords.append((fr.step, co))

    def _conclude(self) -> None:
        # how much the structure still changes: rms difference of g(r) to the last frame
        last = self.grs[-1][1].g
        for row, (_, pc) in zip(self.rows, self.grs):
            row["g_rms_diff_to_last"] = float(np.sqrt(np.mean((pc.g - last) ** 2)))
