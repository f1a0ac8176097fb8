"""fix grow: closed forms, exact stops, neighbor safety, ghosts, restarts, errors."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from grow_helpers import brute_force_contacts, gas_scene, read_dump, read_local_dump
from lammps_helpers import ROOT, _child_env, new_lammps, run_lmp

TIGHT = 1e-12
ELASTIC = "pair_style luding\npair_coeff * * normal 100 100 0 0.05 0"


def atoms(lmp) -> dict[str, np.ndarray]:
    """Owned atoms sorted by tag."""
    n = lmp.extract_setting("nlocal")
    tag = np.array(lmp.numpy.extract_atom("id", nelem=n))
    order = np.argsort(tag)
    out = {"id": tag[order]}
    for name in ("radius", "rmass"):
        out[name] = np.array(lmp.numpy.extract_atom(name, nelem=n))[order]
    x = np.array(lmp.numpy.extract_atom("x", nelem=n))
    out["x"] = x[order]
    return out


def box_volume(lmp) -> float:
    lo, hi = lmp.extract_box()[:2]
    return float(np.prod(np.array(hi) - np.array(lo)))


def nu_of(lmp) -> float:
    a = atoms(lmp)["radius"]
    return float(np.sum(4.0 / 3.0 * np.pi * a ** 3) / box_volume(lmp))


def relerr(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) / np.asarray(b) - 1.0)))


def vec(lmp, fix: str, i: int) -> float:
    return lmp.extract_fix(fix, 0, 1, i)


def steps_to(nu_target: float, nu0: float, rate: float, dt: float, every: int = 1) -> int:
    """Growth events needed to reach nu_target, times every."""
    return every * math.ceil(math.log(nu_target / nu0) / (3 * rate * dt * every))


# ---------------------------------------------------------------- closed forms

@pytest.mark.parametrize("every", [1, 3])
def test_closed_form_growth_dilute_gas(lmp, every):
    lmp.commands_string(gas_scene(vel=1e-9))
    lmp.command(f"fix g all grow 0.5 every {every}")
    lmp.command("run 0")
    a0, nu0 = atoms(lmp), nu_of(lmp)
    rho = a0["rmass"] / (4.0 / 3.0 * np.pi * a0["radius"] ** 3)
    assert len(set(np.round(rho))) == 2  # two materials: each keeps its own density
    steps = 3000
    lmp.command(f"run {steps}")
    t = steps * 1e-4
    a = atoms(lmp)
    assert relerr(a["radius"], a0["radius"] * np.exp(0.5 * t)) < TIGHT
    assert relerr(a["rmass"], a0["rmass"] * np.exp(1.5 * t)) < TIGHT
    assert relerr(a["rmass"] / (4.0 / 3.0 * np.pi * a["radius"] ** 3), rho) < TIGHT
    assert abs(nu_of(lmp) / (nu0 * np.exp(1.5 * t)) - 1) < TIGHT
    assert abs(vec(lmp, "g", 0) / nu_of(lmp) - 1) < TIGHT
    assert abs(vec(lmp, "g", 1) - (1 / nu_of(lmp) - 1)) < TIGHT * vec(lmp, "g", 1)
    assert abs(vec(lmp, "g", 2) / (2 * a["radius"].mean()) - 1) < TIGHT
    assert vec(lmp, "g", 3) == 1.0


def test_time_step_change_keeps_the_closed_form(lmp):
    lmp.commands_string(gas_scene(vel=1e-9))
    lmp.command("fix g all grow 0.5")
    lmp.command("run 0")
    a0 = atoms(lmp)
    lmp.command("run 1000")
    lmp.command("timestep 5e-5")
    lmp.command("run 1000")
    lmp.command("run 500 pre no post no")
    t = 1000 * 1e-4 + 1500 * 5e-5
    assert relerr(atoms(lmp)["radius"], a0["radius"] * np.exp(0.5 * t)) < TIGHT


def test_stops_exactly_at_numax(lmp):
    lmp.commands_string(gas_scene(vel=1e-9))
    lmp.command("run 0")
    nu0 = nu_of(lmp)
    numax = 2.7 * nu0
    k = steps_to(numax, nu0, 0.5, 1e-4)
    lmp.command(f"fix g all grow 0.5 numax {numax!r}")
    lmp.command(f"run {k - 1}")
    assert vec(lmp, "g", 3) == 1.0 and nu_of(lmp) < numax
    lmp.command("run 1")
    assert vec(lmp, "g", 3) == 0.0
    assert abs(nu_of(lmp) / numax - 1) < TIGHT
    assert abs(vec(lmp, "g", 0) / numax - 1) < TIGHT
    before = atoms(lmp)
    lmp.command("run 200")
    after = atoms(lmp)
    assert np.array_equal(before["radius"], after["radius"])
    assert np.array_equal(before["rmass"], after["rmass"])


def test_unloads_exactly_to_numin(lmp):
    lmp.commands_string(gas_scene(vel=1e-9))
    lmp.command("run 0")
    nu0 = nu_of(lmp)
    numin = nu0 / 1.9
    k = steps_to(numin, nu0, -0.5, 1e-4)
    lmp.command(f"fix g all grow -0.5 numin {numin!r}")
    lmp.command(f"run {k - 1}")
    assert vec(lmp, "g", 3) == 1.0 and nu_of(lmp) > numin
    lmp.command("run 5")
    assert vec(lmp, "g", 3) == 0.0
    assert abs(nu_of(lmp) / numin - 1) < TIGHT


def test_run_start_stop_matches_one_run():
    results = []
    for runs in (["run 3000"], ["run 1000 start 0 stop 3000"] * 3, ["run 1500 pre no post no"] * 2):
        lmp = new_lammps()
        lmp.commands_string(gas_scene(vel=1e-8))
        lmp.command("fix g all grow 0.5")
        for r in runs:
            lmp.command(r)
        results.append(atoms(lmp))
        lmp.close()
    for r in results[1:]:
        assert relerr(r["radius"], results[0]["radius"]) < TIGHT
        assert relerr(r["rmass"], results[0]["rmass"]) < TIGHT


def test_restart_keeps_densities_and_state(tmp_path):
    restart = tmp_path / "grow.restart"
    ref = new_lammps()
    ref.commands_string(gas_scene(vel=1e-8))
    ref.command("fix g all grow 0.5")
    ref.command("run 2000")
    ref.command(f"write_restart {restart}")
    ref.command("run 1000")
    expected = atoms(ref)
    ref.close()

    lmp = new_lammps()
    lmp.command(f"read_restart {restart}")
    lmp.command("neighbor 2e-4 bin")
    lmp.command("timestep 1e-4")
    # a changed density must not matter: the fix takes its own from the restart
    lmp.command("set group all density 1000")
    lmp.command("fix nve all nve/sphere")
    lmp.command("fix g all grow 0.5")
    lmp.command("run 1000")
    got = atoms(lmp)
    lmp.close()
    assert np.array_equal(got["id"], expected["id"])
    assert relerr(got["radius"], expected["radius"]) < TIGHT
    assert relerr(got["rmass"], expected["rmass"]) < TIGHT


def test_restart_after_numax_stays_stopped(tmp_path):
    restart = tmp_path / "stopped.restart"
    lmp = new_lammps()
    lmp.commands_string(gas_scene(vel=1e-9))
    lmp.command("run 0")
    numax = 1.5 * nu_of(lmp)
    lmp.command(f"fix g all grow 0.5 numax {numax!r}")
    lmp.command("run 4000")
    assert vec(lmp, "g", 3) == 0.0
    # a second fix shrinks the packing below numax: only the saved state keeps g from growing back
    lmp.command(f"fix s all grow -0.5 numin {0.99 * numax!r}")
    lmp.command("run 200")
    lmp.command("unfix s")
    assert nu_of(lmp) == pytest.approx(0.99 * numax, rel=1e-9)
    before = atoms(lmp)
    lmp.command(f"write_restart {restart}")
    lmp.close()
    lmp = new_lammps()
    lmp.command(f"read_restart {restart}")
    lmp.command("neighbor 2e-4 bin")
    lmp.command("fix nve all nve/sphere")
    lmp.command(f"fix g all grow 0.5 numax {numax!r}")
    lmp.command("run 500")
    assert vec(lmp, "g", 3) == 0.0
    assert relerr(atoms(lmp)["radius"], before["radius"]) < 1e-15
    assert nu_of(lmp) == pytest.approx(0.99 * numax, rel=1e-9)
    lmp.close()


def test_extract_radius_sizes_the_pair_cutoff(tmp_path):
    """With numax the pair cutoff covers the final radius (fix grow's
    extract("radius")): growth by 7x in volume runs without the fix's cutoff
    error, and the neighbor cutoff is 2 a_final + skin."""
    nu0 = 64 * 4 / 3 * math.pi * 1.5e-3 ** 3 / 0.04 ** 3
    deck = gas_scene(n_side=4, spacing=0.01, radius=1.5e-3, pair=ELASTIC, polydisperse=False) + textwrap.dedent(f"""
        fix g all grow 5 numax {7 * nu0!r}
        thermo_style custom step f_g[1] f_g[4]
        run {steps_to(7 * nu0, nu0, 5, 1e-4) + 2}
        print "FINAL $(f_g[1]:%.17g) $(f_g[4]) {7 * nu0!r}"
        """)
    run_lmp(deck, tmp_path)
    log = (tmp_path / "log.lammps").read_text()
    cutoffs = [float(line.split("=")[1]) for line in log.splitlines() if "master list distance cutoff" in line]
    a_final = 1.5e-3 * 7 ** (1 / 3)
    assert cutoffs == [pytest.approx(2 * a_final + 2e-4, rel=1e-7)]  # the log prints 8 digits
    final = [line.split()[1:] for line in log.splitlines() if line.startswith("FINAL")][-1]
    assert float(final[0]) == pytest.approx(float(final[2]), rel=1e-12) and float(final[1]) == 0.0


def test_outgrowing_the_cutoff_without_numax_is_an_error(lmp):
    lmp.commands_string(gas_scene(n_side=4, spacing=0.01, radius=1.5e-3, pair=ELASTIC))
    lmp.command("fix g all grow 5")
    with pytest.raises(Exception, match="is beyond the pair cutoff"):
        lmp.command("run 3000")


# ---------------------------------------------------------------- neighbor safety

SAFETY_DECK = """
{scene}
neigh_modify delay 0 every 1000 check no
fix g all grow 10 numax {numax}
compute pl all pair/local p1
dump atoms all custom 100 atoms.dump id x y z radius
dump_modify atoms format float %.17g sort id
dump contacts all local 100 contacts.dump c_pl
dump_modify contacts format float %.17g
thermo 500
run {steps}
"""


def safety_run(tmp_path, np_):
    scene = gas_scene(n_side=6, spacing=0.01, radius=2.5e-3, pair=ELASTIC, vel=2e-7)
    scene = scene.replace("timestep 1e-4", "timestep 2e-5")
    nu0 = 216 * 4 / 3 * math.pi * (2.5e-3) ** 3 / 0.06 ** 3  # about; radii are random
    # numax is not reached: the whole run grows (once growth has stopped, motion
    # alone is the user's business again, as with any `check no` run)
    run_lmp(SAFETY_DECK.format(scene=scene, numax=0.6, steps=3000), tmp_path, np=np_)
    frames = read_dump(tmp_path / "atoms.dump")
    contacts = read_local_dump(tmp_path / "contacts.dump")
    counts = []
    for fr in frames:
        x = np.stack([fr["x"], fr["y"], fr["z"]], axis=1)
        brute = brute_force_contacts(x, fr["radius"], fr["box"])
        listed = int(np.count_nonzero(contacts[fr["step"]][:, 0] > 0))
        counts.append((fr["step"], brute, listed))
    builds = int((tmp_path / "log.lammps").read_text().split("Neighbor list builds =")[1].split()[0])
    # the scene really grew for the whole run: nu follows exp(3 g_r t) from the first dump to the last
    nu = [np.sum(4 / 3 * np.pi * fr["radius"] ** 3) / np.prod(fr["box"]) for fr in (frames[0], frames[-1])]
    t = (frames[-1]["step"] - frames[0]["step"]) * 2e-5
    assert nu[1] / nu[0] == pytest.approx(math.exp(3 * 10 * t), rel=1e-9) and nu0 < 0.6
    return counts, builds


@pytest.mark.parametrize("np_", [1, 2])
def test_no_contact_missed_with_lazy_neighbor_lists(tmp_path, np_):
    counts, builds = safety_run(tmp_path, np_)
    missed = [(s, b, l) for s, b, l in counts if b != l]
    assert not missed, f"contacts missed (step, brute force, pair list): {missed}"
    # the scene must really form new contacts, and the fix must not just rebuild every step
    assert counts[-1][1] > 100 and counts[0][1] < counts[-1][1] / 5
    assert 5 < builds < 1000


# Two spheres head-on, not in the list at the build (gap 1.5 skins), the list never rebuilt but
# when fix grow asks (check no, every 1e8): each step's overlap from the positions against the
# pair's force (elastic law: a force exactly when they overlap).  Motion-led (each at 0.3, three
# times the deck's disordering rms) and growth-led (g_r = 100); with numax sizing the cutoff, and
# without, where a larger sphere of type 2 sets it.  With the rule relaxed from skin/2 to skin (or
# further) the contact is first seen steps after it began.
HEADON = """
units lj
atom_style sphere 1
atom_modify map array
boundary p p p
comm_modify vel yes
region box block 0 0.01 0 0.01 0 0.01 units box
create_box 2 box
create_atoms 1 single $(0.005-5e-4-1.5e-4) 0.005 0.005 units box
create_atoms 1 single $(0.005+5e-4+1.5e-4) 0.005 0.005 units box
create_atoms 2 single 0.001 0.001 0.001 units box
set type 1 diameter 1e-3 density 2000
set type 2 diameter {d2} density 2000
group g1 type 1
{pair}
neighbor 2e-4 bin
neigh_modify delay 0 every 100000000 check no
timestep 2e-6
set atom 1 vx {v}
set atom 2 vx -{v}
fix nve g1 nve/sphere
fix g g1 grow {gr} {numax}
variable rad atom radius
compute rmax g1 reduce max v_rad
variable delta equal 2*c_rmax-(x[2]-x[1])
fix out all print 1 "HEADON $(step) $(v_delta:%.17g) $(fx[1]:%.17g)" screen no file headon.txt
run 3000
"""


@pytest.mark.parametrize("np_", [1, 2])
@pytest.mark.parametrize("numax, d2", [("numax 0.0066", 1e-3), ("", 4e-3)], ids=["numax", "no-numax"])
@pytest.mark.parametrize("v, gr", [(0.3, 2), (0.05, 100)], ids=["motion", "growth"])
def test_a_head_on_contact_is_seen_on_the_step_it_starts(tmp_path, np_, numax, d2, v, gr):
    proc = run_lmp(HEADON.format(pair=ELASTIC, d2=d2, v=v, gr=gr, numax=numax), tmp_path, np=np_)
    rows = np.array([[float(x) for x in line.split()[1:]] for line in
                     (tmp_path / "headon.txt").read_text().splitlines() if line.startswith("HEADON")])
    step, delta, fx = rows.T
    touching = delta > 0
    assert touching.sum() > 20, "the spheres never met: the scene tests nothing"
    # the overlap starts on the very step the pair first pushes, and never without it
    assert step[np.argmax(touching)] == step[np.argmax(fx != 0)]
    assert np.all(fx[touching] < 0), f"contact missed at steps {step[touching & (fx >= 0)][:5]}"
    builds = int(proc.stdout.split("Neighbor list builds =")[1].split()[0])
    assert 3 <= builds < 100   # rebuilt on demand, not every step


# ---------------------------------------------------------------- ghosts under MPI

GHOST_SCRIPT = """
import json, sys
import numpy as np
from lammps_helpers import new_lammps
from grow_helpers import gas_scene
lmp = new_lammps()
scene = gas_scene(n_side=6, spacing=0.01, radius=2.5e-3, pair={pair!r}, vel=2e-7, dynamic={dynamic})
lmp.commands_string(scene.replace("timestep 1e-4", "timestep 2e-5"))
lmp.command("fix g all grow 10 numax 0.3")
lmp.command("run 777")
me = lmp.extract_setting("world_rank")
n = lmp.extract_setting("nlocal") + lmp.extract_setting("nghost")
nlocal = lmp.extract_setting("nlocal")
tag = np.array(lmp.numpy.extract_atom("id", nelem=n)).tolist()
rad = np.array(lmp.numpy.extract_atom("radius", nelem=n)).tolist()
mass = np.array(lmp.numpy.extract_atom("rmass", nelem=n)).tolist()
with open("rank%d.json" % me, "w") as fh:
    json.dump(dict(nlocal=nlocal, tag=tag, radius=rad, rmass=mass), fh)
lmp.close()
lmp.finalize()  # MPI_Finalize: mpirun calls an exit without it abnormal
"""


@pytest.mark.parametrize("dynamic", [True, False])
def test_ghost_radii_and_masses_follow_their_owners_under_mpi(tmp_path, dynamic):
    """On 2 ranks every ghost atom has its owner's radius and mass after a growing run: the
    contacts across the ranks see the grown particles.  An atom style whose ghosts keep their
    first sizes (sphere 0) is refused instead."""
    script = tmp_path / "ghosts.py"
    script.write_text(GHOST_SCRIPT.format(pair=ELASTIC, dynamic=dynamic))
    env = {**_child_env(), "PYTHONPATH": str(ROOT / "tests")}   # the script imports the tests' helpers
    proc = subprocess.run(["mpirun", "-np", "2", sys.executable, str(script)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300, env=env)
    if not dynamic and proc.returncode != 0:
        assert "requires atom_style sphere 1" in proc.stdout + proc.stderr, proc.stderr[-2000:]
        return
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    ranks = [json.loads((tmp_path / f"rank{r}.json").read_text()) for r in range(2)]
    owner = {}
    for d in ranks:
        for i in range(d["nlocal"]):
            owner[d["tag"][i]] = (d["radius"][i], d["rmass"][i])
    assert len(owner) == 216
    nghost = 0
    for d in ranks:
        for i in range(d["nlocal"], len(d["tag"])):
            nghost += 1
            assert (d["radius"][i], d["rmass"][i]) == owner[d["tag"][i]], f"ghost of atom {d['tag'][i]}"
    assert nghost > 100
    start = 2.5e-3 * 0.6  # smallest possible start radius: everything grew
    assert min(r for r, _ in owner.values()) > start


# ---------------------------------------------------------------- errors

ERRORS = [
    ("fix g all grow 0", "RATE must be nonzero"),
    ("fix g all grow 0.0 numax 0.5", "RATE must be nonzero"),
    ("fix g all grow 0.2 numax 1.2", "numax 1.2 must lie in \\(0, 1\\)"),
    ("fix g all grow 0.2 numax 0", "numax 0 must lie in \\(0, 1\\)"),
    ("fix g all grow -0.2 numin 1", "numin 1 must lie in \\(0, 1\\)"),
    ("fix g all grow -0.2 numax 0.5", "numax needs a positive RATE"),
    ("fix g all grow 0.2 numin 0.5", "numin needs a negative RATE"),
    ("fix g all grow 0.2 numax 0.5 numin 0.1", "not both"),
    ("fix g all grow 0.2 every 0", "every 0 must be a positive integer"),
    ("fix g all grow 0.2 speed 3", "unknown keyword speed"),
    ("fix g all grow 0.2 numax", "Illegal fix grow numax command: missing argument"),
]


@pytest.mark.parametrize("command,message", ERRORS)
def test_bad_arguments(lmp, command, message):
    lmp.commands_string(gas_scene())
    with pytest.raises(Exception, match=message):
        lmp.command(command)


def test_atom_style_without_radius(lmp):
    lmp.commands_string("units lj\natom_style atomic\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n")
    with pytest.raises(Exception, match="requires atom attributes radius and rmass"):
        lmp.command("fix g all grow 0.2")


def test_static_radius_atom_style(lmp):
    lmp.commands_string(gas_scene(dynamic=False))
    with pytest.raises(Exception, match="requires atom_style sphere 1"):
        lmp.command("fix g all grow 0.2 numax 0.5")


def test_non_periodic_box_with_target(lmp):
    scene = gas_scene().replace("boundary p p p", "boundary p p f")
    lmp.commands_string(scene)
    with pytest.raises(Exception, match="Fix grow numax needs the particles' container: the volume fraction divides"):
        lmp.command("fix g all grow 0.2 numax 0.5")
    # without a target nu is not needed: growth in a walled box is allowed
    lmp.command("fix g all grow 0.2")


H_CAN = 0.0065   # the walled box of the container tests: the lattice spheres, floor 0, lid at H_CAN


def container_scene(region: str, numax: float, steps: int) -> str:
    """The lattice spheres (tests/grow_helpers.py) shrunk to 85 % of their radius in a box periodic
    in x and y between a floor and a lid of fix wall/luding, grown at g_r = 50 towards numax
    measured in `region` (no pair cutoff given: fix grow sizes it from the region)."""
    return f"""
        units lj
        atom_style sphere 1
        atom_modify map array
        boundary p p f
        newton off
        comm_modify vel yes
        read_data spheres.data
        change_box all z final 0 {H_CAN} units box
        variable d atom 1.7*radius
        set group all diameter v_d
        set group all density 2000
        {region}
        pair_style luding spring_update before
        pair_coeff * * normal 100 100 0 0.05 2e-4 tangential 20 5e-5 0.5 0.5
        neighbor 2e-4 bin
        neigh_modify delay 0 every 1 check yes
        fix nve all nve/sphere
        fix floor all wall/luding pair zplane 0 NULL
        fix lid all wall/luding pair zplane NULL {H_CAN}
        fix grow all grow 50 numax {numax} region can
        timestep 2e-6
        thermo_style custom step f_grow[1] f_grow[4]
        thermo_modify format float %.15g
        thermo 500
        run {steps}
        print "FINAL $(f_grow[1]:%.17g) $(f_grow[4])"
        write_dump all custom final.dump id radius modify sort id format float %.17g
    """


def test_growth_in_a_walled_box_stops_at_numax_in_its_container(tmp_path):
    """A block between the walls as the container: the growth stops exactly at numax of the
    spheres' volume over the block's (checked from the dumped radii), with the pair's cutoff
    sized for the final radius from it (no cutoff error on the way), on 1 and 2 ranks alike."""
    from grow_helpers import LATTICE_BOX, lattice_spheres

    region = f"region can block 0 {LATTICE_BOX!r} 0 {LATTICE_BOX!r} 0 {H_CAN} units box"
    finals = []
    for ranks in (1, 2):
        d = tmp_path / f"np{ranks}"
        d.mkdir()
        lattice_spheres(d / "spheres.data")
        run_lmp(container_scene(region, 0.45, 1500), d, np=ranks)
        final = [line.split()[1:] for line in (d / "log.lammps").read_text().splitlines() if line.startswith("FINAL")][-1]
        assert float(final[0]) == pytest.approx(0.45, rel=1e-12) and float(final[1]) == 0.0   # stopped there
        radii = np.loadtxt(d / "final.dump", skiprows=9)[:, 1]
        nu = np.sum(4 / 3 * math.pi * radii ** 3) / (LATTICE_BOX ** 2 * H_CAN)
        assert nu == pytest.approx(0.45, rel=1e-12)
        finals.append(radii)
    np.testing.assert_allclose(finals[1], finals[0], rtol=1e-14)


def test_without_a_container_the_walled_growth_names_its_remedies(tmp_path):
    """The same scene grown without numax: the pair's cutoff is the initial radii's, and the
    growth stops with the error that names what a walled box can take (numax with a region, or
    a pair cutoff), not only numax."""
    from grow_helpers import lattice_spheres

    lattice_spheres(tmp_path / "spheres.data")
    deck = container_scene("", 0.45, 4000).replace("fix grow all grow 50 numax 0.45 region can", "fix grow all grow 50")
    proc = run_lmp(deck, tmp_path, check=False)
    assert proc.returncode != 0
    assert re.search(r"ERROR: Fix grow: radius .* is beyond the pair cutoff .* give numax with 'region ID' \(the "
                     r"particles' container\) so that the pair style sizes its cutoff for the final radius, or a "
                     r"cutoff \('pair_coeff ... cutoff C'\)", proc.stdout), proc.stdout[-1500:]


def test_a_cylinder_container_is_measured(tmp_path):
    """A z cylinder as the container: the volume fraction at the start is the spheres' volume over
    pi r^2 h, its volume counted on fix grow's grid to 3e-4 (measured 7.5e-5; an integer count, the same
    on every CPU)."""
    from grow_helpers import LATTICE_BOX, lattice_spheres

    r = 0.4 * LATTICE_BOX
    c = LATTICE_BOX / 2
    lattice_spheres(tmp_path / "spheres.data")
    run_lmp(container_scene(f"region can cylinder z {c!r} {c!r} {r!r} 0 {H_CAN} units box", 0.9, 0), tmp_path)
    final = [line.split()[1:] for line in (tmp_path / "log.lammps").read_text().splitlines() if line.startswith("FINAL")][-1]
    radii = np.loadtxt(tmp_path / "final.dump", skiprows=9)[:, 1]
    exact = np.sum(4 / 3 * math.pi * radii ** 3) / (math.pi * r ** 2 * H_CAN)
    assert float(final[0]) == pytest.approx(exact, rel=3e-4) and float(final[0]) != pytest.approx(exact, rel=1e-12)
