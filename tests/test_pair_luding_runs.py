"""pair_style luding in many-particle runs: MPI, newton, OpenMP, restart,
LAMMPS' granular as an independent implementation, and bad input."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from lammps_helpers import ROOT, assert_contacts_agree, new_lammps, run_lmp

FULL = ("normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 1 "
        "rolling 20 5e-5 0.1 0.1 twisting 20 5e-5 0.1 0.1")

# 512 spheres on a jittered lattice, 10% overlapping (nu = 0.70): a dense, contact-rich packing
PACKING = """
units        lj
atom_style   sphere
atom_modify  map array
comm_modify  vel yes
newton       {newton}
boundary     p p p
lattice      sc 1e9  # lj units: reduced density, spacing (1/1e9)^(1/3) = 1e-3
region       box block 0 8 0 8 0 8
create_box   1 box
create_atoms 1 box
displace_atoms all random 5e-5 5e-5 5e-5 8765
set          type 1 diameter 1.1e-3
set          type 1 density 2000
velocity     all create 1e-9 4928459 dist gaussian
velocity     all set NULL NULL NULL sum yes
set          type 1 omega 0 0 0
neighbor     1e-4 bin
neigh_modify delay 0 every 1 check yes
pair_style   {pair}
pair_coeff   * * {coeff}
fix          integrate all nve/sphere
timestep     2e-6
compute      contacts all contact/atom
compute      ncontact all reduce sum c_contacts
thermo_style custom step pe press c_ncontact
thermo_modify norm no format float %.15g
thermo       {every}
"""


def thermo_rows(log: Path) -> np.ndarray:
    rows, take = [], False
    for line in log.read_text().splitlines():
        if line.split()[:2] == ["Step", "PotEng"]:
            take = True
            continue
        if take:
            if line.startswith("Loop time"):
                take = False
                continue
            rows.append([float(w) for w in line.split()])
    return np.array(rows)


def forces(path: Path) -> np.ndarray:
    data = np.loadtxt(path, skiprows=9)
    return data[np.argsort(data[:, 0])][:, 1:]


def packing_run(tmp_path: Path, *, np_: int = 1, newton: str = "on", pair: str = "luding",
                coeff: str = FULL, steps: int = 1000, extra: str = "", suffix: list[str] | None = None):
    script = PACKING.format(newton=newton, pair=pair, coeff=coeff, every=steps) + extra + f"""
dump         forces all custom 1 forces.dump id fx fy fz tqx tqy tqz
dump_modify  forces sort id format float %.17g
run          0
undump       forces
run          {steps}
write_dump   all custom final.dump id x y z vx vy vz omegax omegay omegaz modify sort id format float %.17g
"""
    run_lmp(script, tmp_path, np=np_, extra=suffix)
    return forces(tmp_path / "forces.dump"), thermo_rows(tmp_path / "log.lammps"), \
        forces(tmp_path / "final.dump")


@pytest.fixture(scope="module")
def serial_reference(tmp_path_factory):
    return packing_run(tmp_path_factory.mktemp("serial"))


@pytest.mark.parametrize("np_, newton", [(1, "off"), (2, "on"), (2, "off")])
def test_mpi_and_newton_agree(serial_reference, tmp_path, np_, newton):
    """Same packing on 1 and 2 ranks, newton on and off: identical forces and
    torques at step 0, same pressure, E_p and contacts (but for one at the edge: CONTACT_SLACK)
    after 1000 steps."""
    f0, thermo0, _ = serial_reference
    f1, thermo1, _ = packing_run(tmp_path, np_=np_, newton=newton)
    # forces and torques, each against its own scale: equal up to summation order
    assert np.all(np.abs(f1 - f0).max(axis=0) < 1e-11 * np.abs(f0).max(axis=0))
    assert thermo0[-1][1] > 0 and thermo0[-1][2] > 1000  # a dense, loaded state
    assert thermo0[-1][3] > 5 * 512  # contacts (2 per contact), C > 5
    assert_contacts_agree(thermo1[-1][3], thermo0[-1][3])
    np.testing.assert_allclose(thermo1[-1][1:3], thermo0[-1][1:3], rtol=1e-8)


def test_openmp_variant_gives_the_same_forces(serial_reference, tmp_path):
    f0, thermo0, _ = serial_reference
    f1, thermo1, _ = packing_run(tmp_path, suffix=["-sf", "omp", "-pk", "omp", "2"])
    assert "luding/omp" in (tmp_path / "log.lammps").read_text()
    assert np.all(np.abs(f1 - f0).max(axis=0) < 1e-11 * np.abs(f0).max(axis=0))
    np.testing.assert_allclose(thermo1[-1][1:3], thermo0[-1][1:3], rtol=1e-8)


@pytest.mark.parametrize("np_, newton, suffix", [(1, "on", None), (2, "off", None), (1, "on", ["-sf", "omp", "-pk", "omp", "2"])])
def test_pressure_without_energy_is_the_full_tallys(tmp_path, np_, newton, suffix):
    """A step that needs the pressure but no energy (a barostat's, a servo's; here fix ave/time
    every step with thermo every 10) sums the global virial in the pair's own loop instead of
    ev_tally: the same pressure tensor at every step, to round-off, as a run that tallies energy
    and virial at every step (thermo 1); with and without newton, on two ranks, threaded."""
    tensors = {}
    for name, every in (("lean", 10), ("full", 1)):
        d = tmp_path / name
        d.mkdir()
        script = PACKING.format(newton=newton, pair="luding", coeff=FULL, every=every) + """
compute      stress all pressure NULL virial
fix          tensor all ave/time 1 1 1 c_stress[1] c_stress[2] c_stress[3] c_stress[4] c_stress[5] c_stress[6] &
             file tensor.txt format " %.17g"
run          20
"""
        run_lmp(script, d, np=np_, extra=suffix)
        tensors[name] = np.loadtxt(d / "tensor.txt")
    lean, full = tensors["lean"], tensors["full"]
    assert lean.shape == full.shape == (21, 7) and np.abs(full[:, 1:4]).min() > 0
    np.testing.assert_allclose(lean, full, rtol=0, atol=1e-12 * np.abs(full).max())


@pytest.mark.parametrize("settings", ["", " spring_update before coulomb net"])
def test_restart_continues_the_trajectory(tmp_path, settings):
    """run 500 + run 500 against run 500, write_restart, read_restart, run 500 (the restart keeps
    the pair style's settings), and both against the two runs without a write_restart between
    them (written with noinit: without it LAMMPS scrambles the histories, docs/upstream.md)."""
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    a.mkdir(), b.mkdir(), c.mkdir()
    # a pair style replaced before the run must not matter to the restart
    style = "pair_style   luding" + settings + "\n"
    base = PACKING.format(newton="on", pair="luding" + settings, coeff=FULL, every=100)
    base = base.replace(style, style + "pair_coeff   * * normal 20 100 0 0.05 0\npair_style   none\n" + style)
    assert base.count(style) == 2
    tail = """
run 500
write_dump all custom final.dump id x y z vx vy vz omegax omegay omegaz modify sort id format float %.17g
"""
    run_lmp(base + "\nrun 500\nwrite_restart state.restart noinit" + tail, a)
    run_lmp(base + "\nrun 500" + tail, c)
    (b / "state.restart").write_bytes((a / "state.restart").read_bytes())
    run_lmp("""
read_restart state.restart
neighbor     1e-4 bin
neigh_modify delay 0 every 1 check yes
comm_modify  vel yes
fix          integrate all nve/sphere
timestep     2e-6
compute      contacts all contact/atom
compute      ncontact all reduce sum c_contacts
thermo_style custom step pe press c_ncontact
thermo_modify norm no format float %.15g
thermo       100
run 500
write_dump all custom final.dump id x y z vx vy vz omegax omegay omegaz modify sort id format float %.17g
""", b)
    assert "pair_coeff" not in (b / "in.test").read_text()  # coefficients came from the restart
    continued, restarted, straight = (forces(d / "final.dump") for d in (a, b, c))
    assert np.abs(restarted - continued).max(axis=0)[:3].max() < 1e-12
    assert np.abs(straight - continued).max(axis=0)[:3].max() < 1e-12
    ta, tb = thermo_rows(a / "log.lammps"), thermo_rows(b / "log.lammps")
    np.testing.assert_allclose(tb[-1][1:], ta[-1][1:], rtol=1e-10)


def test_restart_keeps_every_coefficient_and_refuses_another_layout(tmp_path):
    """All blocks, pulloff and cutoff through write_restart/read_restart (the same forces after
    it, the same neighbor cutoff); a file written before the layout had a format word
    (tests/fixtures/, by the plugin at commit 0d0d6a3: raw bytes of the coefficient struct) is
    refused with a message, not misread."""
    coeff = FULL + " pulloff 3e-4 cutoff 0.0025"
    deck = PACKING.format(newton="on", pair="luding coulomb net", coeff=coeff, every=100) + """
run 100
write_restart state.restart
run 0 post no
write_dump all custom before.dump id fx fy fz tqx tqy tqz modify sort id format float %.17g
"""
    first = run_lmp(deck, tmp_path)
    second = run_lmp("""
read_restart state.restart
neighbor     1e-4 bin
comm_modify  vel yes
fix          integrate all nve/sphere
run 0 post no
write_dump all custom after.dump id fx fy fz tqx tqy tqz modify sort id format float %.17g
""", tmp_path)
    before, after = (np.loadtxt(tmp_path / name, skiprows=9) for name in ("before.dump", "after.dump"))
    assert np.abs(before).max() > 0 and np.array_equal(before, after)
    assert "master list distance cutoff = 0.0026" in first.stdout and "master list distance cutoff = 0.0026" in second.stdout
    old = ROOT / "tests" / "fixtures" / "pair_luding_before_format_1.restart"
    (tmp_path / "old.restart").write_bytes(old.read_bytes())
    proc = run_lmp("read_restart old.restart\n", tmp_path, check=False)
    assert proc.returncode != 0
    assert re.search(r"ERROR: Pair luding: the restart file holds its coefficients in another layout \(format "
                     r"word \d+, \d+ coefficients; this plugin writes 20261215 with 19\)", proc.stdout), proc.stdout[-1500:]


def test_normal_law_matches_granular_hooke(tmp_path):
    """k1 = k2, kc = 0, normal only is LAMMPS' granular hooke with velocity
    damping: same forces and the same trajectory to round-off."""
    (tmp_path / "luding").mkdir()
    (tmp_path / "granular").mkdir()
    ours = packing_run(tmp_path / "luding", coeff="normal 100 100 0 0.05 2e-4", steps=500)
    theirs = packing_run(tmp_path / "granular", pair="granular",
                         coeff="hooke 100 2e-4 tangential linear_nohistory 0 0 damping velocity",
                         steps=500)
    assert np.abs(ours[0] - theirs[0])[:, :3].max() < 1e-11 * np.abs(theirs[0]).max()
    assert np.abs(ours[2][:, :3] - theirs[2][:, :3]).max() < 1e-12  # positions after 500 steps
    np.testing.assert_allclose(ours[2][:, 3:6], theirs[2][:, 3:6], rtol=0, atol=1e-9 * np.abs(theirs[2][:, 3:6]).max())


# ------------------------------------------------------------------- bad input

TWO = """
units lj
atom_style sphere
comm_modify vel {vel}
region box block 0 0.01 0 0.01 0 0.01
create_box 1 box
create_atoms 1 single 0.004 0.005 0.005
create_atoms 1 single 0.005 0.005 0.005
set atom * diameter 0.00101
set atom * density 2000
neighbor 1e-4 bin
pair_style luding {style_args}
pair_coeff * * {coeff}
fix 1 all nve/sphere
timestep {dt}
run 1
"""

BAD = [
    ({"coeff": "tangential 20 5e-5 1 1"}, "the 'normal' block is required"),
    ({"coeff": "normal 20 100 100 0.05"}, "block 'normal' needs 5 numbers .* got 4"),
    ({"coeff": "normal 20 100 100 0.05 2e-4 tangential 20 1 1"}, "block 'tangential' needs 4 numbers .* got 3"),
    ({"coeff": "normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 abc"}, "block 'tangential' needs 4 numbers .* got 3 before 'abc"),
    ({"coeff": "normal 20 100 100 0.05 2e-4 sliding 20 5e-5 1 1"}, "unknown block 'sliding'"),
    ({"coeff": "normal 0 100 100 0.05 2e-4"}, "normal k1 must be > 0, got 0"),
    ({"coeff": "normal 20 -1 100 0.05 2e-4"}, "normal k2 must be > 0, got -1"),
    ({"coeff": "normal 200 100 100 0.05 2e-4"}, "normal k1 = 200 exceeds k2 = 100"),
    ({"coeff": "normal 20 100 100 0 2e-4"}, "normal phi_f must be > 0, got 0"),
    ({"coeff": "normal 20 100 100 0.05 -2e-4"}, "normal gamma_n must be >= 0, got -0.0002"),
    ({"coeff": "normal 20 100 -1 0.05 2e-4"}, "normal kc must be >= 0, got -1"),
    ({"coeff": "normal 20 100 100 0.05 2e-4 rolling 0 5e-5 0.1 0.1"}, "rolling stiffness must be > 0, got 0"),
    ({"coeff": "normal 20 100 100 0.05 2e-4 twisting 20 -1 0.1 0.1"}, "twisting viscosity must be >= 0, got -1"),
    ({"coeff": "normal 20 100 100 0.05 2e-4 tangential 20 5e-5 -1 -1"}, "tangential coefficients must be >= 0"),
    ({"coeff": "normal 20 100 100 0.05 2e-4 tangential 20 5e-5 0.5 1"}, "tangential dynamic coefficient 1 exceeds the static one 0.5"),
    ({"coeff": "normal 20 100 100 0.05 2e-4 pulloff -1e-4"}, "pulloff f0 must be >= 0, got -0.0001"),
    ({"coeff": "normal 20 100 100 0.05 2e-4 cutoff -1"}, "cutoff must be > 0, got -1"),
    ({"coeff": "normal 20 100 100 0.05 2e-4 cutoff"}, "block 'cutoff' needs 1 numbers"),
    ({"style_args": "0.1"}, "Illegal pair_style luding command: unexpected argument 0.1"),
    ({"style_args": "guard maybe"}, r"guard maybe \(expected error or warn\)"),
    ({"style_args": "spring_update first"}, r"spring_update first \(expected after or before\)"),
    ({"style_args": "spring_update"}, "pair_style luding spring_update"),
    ({"style_args": "coulomb total"}, r"coulomb total \(expected repulsive or net\)"),
    ({"vel": "no"}, "use comm_modify vel yes"),
    ({"dt": "1e-3"}, "timestep 0.001 makes the integration unstable: normal mode of types 1 1"),
]


@pytest.mark.parametrize("change, message", BAD, ids=[m[:40] for _, m in BAD])
def test_bad_input_is_refused(change, message):
    params = {"vel": "yes", "style_args": "", "coeff": "normal 20 100 100 0.05 2e-4", "dt": "2e-6"}
    params.update(change)
    lmp = new_lammps()
    with pytest.raises(Exception) as err:
        lmp.commands_string(TWO.format(**params))
    lmp.close()
    assert re.search(message, str(err.value)), str(err.value)


def test_atom_style_without_rotation_is_refused():
    lmp = new_lammps()
    with pytest.raises(Exception, match="requires atom attributes radius, rmass, omega and torque"):
        lmp.commands_string("""
            units lj
            atom_style atomic
            region box block 0 1 0 1 0 1
            create_box 1 box
            create_atoms 1 single 0.5 0.5 0.5
            mass 1 1
            pair_style luding
            pair_coeff * * normal 20 100 100 0.05 2e-4
            run 0""")
    lmp.close()


def test_changing_blocks_between_runs_resets_the_history(tmp_path):
    """A new set of blocks needs a new history layout: the pair says so and goes on."""
    # delta and delta_max (pair/local p1, p2) of every contact after a set-up that leaves the history
    # alone: given again unchanged the blocks keep it (unloaded contacts remember a deeper delta_max),
    # changed blocks clear it (every contact is on first loading again: delta_max = min(delta, delta*))
    # overlaps of 3e-5, below delta* = 3.4e-5: delta_max is not capped, so it tells memory from none
    deck = PACKING.format(newton="on", pair="luding", coeff=FULL, every=100).replace(
        "diameter 1.1e-3", "diameter 1.03e-3") + """
compute pl all pair/local p1 p2
run 100
run 0 post no
write_dump all local kept.txt c_pl[1] c_pl[2] modify format float %.17g
pair_coeff * * {same}
run 0 post no
write_dump all local same.txt c_pl[1] c_pl[2] modify format float %.17g
pair_coeff * * normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 1
run 0 post no
write_dump all local changed.txt c_pl[1] c_pl[2] modify format float %.17g
run 100
"""
    proc = run_lmp(deck.format(same=FULL), tmp_path)
    assert "WARNING: Pair luding: the blocks changed between runs (types 1 1: 'normal tangential', before" in proc.stdout
    read = lambda name: np.loadtxt(tmp_path / name, skiprows=9)  # noqa: E731
    kept, same, changed = read("kept.txt"), read("same.txt"), read("changed.txt")
    contact = kept[:, 0] > 0
    assert contact.sum() > 100 and np.any(kept[contact, 1] > kept[contact, 0] * (1 + 1e-6))
    assert np.array_equal(same, kept)
    touching = changed[:, 0] > 0
    dstar = 100 / 80 * 0.05 * 2 * (1.03e-3 / 4)   # k2/(k2 - k1) phi_f 2 a12
    np.testing.assert_allclose(changed[touching, 1], np.minimum(changed[touching, 0], dstar), rtol=1e-12)
    assert proc.stdout.count("Loop time") == 5


def test_user_cutoff_sets_the_neighbor_cutoff(tmp_path):
    """pair_coeff ... cutoff C makes room for particles that will grow (fix grow
    without numax): the neighbor list reaches C + skin."""
    deck = TWO.format(vel="yes", style_args="", coeff="normal 20 100 100 0.05 2e-4 cutoff 0.003",
                      dt="2e-6")
    proc = run_lmp(deck, tmp_path)
    assert "master list distance cutoff = 0.0031" in proc.stdout



TWO_TYPES = """
units lj
atom_style sphere
comm_modify vel yes
region box block 0 0.01 0 0.01 0 0.01
create_box 2 box
create_atoms 1 single 0.004 0.005 0.005
create_atoms 2 single 0.005 0.005 0.005
set atom * diameter 0.00101
set atom * density 2000
neighbor 1e-4 bin
pair_style luding
{coeffs}
compute pl all pair/local p1 p2 p3 p7
compute red all reduce max c_pl[1] c_pl[2] c_pl[3] inputs local
thermo_style custom step c_red[1] c_red[2] c_red[3]
fix 1 all nve/sphere
timestep 2e-6
run 0
"""


def test_unlike_types_mix_geometrically(lmp):
    """Types 1 and 2 given alone: the 1-2 contact uses geometric means
    (first loading f = k1 delta with k1 = sqrt(10 * 40))."""
    lmp.commands_string(TWO_TYPES.format(coeffs="pair_coeff 1 1 normal 10 100 0 0.05 0\n"
                                                "pair_coeff 2 2 normal 40 100 0 0.05 0"))
    delta, delta_max, f_n = (lmp.extract_compute("red", 0, 1)[k] for k in range(3))
    assert delta == pytest.approx(1e-5, rel=1e-9)
    assert delta_max == pytest.approx(1e-5, rel=1e-9)  # single() shows the history as it stands
    assert f_n == pytest.approx(20.0 * 1e-5, rel=1e-9)


@pytest.mark.parametrize("coeffs, message", [
    ("pair_coeff 1 1 normal 10 100 0 0.05 0\npair_coeff 2 2 normal 40 100 0 0.05 0 tangential 20 0 1 1",
     r"types 1 and 2 use different blocks \('normal' and 'normal tangential'\)"),
    ("pair_coeff 1 1 normal 10 100 0 0.05 0", "All pair coeffs are not set"),
])
def test_unlike_types_errors(coeffs, message):
    lmp = new_lammps()
    with pytest.raises(Exception, match=message):
        lmp.commands_string(TWO_TYPES.format(coeffs=coeffs))
    lmp.close()


def test_the_styles_register_their_citations(tmp_path):
    """As LAMMPS styles do: pair luding cites Luding 2008, fix grow the isotropic-compression paper."""
    import subprocess

    from lammps_helpers import _child_env

    (tmp_path / "in.cite").write_text(TWO.format(vel="yes", style_args="", coeff="normal 20 100 100 0.05 2e-4",
                                                 dt="2e-6").replace("run", "fix g all grow 1 numax 0.01\nrun")
                                    .replace("atom_style sphere", "atom_style sphere 1"))
    proc = subprocess.run(["lmp", "-in", "in.cite", "-log", "none", "-cite", "cite.txt"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=60, env=_child_env())
    assert proc.returncode == 0, proc.stdout[-2000:]
    cites = (tmp_path / "cite.txt").read_text()
    assert "title = {Cohesive, frictional powders: contact models for tension}" in cites
    assert "title = {Isotropic compression of cohesive-frictional particles with rolling resistance}" in cites
