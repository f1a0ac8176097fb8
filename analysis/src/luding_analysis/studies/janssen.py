"""Janssen's law in the silo (inputs/hopper/in.hopper -var fields 1): the vertical and radial
stress against depth from coarse-grained section fields, filled and discharging, the saturation
length fitted, and its consistency with the load and the friction the side wall takes.

Janssen: a slice of a cylinder of radius R carries d sigma_zz / dh = rho_b g - 2 mu_w K sigma_zz / R,
with h the depth below the free surface, sigma_zz the mean over the cross-section, K the wall's
normal stress over it and mu_w the friction the wall mobilises (its shear over its normal stress),
so sigma_zz = rho_b g lambda (1 - exp(-h / lambda)) with lambda = R / (2 mu_w K) = D / (4 mu_w K).
Fitted and compared is kappa = 1 / lambda: near 0 where the wall carries little (hydrostatic,
kappa -> 0, is then its limit, not a divergence), and negative where the wall pushes the grains
down (mu_w < 0: the stress grows faster than hydrostatic).

Measured here (g = 1, the deck's units): sigma_zz and sigma_rr as means over the whole section
(physics.axisymmetric.section_fields: pi R^2 sigma_zz is the force the slice transmits; the wall's
forces act on it from outside), kappa fitted to sigma_zz;
from the side wall's own forces (fix wall/luding's vector): mu_w = its load along the axis over its
normal load N, and K_wall = N / (2 pi R integral of sigma_zz dh), the K that the wall's total normal
load implies; kappa predicted = 2 mu_w K_wall / R; K_section = sigma_rr / sigma_zz in the section.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import curve_fit

from luding_analysis.errors import AnalysisError
from luding_analysis.io.dumps import read_tables
from luding_analysis.io.logs import check_lines
from luding_analysis.physics.axisymmetric import section_fields
from luding_analysis.physics.coarse_grain import Fields, Kernel, state_of_frame, time_average

WIDTH = 1.0            # the Gaussian's width: one mean diameter
CELL = 0.5             # layer spacing
SURFACE_DENSITY = 0.5  # the free surface: where the section's density falls to this share of the bulk's
END_LAYERS = 3.0       # the fit leaves out this many diameters below the surface and above the floor
PAIR, FORCE = ("c_pairs[1]", "c_pairs[2]"), ("c_forces[1]", "c_forces[2]", "c_forces[3]")


@dataclass(frozen=True)
class WallLoads:
    """The side wall's force along the axis and its normal load, the floor's force along the axis
    (on the walls: negative when they carry weight), and the grains' weight above the floor."""

    side_z: float
    side_normal: float
    floor_z: float
    weight: float


@dataclass(frozen=True)
class Profile:
    """A silo's layers (heights): the section's density, sigma_zz and sigma_rr; its radius and
    floor, its walls' loads and how many frames were averaged."""

    heights: list[float]
    density: list[float]
    sigma_zz: list[float]
    sigma_rr: list[float]
    radius: float
    floor: float
    loads: WallLoads
    frames: int

    @classmethod
    def from_dict(cls, data: dict) -> "Profile":
        return cls(**{**data, "loads": WallLoads(**data["loads"])})

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class Janssen:
    """One silo's fit: the fill height H, the bulk density, kappa = 1 / lambda fitted (and its
    error), K in the section and from the wall's load, the mobilised wall friction, kappa predicted
    from them, the
    side wall's share of the weight, what the walls carry over the weight (1 at rest), and sigma_zz
    at the fit's deepest layer over the hydrostatic rho_b g h there."""

    fill_height: float
    bulk_density: float
    kappa: float
    kappa_error: float
    depth_offset: float       # h0 of the fit: where the fitted sigma_zz is 0 (the raining grains press the surface)
    K_section: float
    K_wall: float
    mu_w: float
    kappa_predicted: float
    wall_share: float
    weight_balance: float
    deep_over_hydrostatic: float


def wall_loads(log: Path) -> WallLoads:
    checks = check_lines(log)
    for name in ("side_wall_force", "floor_force", "weight"):
        if name not in checks:
            raise AnalysisError(f"{log}: no CHECK {name} line: was the silo run with -var fields 1?")
    if len(checks["side_wall_force"]) < 4:
        raise AnalysisError(f"{log}: CHECK side_wall_force has no normal load (a deck before fix wall/luding's 5th value)")
    side = checks["side_wall_force"]
    return WallLoads(side[2], side[3], checks["floor_force"][2], checks["weight"][0])


def section_state(folder: Path, stage: str, radius: float, floor: float) -> tuple[Fields, int]:
    """The time-averaged section fields (r < radius) of the dumps atoms.<stage>.dump and
    contacts.<stage>.dump in folder (every frame of each, matched by step) at layers CELL apart from
    the floor to a diameter above the highest grain, and the number of frames."""
    atoms, contacts = read_tables(folder / f"atoms.{stage}.dump"), read_tables(folder / f"contacts.{stage}.dump")
    if len(atoms) != len(contacts):
        raise AnalysisError(f"{folder}: {len(atoms)} frames of atoms but {len(contacts)} of contacts")
    top = float(atoms[0].column("z").max()) + 1.0
    heights = floor + CELL * (np.arange(int(np.ceil((top - floor) / CELL))) + 0.5)
    kernel = Kernel("gaussian", WIDTH)
    fields = [section_fields(heights, radius, (0.0, 0.0), a.box, a.periodic, kernel, *state_of_frame(a, c, PAIR, FORCE))
              for a, c in zip(atoms, contacts)]
    return time_average(fields), len(fields)


def section_profile(fields: Fields, radius: float, floor: float, loads: WallLoads, frames: int) -> Profile:
    stress = fields.stress
    return Profile([float(h) for h in fields.grid.points[:, 0]], [float(v) for v in fields.density],
                   [float(v) for v in stress[:, 2, 2]], [float(v) for v in stress[:, 0, 0]], radius, floor, loads, frames)


def measure(folder: Path, stage: str, log: Path, radius: float, floor: float) -> Profile:
    """The profile of a silo run with -var fields 1 (its dumps in folder, its log)."""
    fields, frames = section_state(folder, stage, radius, floor)
    return section_profile(fields, radius, floor, wall_loads(log), frames)


def janssen_law(h: np.ndarray, kappa: float, h0: float, rho_g: float) -> np.ndarray:
    """rho g (1 - exp(-kappa (h - h0))) / kappa: Janssen's sigma_zz, hydrostatic at kappa = 0."""
    x = np.asarray(h, dtype=float) - h0
    if abs(kappa) < 1e-12:
        return rho_g * x
    return rho_g * -np.expm1(-kappa * x) / kappa


def depth_of(profile: Profile) -> tuple[np.ndarray, float, float]:
    """Depth below the free surface per layer, the surface's height and the bulk density."""
    heights, density = np.array(profile.heights), np.array(profile.density)
    bulk = float(np.median(density[density > 0.5 * density.max()]))
    surface = float(heights[np.nonzero(density >= SURFACE_DENSITY * bulk)[0].max()])
    return surface - heights, surface, bulk


def fit(profile: Profile) -> Janssen:
    """Janssen's law fitted to a profile and its consistency with the side wall's loads."""
    heights, szz, srr = (np.array(v) for v in (profile.heights, profile.sigma_zz, profile.sigma_rr))
    depth, surface, _ = depth_of(profile)
    band = (depth > END_LAYERS) & (heights - profile.floor > END_LAYERS)
    if band.sum() < 5:
        raise AnalysisError(f"janssen: the fill ({surface - profile.floor:.1f} d) is too shallow to fit")
    rho_b = float(np.mean(np.array(profile.density)[band]))
    (kappa, h0), cov = curve_fit(lambda h, kappa, h0: janssen_law(h, kappa, h0, rho_b), depth[band], szz[band],
                                 p0=(1.0 / (surface - profile.floor), 0.0))
    filled = (depth >= 0) & (heights >= profile.floor)
    dz = float(heights[1] - heights[0])
    loads, radius = profile.loads, profile.radius
    K_wall = loads.side_normal / (2 * np.pi * radius * float(szz[filled].sum()) * dz)
    mu_w = -loads.side_z / loads.side_normal
    deepest = int(np.nonzero(band)[0].min())
    return Janssen(surface - profile.floor, rho_b, float(kappa), float(np.sqrt(cov[0, 0])), float(h0),
                   float(np.mean(srr[band] / szz[band])), float(K_wall), float(mu_w),
                   float(2 * mu_w * K_wall / radius), -loads.side_z / loads.weight,
                   -(loads.side_z + loads.floor_z) / loads.weight, float(szz[deepest] / (rho_b * depth[deepest])))


def kept_runs(results: Path) -> dict[str, tuple[dict[str, str], Profile]]:
    """The study's kept runs in results (results/janssen/): each run's knobs (its provenance.json)
    and profile (profiles.json, the study's one data file)."""
    import json

    saved = json.loads((results / "profiles.json").read_text()) if (results / "profiles.json").is_file() else {}
    return {run: (json.loads((results / run / "provenance.json").read_text())["params"], Profile.from_dict(p))
            for run, p in sorted(saved.items()) if (results / run / "provenance.json").is_file()}


STAGES = {"fill": "filled, at rest", "flow": "discharging through D = 8 (steady, 10 time units averaged)"}
COLUMNS = ("H", "ρ_b", "1/λ fitted", "± 1/λ", "K_section", "K_wall", "μ_w mobilised", "1/λ predicted",
           "side wall's share", "walls / weight", "σ_zz deep / ρ_b g h")


SUMMARY = tuple(c for c in COLUMNS if c != "± 1/λ")


def fit_row(j: Janssen) -> dict[str, float]:
    return dict(zip(COLUMNS, (j.fill_height, j.bulk_density, j.kappa, j.kappa_error, j.K_section, j.K_wall, j.mu_w,
                              j.kappa_predicted, j.wall_share, j.weight_balance, j.deep_over_hydrostatic)))


def write_products(out: Path, runs: dict[str, tuple[dict[str, str], Profile]], provenance: dict) -> list[Path]:
    """table.md (per stage and wall friction the seeds' means and standard errors, then each run)
    and janssen.png (sigma_zz against depth, the seeds' mean, with the hydrostatic line and the
    fits) from the runs' knobs and profiles."""
    from luding_analysis.physics.stats import seed_mean
    from luding_analysis.presentation.figures import plt, save
    from luding_analysis.presentation.tables import markdown

    fits = {run: fit(p) for run, (_, p) in runs.items()}
    groups: dict[tuple[str, str], list[str]] = {}
    for run, (knobs, _) in sorted(runs.items()):
        groups.setdefault((knobs["stage"], knobs["muw"]), []).append(run)
    summary = []
    for (stage, muw), members in sorted(groups.items(), key=lambda g: (g[0][0], float(g[0][1]))):
        rows = [fit_row(fits[r]) for r in members]
        row: dict = {"state": stage, "μ_w set": float(muw), "seeds": len(members)}
        for c in SUMMARY:
            mean, err = seed_mean([r[c] for r in rows])
            row[c] = f"{mean:.3g} ± {err:.1g}" if len(rows) > 1 else f"{mean:.3g}"
        summary.append(row)
    per_run = [{"run": r, "state": runs[r][0]["stage"], "μ_w set": float(runs[r][0]["muw"]),
                "seed": int(runs[r][0]["seed"]), **fit_row(fits[r])} for r in sorted(runs)]
    summary_cols = ["state", "μ_w set", "seeds", *SUMMARY]
    lines = ["# Janssen's law in the silo (inputs/hopper/janssen.py; deck inputs/hopper/in.hopper -var fields 1)", "",
             "Silo of radius R = 12 d on a closed floor (filled) or discharging through D = 8 d with the outflow recycled "
             "onto the free surface; spheres d = 0.9–1.1, μ = 0.5 between grains, the side wall's sliding friction μ_w "
             "set as given, Table 2's k1/k2, φ_f and damping ratio with k2 = 10⁴ in gravity units (d = ρ = g = 1), no "
             "adhesion (k_c = 0: the `coulomb` readings coincide; the deck's default `repulsive`); 2 MPI ranks. Stresses "
             f"are coarse-grained (Gaussian, w = {WIDTH:g} d, layers {CELL:g} d apart), means over the whole "
             "section (luding_analysis.physics.axisymmetric.section_fields: πR² σ_zz is the force the slice "
             "transmits); σ_zz fitted with ρ_b g λ (1 − exp(−(h − h₀)/λ)) between "
             f"{END_LAYERS:g} d below the surface and {END_LAYERS:g} d above the floor. From the side wall's forces "
             "(fix wall/luding's vector): μ_w mobilised = its load along the axis over its normal load N; "
             "K_wall = N / (2πR ∫σ_zz dh); 1/λ predicted = 2 μ_w K_wall / R, Janssen's; 1/λ is fitted (0: "
             "hydrostatic; negative: the stress grows faster, the wall pushing the grains down); K_section = σ_rr / σ_zz "
             "over the section. Side wall's share: its load over the weight (negative: it pushes the grains down); walls / "
             "weight: what side wall and floor carry over the weight (1 at rest; discharging the rim and the "
             "outflow take the rest). Means ± standard errors over the seeds (4711, 4712, 4713). Every run's "
             "command, commit and machine: its provenance.json; the profiles: profiles.json.", "",
             "## Per state and wall friction", "", markdown(summary, summary_cols), "", "## Per run", "",
             markdown(per_run, ["run", "state", "μ_w set", "seed", *COLUMNS]), ""]
    table = out / "table.md"
    table.write_text("\n".join(lines))

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    for ax, stage in zip(axes, STAGES):
        for k, ((s, muw), members) in enumerate(sorted((g for g in groups.items() if g[0][0] == stage),
                                                       key=lambda g: float(g[0][1]))):
            color = f"C{k}"
            depths, values = [], []
            for r in members:
                depth, _, _ = depth_of(runs[r][1])
                keep = depth >= 0
                depths.append(depth[keep])
                values.append(np.array(runs[r][1].sigma_zz)[keep])
            n = min(len(d) for d in depths)
            depth = np.mean([d[-n:] for d in depths], axis=0)
            mean = np.mean([v[-n:] for v in values], axis=0)
            band = (depth > END_LAYERS) & (depth < depth.max() - END_LAYERS)
            ax.plot(mean, depth, color=color, lw=0.6)
            ax.plot(mean[band], depth[band], color=color, lw=1.8, label=f"μ_w = {muw}")
            fits_here = [fits[r] for r in members]
            kappa, h0, rho_b = (np.mean([getattr(f, a) for f in fits_here]) for a in ("kappa", "depth_offset", "bulk_density"))
            ax.plot(janssen_law(depth[band], kappa, h0, rho_b), depth[band], color=color, ls="--", lw=0.8)
        rho_b = np.mean([f.bulk_density for r, f in fits.items() if runs[r][0]["stage"] == stage])
        h = np.linspace(0, max(f.fill_height for f in fits.values()), 50)
        ax.plot(rho_b * h, h, color="k", lw=0.8, ls=":", label="hydrostatic ρ_b g h")
        ax.set_title(STAGES[stage])
        ax.set_xlabel("σ_zz (ρ g d)")
        ax.legend(fontsize=8)
    axes[0].invert_yaxis()            # the axes share it: the surface on top
    axes[0].set_ylabel("depth below the free surface h (d)")
    caption = ("The section's vertical stress σ_zz against depth in the silo, filled (left) and discharging (right), "
               "per side-wall friction μ_w: the seeds' mean (solid; thick where fitted: the kernel reaches into the "
               "floor below), Janssen's law with the seeds' mean fitted 1/λ and h₀ (dashed), "
               "the hydrostatic line (dotted). See table.md.")
    return [table, *save(fig, out, "janssen", caption, provenance, pdf=False)]
