"""Janssen's law in the filled silo (inputs/hopper/in.hopper -var stage fill -var fields 1): the
vertical and radial stress against depth from coarse-grained ring fields, the saturation length
fitted, and its consistency with the walls' mobilised friction.

Janssen: a slice of a cylinder of radius R carries dsigma_zz/dh = rho_b g - 2 mu_w K sigma_zz / R,
with h the depth below the free surface, K = sigma_rr / sigma_zz and mu_w the friction the wall
mobilises (its shear over its normal stress), so sigma_zz = rho_b g lambda (1 - exp(-h / lambda))
with lambda = R / (2 mu_w K) = D / (4 mu_w K).  Here lambda is fitted to the core's sigma_zz
(r < R/2), K is the core's sigma_rr / sigma_zz, and mu_w is measured: the vertical force on the
side wall (fix wall/luding's vector) over its normal force (the ring fields' sigma_rr two
diameters from the wall, over the wall's area up to the free surface).  g = 1 (the deck's units).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import curve_fit

from luding_analysis.errors import AnalysisError
from luding_analysis.io.dumps import read_tables
from luding_analysis.physics.axisymmetric import RingFields, Rings, ring_fields
from luding_analysis.physics.coarse_grain import Kernel, state_of_frame

WIDTH = 1.0            # the Gaussian's width: one mean diameter
CELL = 0.5             # ring and layer spacing
ANGLES = 64            # 1.2 w apart on the silo's wall (R = 12)
WALL_GAP = 2.0         # sigma_rr for the wall's normal stress this far from the wall (the kernel's reach)
SURFACE_DENSITY = 0.5  # the free surface: where the core's density falls to this share of the bulk's
END_LAYERS = 3.0       # the fit leaves out this many diameters below the surface and above the floor


@dataclass(frozen=True)
class SiloState:
    """A filled silo as in.hopper -var fields 1 leaves it: its fields and the walls' forces."""

    fields: RingFields
    radius: float
    floor: float
    side_force_z: float      # the vertical force on the side wall (on the wall: negative when it carries weight)
    floor_force_z: float     # ... on the floor (negative: the floor carries weight)
    weight: float


@dataclass(frozen=True)
class Janssen:
    """One silo's profile and fit: depth h, the core's sigma_zz, sigma_rr and density, the wall's
    sigma_rr; lambda fitted, K, mu_w measured, lambda predicted = R / (2 mu_w K)."""

    depth: np.ndarray
    sigma_zz: np.ndarray
    sigma_rr: np.ndarray
    density: np.ndarray
    wall_sigma_rr: np.ndarray
    fill_height: float
    bulk_density: float
    lam: float
    lam_error: float
    K: float
    mu_w: float               # the wall's load over its normal force: negative where the wall pushes grains down
    wall_share: float         # the share of the weight the side wall carries (negative: it pushes down)
    weight_balance: float     # what the walls carry over the weight: 1 for a silo at rest
    radius: float

    @property
    def lam_predicted(self) -> float:
        return self.radius / (2.0 * self.mu_w * self.K)


def check_lines(log: Path) -> dict[str, list[float]]:
    """The deck's CHECK lines (name -> numbers) from a LAMMPS log."""
    found: dict[str, list[float]] = {}
    for line in log.read_text().splitlines():
        if line.startswith("CHECK "):
            name, *values = line.split()[1:]
            found[name] = [float(v) for v in values]
    return found


def read_silo(folder: Path, radius: float, floor: float, log: Path) -> SiloState:
    """The ring fields of a filled silo's dumps (atoms.fill.dump, contacts.fill.dump in folder) and
    its walls' forces (the log's CHECK lines)."""
    atoms = read_tables(folder / "atoms.fill.dump")[-1]
    contacts = read_tables(folder / "contacts.fill.dump")[-1]
    checks = check_lines(log)
    for name in ("side_wall_force", "floor_force", "weight"):
        if name not in checks:
            raise AnalysisError(f"{log}: no CHECK {name} line: was the fill run with -var fields 1?")
    top = float(atoms.column("z").max()) + 1.0
    rings = Rings.regular((0.0, 0.0), radius, (floor, top), (int(round(radius / CELL)), int(round((top - floor) / CELL))),
                          angles=ANGLES)
    state = state_of_frame(atoms, contacts, ("c_pairs[1]", "c_pairs[2]"), ("c_forces[1]", "c_forces[2]", "c_forces[3]"))
    fields = ring_fields(rings, atoms.box, atoms.periodic, Kernel("gaussian", WIDTH), *state)
    return SiloState(fields, radius, floor, checks["side_wall_force"][2], checks["floor_force"][2], checks["weight"][0])


def janssen_law(h: np.ndarray, lam: float, h0: float, rho_g: float) -> np.ndarray:
    return rho_g * lam * (1.0 - np.exp(-(h - h0) / lam))


def fit(silo: SiloState) -> Janssen:
    """The core's profiles, the fill height, the Janssen fit and its consistency check."""
    f, rings = silo.fields, silo.fields.rings
    r, z = rings.points.T
    nr = len(rings.radii)
    core = (rings.radii < 0.5 * silo.radius)
    wall_ring = int(np.argmin(np.abs(rings.radii - (silo.radius - WALL_GAP))))
    weights = rings.radii[core]

    def core_mean(values: np.ndarray) -> np.ndarray:
        return (values.reshape(-1, nr)[:, core] * weights).sum(axis=1) / weights.sum()

    density = core_mean(f.density)
    stress = f.stress
    szz, srr = core_mean(stress[:, 2, 2]), core_mean(stress[:, 0, 0])
    wall_srr = stress[:, 0, 0].reshape(-1, nr)[:, wall_ring]
    heights = rings.heights
    bulk = float(np.median(density[density > 0.5 * density.max()]))
    filled = np.nonzero(density >= SURFACE_DENSITY * bulk)[0]
    surface = float(heights[filled.max()])
    depth = surface - heights
    band = (depth > END_LAYERS) & (heights - silo.floor > END_LAYERS)
    if band.sum() < 5:
        raise AnalysisError(f"janssen: the fill ({surface - silo.floor:.1f} d) is too shallow to fit")
    rho_b = float(density[band].mean())
    (lam, h0), cov = curve_fit(lambda h, lam, h0: janssen_law(h, lam, h0, rho_b), depth[band], szz[band],
                               p0=(surface - silo.floor, 0.0))
    K = float(np.mean(srr[band] / szz[band]))
    in_fill = (depth >= 0) & (heights >= silo.floor)
    dz = heights[1] - heights[0]
    normal = float(np.sum(wall_srr[in_fill]) * dz * 2 * np.pi * silo.radius)
    wall_load = -silo.side_force_z                 # the weight the side wall carries
    mu_w = wall_load / normal
    balance = -(silo.side_force_z + silo.floor_force_z) / silo.weight
    return Janssen(depth, szz, srr, density, wall_srr, surface - silo.floor, rho_b, float(lam),
                   float(np.sqrt(cov[0, 0])), K, mu_w, wall_load / silo.weight, balance, silo.radius)
