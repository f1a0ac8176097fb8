"""Shared pieces of the fix grow and deck tests: small scenes, dump readers,
brute-force contact counts and log parsing."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DECK = ROOT / "inputs" / "in.compress"
HEADER = "Step Time nu e p pdk C Ek Ep Ek_Ep Ncontact Nslide".split()


def gas_scene(*, n_side: int = 4, spacing: float = 0.01, radius: float = 1e-3,
              dynamic: bool = True, polydisperse: bool = True, seed: int = 7,
              pair: str = "", vel: float = 0.0) -> str:
    """A periodic cube with n_side^3 spheres on a jittered lattice.  Polydisperse
    scenes get radii in [0.6, 1.4] radius and two densities, to check that every
    particle keeps its own density."""
    L = n_side * spacing
    lines = [
        "units lj",
        f"atom_style sphere {1 if dynamic else 0}",
        "boundary p p p",
        "comm_modify vel yes",
        f"region box block 0 {L} 0 {L} 0 {L} units box",
        "create_box 2 box",
        f"lattice sc {1.0 / spacing ** 3} origin 0.5 0.5 0.5",
        "create_atoms 1 box",
        f"displace_atoms all random {0.1 * spacing} {0.1 * spacing} {0.1 * spacing} {seed} units box",
        f"set group all diameter {2 * radius} density 2000",
    ]
    if polydisperse:
        lines += [
            f"variable d atom {2 * radius}*(0.6+0.8*random(0,1,{seed + 1}))",
            "set group all diameter v_d",
            f"set type 1 type/fraction 2 0.5 {seed + 2}",
            "set type 2 density 3000",
            "set type 1 density 2000",
        ]
    lines += [pair or "pair_style none", "neighbor 2e-4 bin", "neigh_modify delay 0 every 1 check yes",
              "timestep 1e-4", "fix nve all nve/sphere"]
    if vel:
        lines.append(f"velocity all create {vel} {seed + 3} dist gaussian mom yes rot no")
    return "\n".join(lines) + "\n"


#: the periodic box of lattice_spheres: 6 x 6 x 6 lattice sites 0.99 diameters apart
LATTICE_BOX = 6 * 0.00099


def lattice_spheres(path: Path) -> Path:
    """216 spheres of Table 2 (a0 = 5e-4, radii 0.97-1.03 a0, two types) on a simple cubic lattice
    1 % closer than touching, with random velocities and spins (one seed: the same start on any
    number of ranks): contacts load, unload, slide, roll and twist at once."""
    rng = np.random.default_rng(4711)
    site = np.arange(6) * 0.00099 + 0.0005
    xyz = np.array(np.meshgrid(site, site, site, indexing="ij")).reshape(3, -1).T.tolist()
    n = len(xyz)
    d = (1e-3 * (0.97 + 0.06 * rng.random(n))).tolist()
    v = (1e-3 * rng.standard_normal((n, 3))).tolist()
    w = (4 * (rng.random((n, 3)) - 0.5)).tolist()
    lines = ["lattice spheres (tests/grow_helpers.py)", "", f"{n} atoms", "2 atom types", "",
             f"0 {LATTICE_BOX!r} xlo xhi", f"0 {LATTICE_BOX!r} ylo yhi", f"0 {LATTICE_BOX!r} zlo zhi", "", "Atoms # sphere", ""]
    lines += [f"{k + 1} {1 + k % 2} {d[k]!r} 2000 {xyz[k][0]!r} {xyz[k][1]!r} {xyz[k][2]!r}" for k in range(n)]
    lines += ["", "Velocities", ""]
    lines += [f"{k + 1} {v[k][0]!r} {v[k][1]!r} {v[k][2]!r} {w[k][0]!r} {w[k][1]!r} {w[k][2]!r}" for k in range(n)]
    path.write_text("\n".join(lines) + "\n")
    return path


def read_dump(path: Path) -> list[dict]:
    """Frames of a LAMMPS text dump: step, box lengths and the columns by name (sorted by id)."""
    frames = []
    lines = Path(path).read_text().splitlines()
    i = 0
    while i < len(lines):
        assert lines[i].startswith("ITEM: TIMESTEP"), lines[i]
        step = int(lines[i + 1])
        n = int(lines[i + 3])
        bounds = np.array([[float(v) for v in lines[i + 5 + k].split()[:2]] for k in range(3)])
        cols = lines[i + 8].split()[2:]
        data = np.array([[float(v) for v in lines[i + 9 + k].split()] for k in range(n)]).reshape(n, len(cols))
        frame = {"step": step, "box": bounds[:, 1] - bounds[:, 0], "lo": bounds[:, 0]}
        order = np.argsort(data[:, cols.index("id")]) if "id" in cols else slice(None)
        for c, name in enumerate(cols):
            frame[name] = data[order, c]
        frames.append(frame)
        i += 9 + n
    return frames


def read_local_dump(path: Path) -> dict[int, np.ndarray]:
    """Per step, the rows of a `dump local` file."""
    out: dict[int, np.ndarray] = {}
    lines = Path(path).read_text().splitlines()
    i = 0
    while i < len(lines):
        step = int(lines[i + 1])
        n = int(lines[i + 3])
        rows = [[float(v) for v in lines[i + 9 + k].split()] for k in range(n)]
        out[step] = np.array(rows).reshape(n, -1) if n else np.zeros((0, 1))
        i += 9 + n
    return out


def brute_force_contacts(x: np.ndarray, radius: np.ndarray, box: np.ndarray) -> int:
    """Pairs with |r_ij| < a_i + a_j under the minimum image (all pairs, O(N^2))."""
    d = x[:, None, :] - x[None, :, :]
    d -= box * np.round(d / box)
    r2 = np.einsum("ijk,ijk->ij", d, d)
    rs = radius[:, None] + radius[None, :]
    touching = r2 < rs * rs
    return int(np.count_nonzero(np.triu(touching, k=1)))


def thermo_blocks(log: Path) -> list[tuple[list[str], np.ndarray]]:
    """Every thermo block of a LAMMPS log: (header, rows)."""
    blocks = []
    header, rows = None, []
    for line in Path(log).read_text().splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            header, rows = words, []
            continue
        if header is not None:
            try:
                values = [float(w) for w in words]
            except ValueError:
                values = None
            if values is not None and len(values) == len(header):
                rows.append(values)
                continue
            blocks.append((header, np.array(rows)))
            header = None
    if header is not None:
        blocks.append((header, np.array(rows)))
    return blocks


def structure_factor_lattice(x: np.ndarray, box: np.ndarray, n_side: int) -> float:
    """Mean S(q) = |sum exp(i q.r)|^2 / N over the six first Bragg vectors of the
    simple-cubic start lattice: N for the lattice, about 1 for an ideal gas."""
    spacing = box / n_side
    values = []
    for axis in range(3):
        for sign in (1, -1):
            q = np.zeros(3)
            q[axis] = sign * 2 * math.pi / spacing[axis]
            values.append(abs(np.exp(1j * (x @ q)).sum()) ** 2 / len(x))
    return float(np.mean(values))


def nearest_neighbor_distances(x: np.ndarray, box: np.ndarray) -> np.ndarray:
    """Distance of every particle to its nearest neighbour (minimum image)."""
    d = x[:, None, :] - x[None, :, :]
    d -= box * np.round(d / box)
    r2 = np.einsum("ijk,ijk->ij", d, d)
    np.fill_diagonal(r2, np.inf)
    return np.sqrt(r2.min(axis=1))


def hard_sphere_gas(n: int, radius: float, box: np.ndarray, seed: int = 1) -> np.ndarray:
    """Non-overlapping spheres at uniformly random places (random sequential
    insertion): the ideal reference for a dilute gas of hard spheres."""
    rng = np.random.default_rng(seed)
    x = np.empty((n, 3))
    k = 0
    while k < n:
        trial = rng.random(3) * box
        d = x[:k] - trial
        d -= box * np.round(d / box)
        if k == 0 or np.min(np.einsum("ij,ij->i", d, d)) >= (2 * radius) ** 2:
            x[k] = trial
            k += 1
    return x


def ks_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Two-sample Kolmogorov-Smirnov statistic."""
    a, b = np.sort(a), np.sort(b)
    grid = np.concatenate([a, b])
    fa = np.searchsorted(a, grid, side="right") / len(a)
    fb = np.searchsorted(b, grid, side="right") / len(b)
    return float(np.max(np.abs(fa - fb)))
