"""The coarse-grained stress of luding_analysis.physics.coarse_grain from a LAMMPS state: a
periodic packing of overlapping spheres (Table 2's normal law, no friction: compute pair/local
gives each contact's whole force), whose box-mean CG contact stress is LAMMPS' virial pressure
tensor (compute pressure NULL virial), and whose slab averages along z scatter about it."""

from __future__ import annotations

import numpy as np
import pytest

from lammps_helpers import close_all, new_lammps
from luding_analysis.cli import main
from luding_analysis.errors import AnalysisError
from luding_analysis.io.csvtable import read_csv
from luding_analysis.physics.coarse_grain import Grid, Kernel, coarse_grain

A = 5e-4


def test_the_box_mean_is_lammps_pressure_tensor(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    lmp = new_lammps()
    try:
        lmp.commands_string(f"""
            units si
            atom_style sphere
            atom_modify map array
            comm_modify vel yes
            lattice sc {1.96 * A} origin 0.5 0.5 0.5
            region box block 0 6 0 6 0 6
            create_box 1 box
            create_atoms 1 box
            displace_atoms all random {0.1 * A} {0.1 * A} {0.1 * A} 4711
            set group all diameter {2 * A} density 2000
            pair_style luding
            pair_coeff * * normal 20 100 100 0.05 2e-4
            compute pl all pair/local fx fy fz
            compute pp all property/local patom1 patom2
            compute virial all pressure NULL virial
            thermo_style custom step c_virial[1] c_virial[2] c_virial[3] c_virial[4] c_virial[5] c_virial[6]
            run 0 post no
            write_dump all custom atoms.dump id x y z vx vy vz mass modify format float %.17g
            dump contacts all local 1 contacts.dump c_pp[1] c_pp[2] c_pl[1] c_pl[2] c_pl[3]
            dump_modify contacts format float %.17g
            run 0 post no
        """)
        n = lmp.get_natoms()
        x = np.array(lmp.numpy.extract_atom("x")[:n], dtype=float)
        m = np.array(lmp.numpy.extract_atom("rmass")[:n], dtype=float)
        tags = np.array(lmp.numpy.extract_atom("id")[:n], dtype=int)
        index = np.empty(tags.max() + 1, dtype=int)
        index[tags] = np.arange(n)                      # LAMMPS sorts its atoms: tags to local indices
        pairs = index[np.array(lmp.numpy.extract_compute("pp", 2, 2), dtype=int)]
        force = np.array(lmp.numpy.extract_compute("pl", 2, 2), dtype=float)        # on the first atom
        pressure = [lmp.extract_compute("virial", 0, 1)[k] for k in range(6)]
        box = lmp.extract_box()
        lo, hi = np.array(box[0]), np.array(box[1])
    finally:
        close_all()
    # compute pair/local lists every pair within the cutoff: the contacts are those with a force
    touching = np.abs(force).sum(axis=1) > 0
    assert touching.sum() > n          # a packing: more contacts than spheres
    i, j, f = pairs[touching, 0], pairs[touching, 1], force[touching]
    grid = Grid.regular(np.stack([lo, hi], axis=1), [True] * 3, {0: 12, 1: 12, 2: 12})
    fields = coarse_grain(grid, Kernel("gaussian", A), x, np.zeros_like(x), m, (i, j, f))
    mean = fields.contact.mean(axis=0)
    tensor = np.array([[pressure[0], pressure[3], pressure[4]],
                       [pressure[3], pressure[1], pressure[5]],
                       [pressure[4], pressure[5], pressure[2]]])
    np.testing.assert_allclose(mean, tensor, rtol=0, atol=1e-6 * np.abs(tensor).max())
    # a wrong convention (the branch from i to j, or half of it) would be off by the whole pressure
    assert np.trace(tensor) > 0
    slabs = coarse_grain(Grid.regular(np.stack([lo, hi], axis=1), [True] * 3, {2: 6}), Kernel("gaussian", A),
                         x, np.zeros_like(x), m, (i, j, f))
    assert np.std(slabs.contact[:, 2, 2]) < 0.2 * tensor[2, 2]
    assert slabs.contact[:, 2, 2].mean() == pytest.approx(tensor[2, 2], rel=1e-6)
    # the same from the dumps through the command line
    assert main(["fields", "atoms.dump", "--contacts", "contacts.dump", "--axes", "z", "--cells", "6",
                 "--width", str(A), "--out", "fields.csv"]) == 0
    table = read_csv(tmp_path / "fields.csv")
    np.testing.assert_allclose(table["Pc_zz"], slabs.contact[:, 2, 2], rtol=1e-9)
    np.testing.assert_allclose(table["z"], slabs.grid.points[:, 0])
    assert main(["fields", "atoms.dump", "--axes", "w", "--width", "1", "--out", "x.csv"]) == 1


def test_frictional_contacts_give_the_pressure_through_their_whole_force():
    """A sheared, spinning packing with sliding, rolling and torsion springs: compute pair/local
    p10 p11 p12 (single()'s whole contact force) spread by the CG gives LAMMPS' virial pressure
    tensor, shear components included; the normal part alone (fx fy fz) does not."""
    lmp = new_lammps()
    try:
        lmp.commands_string(f"""
            units si
            atom_style sphere
            atom_modify map array
            comm_modify vel yes
            lattice sc {1.96 * A} origin 0.5 0.5 0.5
            region box block 0 5 0 5 0 5
            create_box 1 box
            create_atoms 1 box
            displace_atoms all random {0.1 * A} {0.1 * A} {0.1 * A} 4711
            set group all diameter {2 * A} density 2000
            velocity all create 1e-9 4711 dist gaussian
            velocity all ramp vx -1e-3 1e-3 z 0 {5 * 1.96 * A} units box sum yes
            set group all omega 3 -2 1
            pair_style luding spring_update before
            pair_coeff * * normal 20 100 100 0.05 2e-4 tangential 20 5e-5 0.5 0.5 rolling 20 5e-5 0.1 0.1 twisting 20 5e-5 0.1 0.1
            fix move all nve/sphere
            timestep 1e-6
            run 200
            compute whole all pair/local p10 p11 p12
            compute normal all pair/local fx fy fz
            compute pp all property/local patom1 patom2
            compute virial all pressure NULL virial
            thermo_style custom step c_virial[1] c_virial[2] c_virial[3] c_virial[4] c_virial[5] c_virial[6]
            run 0 post no
        """)
        n = lmp.get_natoms()
        x = np.array(lmp.numpy.extract_atom("x")[:n], dtype=float)
        m = np.array(lmp.numpy.extract_atom("rmass")[:n], dtype=float)
        tags = np.array(lmp.numpy.extract_atom("id")[:n], dtype=int)
        index = np.empty(tags.max() + 1, dtype=int)
        index[tags] = np.arange(n)
        pairs = index[np.array(lmp.numpy.extract_compute("pp", 2, 2), dtype=int)]
        whole = np.array(lmp.numpy.extract_compute("whole", 2, 2), dtype=float)
        normal = np.array(lmp.numpy.extract_compute("normal", 2, 2), dtype=float)
        p = [lmp.extract_compute("virial", 0, 1)[k] for k in range(6)]
        box = lmp.extract_box()
        lo, hi = np.array(box[0]), np.array(box[1])
    finally:
        close_all()
    tensor = np.array([[p[0], p[3], p[4]], [p[3], p[1], p[5]], [p[4], p[5], p[2]]])
    grid = Grid.regular(np.stack([lo, hi], axis=1), [True] * 3, {0: 10, 1: 10, 2: 10})
    def mean(force):
        touching = np.abs(force).sum(axis=1) > 0
        fields = coarse_grain(grid, Kernel("gaussian", 0.9 * A), x, np.zeros_like(x), m,
                              (pairs[touching, 0], pairs[touching, 1], force[touching]))
        return fields.contact.mean(axis=0)
    shear = abs(tensor[0, 2])
    assert shear > 1e-3 * np.trace(tensor)       # the springs carry a shear stress
    # LAMMPS keeps the virial's upper triangle (del_a f_b, a <= b): the CG tensor d (x) f is not
    # symmetric where the forces are not central
    upper = np.triu_indices(3)
    np.testing.assert_allclose(mean(whole)[upper], tensor[upper], rtol=0, atol=1e-6 * np.abs(tensor).max())
    # a kernel whose reach passes half the box is refused (its periodic images would overlap)
    with pytest.raises(AnalysisError, match="beyond half the periodic box"):
        coarse_grain(grid, Kernel("gaussian", 1.2 * A), x, np.zeros_like(x), m)
    assert np.abs(mean(normal)[upper] - tensor[upper]).max() > 1e-2 * shear
