"""The coarse-grained stress of luding_analysis.physics.coarse_grain from LAMMPS states: periodic
packings of overlapping spheres of Table 2, whose box-mean CG contact stress is LAMMPS' virial
pressure tensor (compute pressure NULL virial): frictionless (pair/local fx fy fz is the whole
force), and sheared and spinning with every mode (p10 p11 p12, pair luding's whole contact force,
is needed there); slab averages along z scatter about it, and the command line gives the same
from the dumps."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from lammps_helpers import close_all, new_lammps
from luding_analysis.cli import main
from luding_analysis.errors import AnalysisError
from luding_analysis.io.csvtable import read_csv
from luding_analysis.physics.axisymmetric import Rings, ring_fields, section_fields
from luding_analysis.physics.coarse_grain import Grid, Kernel, coarse_grain

A = 5e-4
NORMAL = "normal 20 100 100 0.05 2e-4"
EVERY_MODE = f"{NORMAL} tangential 20 5e-5 0.5 0.5 rolling 20 5e-5 0.1 0.1 twisting 20 5e-5 0.1 0.1"


@dataclass
class State:
    x: np.ndarray
    m: np.ndarray
    pairs: np.ndarray                 # local indices of each listed pair
    forces: dict[str, np.ndarray]     # the compute pair/local columns asked for, per pair
    tensor: np.ndarray                # LAMMPS' virial pressure tensor (symmetric as it prints it)
    box: np.ndarray                   # (3, 2)

    def mean(self, grid: Grid, kernel: Kernel, force: np.ndarray) -> np.ndarray:
        """The CG contact stress averaged over the grid, from the listed pairs that carry a force."""
        touching = np.abs(force).sum(axis=1) > 0
        fields = coarse_grain(grid, kernel, self.x, np.zeros_like(self.x), self.m,
                              (self.pairs[touching, 0], self.pairs[touching, 1], force[touching]))
        return fields.contact.mean(axis=0)


def packing(side: int, blocks: str, before: str, forces: dict[str, str], after: str = "") -> State:
    """side^3 jittered spheres 2 % wider than their lattice; `before` runs first (run 0 after it)."""
    lmp = new_lammps()
    try:
        computes = "\n".join(f"compute {name} all pair/local {columns}" for name, columns in forces.items())
        lmp.commands_string(f"""
            units si
            atom_style sphere
            atom_modify map array
            comm_modify vel yes
            lattice sc {1.96 * A} origin 0.5 0.5 0.5
            region box block 0 {side} 0 {side} 0 {side}
            create_box 1 box
            create_atoms 1 box
            displace_atoms all random {0.1 * A} {0.1 * A} {0.1 * A} 4711
            set group all diameter {2 * A} density 2000
            pair_style luding spring_update before
            pair_coeff * * {blocks}
            {before}
            {computes}
            compute pp all property/local patom1 patom2
            compute virial all pressure NULL virial
            thermo_style custom step c_virial[1] c_virial[2] c_virial[3] c_virial[4] c_virial[5] c_virial[6]
            run 0 post no
            {after}
        """)
        n = lmp.get_natoms()
        tags = np.array(lmp.numpy.extract_atom("id")[:n], dtype=int)
        index = np.empty(tags.max() + 1, dtype=int)
        index[tags] = np.arange(n)                      # LAMMPS sorts its atoms: tags to local indices
        p = [lmp.extract_compute("virial", 0, 1)[k] for k in range(6)]
        box = lmp.extract_box()
        return State(np.array(lmp.numpy.extract_atom("x")[:n], dtype=float),
                     np.array(lmp.numpy.extract_atom("rmass")[:n], dtype=float),
                     index[np.array(lmp.numpy.extract_compute("pp", 2, 2), dtype=int)],
                     {name: np.array(lmp.numpy.extract_compute(name, 2, 2), dtype=float) for name in forces},
                     np.array([[p[0], p[3], p[4]], [p[3], p[1], p[5]], [p[4], p[5], p[2]]]),
                     np.stack([np.array(box[0]), np.array(box[1])], axis=1))
    finally:
        close_all()


def test_the_box_mean_is_lammps_pressure_tensor(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    monkeypatch.chdir(tmp_path)
    state = packing(6, NORMAL, "", {"pl": "fx fy fz"}, after="""
        write_dump all custom atoms.dump id x y z vx vy vz mass modify format float %.17g
        dump contacts all local 1 contacts.dump c_pp[1] c_pp[2] c_pl[1] c_pl[2] c_pl[3]
        dump_modify contacts format float %.17g
        run 0 post no""")
    force, tensor = state.forces["pl"], state.tensor
    assert (np.abs(force).sum(axis=1) > 0).sum() > len(state.x)     # a packing: more contacts than spheres
    grid = Grid.regular(state.box, [True] * 3, {0: 12, 1: 12, 2: 12})
    np.testing.assert_allclose(state.mean(grid, Kernel("gaussian", A), force), tensor, rtol=0,
                               atol=1e-6 * np.abs(tensor).max())
    assert np.trace(tensor) > 0      # a wrong sign or half the branch would be off by the pressure
    slabs_grid = Grid.regular(state.box, [True] * 3, {2: 6})
    touching = np.abs(force).sum(axis=1) > 0
    slabs = coarse_grain(slabs_grid, Kernel("gaussian", A), state.x, np.zeros_like(state.x), state.m,
                         (state.pairs[touching, 0], state.pairs[touching, 1], force[touching]))
    assert np.std(slabs.contact[:, 2, 2]) < 0.2 * tensor[2, 2]
    assert slabs.contact[:, 2, 2].mean() == pytest.approx(tensor[2, 2], rel=1e-6)
    # the same from the dumps through the command line
    assert main(["fields", "atoms.dump", "--contacts", "contacts.dump", "--axes", "z", "--cells", "6",
                 "--width", str(A), "--out", "fields.csv"]) == 0
    table = read_csv(tmp_path / "fields.csv")
    np.testing.assert_allclose(table["Pc_zz"], slabs.contact[:, 2, 2], rtol=1e-9)
    np.testing.assert_allclose(table["z"], slabs.grid.points[:, 0])
    assert main(["fields", "atoms.dump", "--axes", "w", "--width", "1", "--out", "x.csv"]) == 1
    assert main(["fields", "atoms.dump", "--axes", "xyz", "--cells", "2", "--width", str(A), "--out", "x.csv",
                 "--plot", "x.png"]) == 1                               # a 3-D grid: no picture, a clear error
    # rings about the box's vertical centre line, from the dumps as from the state
    (cx, cy), radius = np.mean(state.box[:2], axis=1), 0.4 * (state.box[0][1] - state.box[0][0])
    assert main(["fields", "atoms.dump", "--contacts", "contacts.dump", "--rings", str(cx), str(cy), str(radius),
                 "--cells", "4", "--width", str(A), "--out", "rings.csv", "--plot", "rings.png"]) == 0
    assert (tmp_path / "rings.png").stat().st_size > 0
    assert "contacts.dump" in (tmp_path / "rings.caption.md").read_text()   # what it was made from
    rings = Rings.regular((cx, cy), radius, tuple(state.box[2]), (4, 4))
    direct = ring_fields(rings, state.box, [True] * 3, Kernel("gaussian", A), state.x, np.zeros_like(state.x), state.m,
                         (state.pairs[touching, 0], state.pairs[touching, 1], force[touching]))
    table = read_csv(tmp_path / "rings.csv")
    np.testing.assert_allclose(table["r"], rings.points[:, 0])
    for name, (a, b) in {"Pc_rr": (0, 0), "Pc_tt": (1, 1), "Pc_zz": (2, 2), "Pc_rz": (0, 2)}.items():
        np.testing.assert_allclose(table[name], direct.contact[:, a, b], rtol=1e-9, atol=1e-12 * np.abs(tensor).max())
    assert direct.contact[:, 2, 2].mean() == pytest.approx(tensor[2, 2], rel=0.3)    # a packing, sampled on rings
    # the section's means along z: the library's through the command line, about the pressure
    assert main(["fields", "atoms.dump", "--contacts", "contacts.dump", "--section", str(cx), str(cy), str(radius),
                 "--cells", "6", "--width", str(A), "--out", "section.csv"]) == 0
    heights = state.box[2][0] + (np.arange(6) + 0.5) * (state.box[2][1] - state.box[2][0]) / 6
    section = section_fields(heights, radius, (cx, cy), state.box, [True] * 3, Kernel("gaussian", A), state.x,
                             np.zeros_like(state.x), state.m, (state.pairs[touching, 0], state.pairs[touching, 1],
                                                              force[touching]))
    table = read_csv(tmp_path / "section.csv")
    np.testing.assert_allclose(table["z"], heights)
    for name, (a, b) in {"Pc_rr": (0, 0), "Pc_tt": (1, 1), "Pc_zz": (2, 2), "Pc_rz": (0, 2)}.items():
        np.testing.assert_allclose(table[name], section.contact[:, a, b], rtol=1e-9, atol=1e-12 * np.abs(tensor).max())
    assert section.contact[:, 2, 2].mean() == pytest.approx(tensor[2, 2], rel=0.3)


def test_frictional_contacts_give_the_pressure_through_their_whole_force():
    """Sheared and spinning, with sliding, rolling and torsion springs: compute pair/local p10 p11
    p12 (single()'s whole contact force) spread by the CG gives LAMMPS' virial pressure tensor,
    shear components included; the normal part alone (fx fy fz) does not."""
    state = packing(5, EVERY_MODE, f"""
        velocity all create 1e-9 4711 dist gaussian
        velocity all ramp vx -1e-3 1e-3 z 0 {5 * 1.96 * A} units box sum yes
        set group all omega 3 -2 1
        fix move all nve/sphere
        timestep 1e-6
        run 200""", {"whole": "p10 p11 p12", "normal": "fx fy fz"})
    tensor = state.tensor
    shear = abs(tensor[0, 2])
    assert shear > 1e-3 * np.trace(tensor)       # the springs carry a shear stress
    grid = Grid.regular(state.box, [True] * 3, {0: 10, 1: 10, 2: 10})
    kernel = Kernel("gaussian", 0.9 * A)
    # LAMMPS keeps the virial's upper triangle (del_a f_b, a <= b): the CG tensor d (x) f is not
    # symmetric where the forces are not central
    upper = np.triu_indices(3)
    np.testing.assert_allclose(state.mean(grid, kernel, state.forces["whole"])[upper], tensor[upper], rtol=0,
                               atol=1e-6 * np.abs(tensor).max())
    assert np.abs(state.mean(grid, kernel, state.forces["normal"])[upper] - tensor[upper]).max() > 1e-2 * shear
    # a kernel whose reach passes half the box is refused (its periodic images would overlap)
    with pytest.raises(AnalysisError, match="beyond half the periodic box"):
        coarse_grain(grid, Kernel("gaussian", 1.2 * A), state.x, np.zeros_like(state.x), state.m)
