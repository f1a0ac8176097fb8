"""Every keyword of pair_style luding, pair_coeff luding, fix grow, fix dt/contact and fix
wall/luding with a missing, negative, non-numeric and out-of-range value: each is refused with
a message that names the command, the keyword and the value (or warned about, where the input
is legal but most likely a mistake).  docs/bad_input.md lists the same cases for users."""

from __future__ import annotations

import math
import re

import pytest

from lammps_helpers import new_lammps, run_lmp

A, RHO = 5e-4, 2000.0
NORMAL = "normal 20 100 100 0.05 2e-4"
PAIR = f"pair_style luding\npair_coeff * * {NORMAL} tangential 20 5e-5 0.5 0.5"

SCENE = f"""
    units si
    atom_style sphere 1
    comm_modify vel yes
    boundary p p f
    region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box
    create_box 2 box
    create_atoms 1 single 0 0 0.001
    create_atoms 2 single 0.003 0 0.001
    set atom * diameter {2 * A} density {RHO}
    neighbor {0.5 * A} bin
    timestep 1e-6
    fix nve all nve/sphere
"""

# (what the case is, commands before, the command, the message it must earn)
REFUSED = [
    # pair_style luding
    ("pair_style: keyword without value", "", "pair_style luding guard",
     r"Illegal pair_style luding guard command: missing argument"),
    ("pair_style: unknown guard value", "", "pair_style luding guard maybe",
     r"guard maybe \(expected error or warn\)"),
    ("pair_style: numeric spring_update", "", "pair_style luding spring_update 1",
     r"spring_update 1 \(expected after or before\)"),
    ("pair_style: unknown coulomb value", "", "pair_style luding coulomb attractive",
     r"coulomb attractive \(expected repulsive or net\)"),
    ("pair_style: unknown keyword", "", "pair_style luding skin 0.1",
     r"unexpected argument skin"),
    # pair_coeff luding
    ("pair_coeff: no block", "pair_style luding", "pair_coeff * *",
     r"Illegal pair_coeff luding command: missing argument"),
    ("pair_coeff: normal missing", "pair_style luding", "pair_coeff * * tangential 20 5e-5 0.5 0.5",
     r"the 'normal' block is required"),
    ("pair_coeff: normal short", "pair_style luding", "pair_coeff * * normal 20 100 100",
     r"block 'normal' needs 5 numbers \(k1 k2 kc phi_f gamma_n\), got 3 before 'end of line'"),
    ("pair_coeff: normal non-numeric", "pair_style luding", "pair_coeff * * normal 20 stiff 100 0.05 2e-4",
     r"block 'normal' needs 5 numbers \(k1 k2 kc phi_f gamma_n\), got 1 before 'stiff'"),
    ("pair_coeff: k1 negative", "pair_style luding", "pair_coeff * * normal -20 100 100 0.05 2e-4",
     r"normal k1 must be > 0, got -20"),
    ("pair_coeff: k2 zero", "pair_style luding", "pair_coeff * * normal 20 0 100 0.05 2e-4",
     r"normal k2 must be > 0, got 0"),
    ("pair_coeff: k1 above k2", "pair_style luding", "pair_coeff * * normal 200 100 100 0.05 2e-4",
     r"normal k1 = 200 exceeds k2 = 100"),
    ("pair_coeff: kc negative", "pair_style luding", "pair_coeff * * normal 20 100 -1 0.05 2e-4",
     r"normal kc must be >= 0, got -1"),
    ("pair_coeff: phi_f negative", "pair_style luding", "pair_coeff * * normal 20 100 100 -0.05 2e-4",
     r"normal phi_f must be > 0, got -0.05"),
    ("pair_coeff: phi_f beyond the radius", "pair_style luding", "pair_coeff * * normal 20 100 100 1.5 2e-4",
     r"pair_coeff luding: normal phi_f 1.5 with k1 20 and k2 100 puts the plastic limit delta\*_max = "
     r"1.875 x 2 a12 beyond the particle radius of equal spheres; meaningful values are phi_f <= "
     r"\(1 - k1/k2\) x 1 = 0.8"),
    ("pair_coeff: gamma_n negative", "pair_style luding", "pair_coeff * * normal 20 100 100 0.05 -1",
     r"normal gamma_n must be >= 0, got -1"),
    ("pair_coeff: pulloff negative", "pair_style luding", f"pair_coeff * * {NORMAL} pulloff -1",
     r"pulloff f0 must be >= 0, got -1"),
    ("pair_coeff: pulloff missing", "pair_style luding", f"pair_coeff * * {NORMAL} pulloff",
     r"block 'pulloff' needs 1 numbers \(f0\), got 0"),
    ("pair_coeff: tangential k negative", "pair_style luding", f"pair_coeff * * {NORMAL} tangential -20 5e-5 0.5 0.5",
     r"tangential stiffness must be > 0, got -20"),
    ("pair_coeff: rolling gamma negative", "pair_style luding", f"pair_coeff * * {NORMAL} rolling 20 -1 0.1 0.1",
     r"rolling viscosity must be >= 0, got -1"),
    ("pair_coeff: twisting mu negative", "pair_style luding", f"pair_coeff * * {NORMAL} twisting 20 5e-5 -0.1 0.1",
     r"twisting coefficients must be >= 0, got static -0.1 dynamic 0.1"),
    ("pair_coeff: mu_d above mu_s", "pair_style luding", f"pair_coeff * * {NORMAL} tangential 20 5e-5 0.5 0.7",
     r"tangential dynamic coefficient 0.7 exceeds the static one 0.5"),
    ("pair_coeff: tangential non-numeric", "pair_style luding", f"pair_coeff * * {NORMAL} tangential 20 5e-5 half 0.5",
     r"block 'tangential' needs 4 numbers \(k gamma mu_s mu_d\), got 2 before 'half'"),
    ("pair_coeff: cutoff negative", "pair_style luding", f"pair_coeff * * {NORMAL} cutoff -1e-3",
     r"cutoff must be > 0, got -0.001"),
    ("pair_coeff: unknown block", "pair_style luding", f"pair_coeff * * {NORMAL} sticky 1",
     r"unknown block 'sticky'"),
    ("pair_coeff: type out of range", "pair_style luding", f"pair_coeff 1 3 {NORMAL}",
     r"Numeric index 3 is out of bounds \(1-2\)"),
    # fix grow
    ("fix grow: RATE missing", "", "fix g all grow", r"Illegal fix grow command: missing argument"),
    ("fix grow: RATE non-numeric", "", "fix g all grow fast", r"Fix grow: RATE expects a number, got 'fast'"),
    ("fix grow: RATE zero", "", "fix g all grow 0", r"RATE must be nonzero"),
    ("fix grow: numax non-numeric", "", "fix g all grow 0.2 numax dense", r"Fix grow: numax expects a number, got 'dense'"),
    ("fix grow: numax out of range", "", "fix g all grow 0.2 numax 1.2", r"numax 1.2 must lie in \(0, 1\)"),
    ("fix grow: numin negative", "", "fix g all grow -0.2 numin -0.1", r"numin -0.1 must lie in \(0, 1\)"),
    ("fix grow: every negative", "", "fix g all grow 0.2 every -3", r"every -3 must be a positive integer"),
    ("fix grow: every not an integer", "", "fix g all grow 0.2 every 1.5", r"Fix grow: every expects an integer, got '1.5'"),
    ("fix grow: keyword without value", "", "fix g all grow 0.2 every", r"Illegal fix grow every command: missing argument"),
    ("fix grow: numax in a walled box, no container", "", "fix g all grow 0.2 numax 0.5",
     r"Fix grow numax needs the particles' container: the volume fraction divides by the box volume, which is "
     r"the container only in a box periodic in x, y and z; in a box with walls give 'region ID', a closed region "
     r"the particles fill \(for example the block between the walls\)"),
    ("fix grow: region without a target", "", "fix g all grow 0.2 region can",
     r"Fix grow: region can needs numax or numin: the region is the container whose volume fraction they stop at"),
    ("fix grow: region missing", "", "fix g all grow 0.2 numax 0.5 region nowhere", r"Fix grow: region nowhere does not exist"),
    ("fix grow: region not closed", "region out block -0.005 0.005 -0.005 0.005 -0.005 0.005 side out units box",
     "fix g all grow 0.2 numax 0.5 region out",
     r"Fix grow: region out is not bounded \(side out, or a plane\): the container of a volume fraction must be closed"),
    ("fix grow: region moving", "variable zl equal 0.005+time\nregion lid block -0.01 0.01 -0.01 0.01 -0.01 v_zl units box",
     "fix g all grow 0.2 numax 0.5 region lid",
     r"Fix grow: region lid moves or changes its shape; the container of a volume fraction must stay put"),
    # fix dt/contact
    ("fix dt/contact: F missing", PAIR, "fix dt all dt/contact", r"Illegal fix dt/contact command: missing argument"),
    ("fix dt/contact: F non-numeric", PAIR, "fix dt all dt/contact many", r"Fix dt/contact: F expects a number, got 'many'"),
    ("fix dt/contact: F negative", PAIR, "fix dt all dt/contact -50", r"F = -50 is too small"),
    ("fix dt/contact: F too small", PAIR, "fix dt all dt/contact 5", r"F = 5 is too small"),
    ("fix dt/contact: every zero", PAIR, "fix dt all dt/contact 100 every 0", r"every 0 must be a positive integer"),
    ("fix dt/contact: every non-numeric", PAIR, "fix dt all dt/contact 100 every often",
     r"Fix dt/contact: every expects an integer, got 'often'"),
    ("fix dt/contact: max negative", PAIR, "fix dt all dt/contact 100 max -1", r"max -1 must be > 0"),
    ("fix dt/contact: max non-numeric", PAIR, "fix dt all dt/contact 100 max big", r"Fix dt/contact: max expects a number, got 'big'"),
    ("fix dt/contact: keyword without value", PAIR, "fix dt all dt/contact 100 max",
     r"Illegal fix dt/contact max command: missing argument"),
    # fix wall/luding
    ("fix wall/luding: nothing", "", "fix w all wall/luding", r"Illegal fix wall/luding command: missing argument"),
    ("fix wall/luding: no wall style", "", f"fix w all wall/luding {NORMAL}", r"a wall style is required"),
    ("fix wall/luding: blocks missing", "", "fix w all wall/luding zplane 0 NULL",
     r"expected the coefficient blocks \(normal \.\.\.\) or 'pair', got 'zplane'"),
    ("fix wall/luding: phi_f beyond the radius", "", "fix w all wall/luding normal 20 100 100 0.6 2e-4 zplane -0.01 NULL",
     r"fix wall/luding: normal phi_f 0.6 with k1 20 and k2 100 puts the plastic limit delta\*_max = "
     r"0.75 x 2 a12 beyond the particle radius against a wall; meaningful values are phi_f <= "
     r"\(1 - k1/k2\) x 0.5 = 0.4"),
    ("fix wall/luding: cutoff block", "", f"fix w all wall/luding {NORMAL} cutoff 1e-3 zplane -0.01 NULL",
     r"the cutoff block has no meaning for a wall"),
    ("fix wall/luding: plane bounds missing", "", f"fix w all wall/luding {NORMAL} zplane 0",
     r"Illegal fix wall/luding zplane command: missing argument"),
    ("fix wall/luding: plane bound non-numeric", "", f"fix w all wall/luding {NORMAL} zplane bottom NULL",
     r"fix wall/luding zplane: lo expects a number, got 'bottom'"),
    ("fix wall/luding: plane bounds swapped", "", f"fix w all wall/luding {NORMAL} zplane 0.01 -0.01",
     r"lo 0.01 must be below hi -0.01"),
    ("fix wall/luding: zcylinder radius negative", "boundary f f p", f"fix w all wall/luding {NORMAL} zcylinder -1e-3",
     r"zcylinder: radius must be > 0, got -0.001"),
    ("fix wall/luding: zcylinder radius non-numeric", "boundary f f p", f"fix w all wall/luding {NORMAL} zcylinder wide",
     r"fix wall/luding zcylinder: radius expects a number, got 'wide'"),
    ("fix wall/luding: wiggle period negative", "", f"fix w all wall/luding {NORMAL} zplane -0.01 NULL wiggle z 1e-4 -1",
     r"wiggle period must be > 0, got -1"),
    ("fix wall/luding: wiggle amplitude non-numeric", "", f"fix w all wall/luding {NORMAL} zplane -0.01 NULL wiggle z big 1",
     r"fix wall/luding wiggle: amplitude expects a number, got 'big'"),
    ("fix wall/luding: wiggle axis", "", f"fix w all wall/luding {NORMAL} zplane -0.01 NULL wiggle w 1e-4 1",
     r"wiggle direction must be x, y or z, got 'w'"),
    ("fix wall/luding: wiggle missing", "", f"fix w all wall/luding {NORMAL} zplane -0.01 NULL wiggle z 1e-4",
     r"Illegal fix wall/luding wiggle command: missing argument"),
    ("fix wall/luding: shear velocity non-numeric", "", f"fix w all wall/luding {NORMAL} zplane -0.01 NULL shear x fast",
     r"fix wall/luding shear: velocity expects a number, got 'fast'"),
    ("fix wall/luding: coulomb value", "", f"fix w all wall/luding {NORMAL} zplane -0.01 NULL coulomb sticky",
     r"coulomb sticky \(expected repulsive or net\)"),
    ("fix wall/luding: guard without value", "", f"fix w all wall/luding {NORMAL} zplane -0.01 NULL guard",
     r"Illegal fix wall/luding guard command: missing argument"),
    ("fix wall/luding: unknown keyword", "", f"fix w all wall/luding {NORMAL} zplane -0.01 NULL skin 1",
     r"unknown keyword 'skin'"),
    ("fix wall/luding: candidates value", "", f"fix w all wall/luding {NORMAL} zplane -0.01 NULL candidates 1",
     r"Illegal fix wall/luding command: candidates 1 \(expected yes or no\)"),
    ("fix wall/luding: unknown region", "", f"fix w all wall/luding {NORMAL} region nowhere",
     r"region nowhere does not exist"),
    # LAMMPS itself checks a region's motion variables when the region is defined
    ("region: move variable not equal-style", "variable dz atom z",
     "region lid plane 0 0 0.009 0 0 -1 move NULL NULL v_dz units box", r"Variable dz for region is not equal style"),
]

# refused when the run starts (init), not when the command is read
REFUSED_AT_RUN = [
    ("fix wall/luding pair: another pair style", "pair_style granular\npair_coeff * * hooke 100 0 tangential linear_nohistory 0 0 damping mass_velocity",
     "fix w all wall/luding pair zplane -0.01 NULL", r"fix wall/luding pair: needs pair_style luding"),
    ("fix wall/luding pair: a type's phi_f too deep for a wall", f"pair_style luding\npair_coeff 1 1 {NORMAL}\npair_coeff 1 2 {NORMAL}\npair_coeff 2 2 {NORMAL}",
     "group two type 2\nfix w two wall/luding pair zplane -0.01 NULL\npair_coeff 2 2 normal 20 100 100 0.5 2e-4",
     r"fix wall/luding pair \(type 2 2 of pair_style luding\): normal phi_f 0.5 with k1 20 and k2 100 "
     r"puts the plastic limit delta\*_max = 0.625 x 2 a12 beyond the particle radius against a wall"),
    ("fix wall/luding: plane variable not equal-style", "variable h atom z",
     f"fix w all wall/luding {NORMAL} zplane NULL v_h", r"fix wall/luding: variable h is not equal-style"),
    ("fix wall/luding: plane variable missing", "",
     f"fix w all wall/luding {NORMAL} zplane NULL v_nowhere", r"fix wall/luding: variable nowhere does not exist"),
    ("fix dt/contact: another pair style", "pair_style granular\npair_coeff * * hooke 100 0 tangential linear_nohistory 0 0 damping mass_velocity",
     "fix dt all dt/contact 100", r"Fix dt/contact requires pair_style luding"),
    # LAMMPS' own message for it ("Reverse comm fix variable not yet supported by CommTiled")
    # names neither the pair style nor the remedy
    ("pair_style: comm_style tiled with newton on", "newton on\ncomm_style tiled", PAIR,
     r"Pair luding with comm_style tiled requires newton off: LAMMPS' neighbor-history fix cannot send "
     r"contact histories back to their owners on a tiled domain"),
]


def deck(before: str, command: str, run: bool) -> str:
    scene = SCENE.replace("boundary p p f", before) if before.startswith("boundary") else SCENE + before
    return scene + "\n" + command + ("\nrun 1" if run else "")


def refusal(tmp_path, text: str) -> str:
    """LAMMPS' whole error message for a deck that must fail (the Python module cuts messages
    at 100 characters, so the executable runs it)."""
    out = run_lmp(text, tmp_path, check=False)
    assert out.returncode != 0, out.stdout[-2000:]
    errors = [line for line in (out.stdout + out.stderr).splitlines() if line.startswith("ERROR")]
    assert errors, out.stdout[-2000:]
    return errors[0]


@pytest.mark.parametrize("case, before, command, message", REFUSED, ids=[c[0] for c in REFUSED])
def test_refused_with_a_message(tmp_path, case, before, command, message):
    assert re.search(message, refusal(tmp_path, deck(before, command, run=False)))


@pytest.mark.parametrize("case, before, command, message", REFUSED_AT_RUN, ids=[c[0] for c in REFUSED_AT_RUN])
def test_refused_when_the_run_starts(tmp_path, case, before, command, message):
    # the command itself is accepted: the refusal comes at the run
    lmp = new_lammps()
    lmp.commands_string(deck(before, command, run=False))
    lmp.close()
    assert re.search(message, refusal(tmp_path, deck(before, command, run=True)))


def test_a_region_wall_with_nobody_on_its_side_is_warned_about(tmp_path):
    """`side out` where the scene means `in`: the wall touches nobody; the user is told."""
    deck = SCENE + f"""
        pair_style luding
        pair_coeff * * {NORMAL}
        region can cylinder z 0 0 0.008 INF INF side out units box
        fix w all wall/luding pair region can
        run 1
        region inside cylinder z 0 0 0.008 INF INF side in units box
        unfix w
        fix w all wall/luding pair region inside
        run 1
    """
    out = run_lmp(deck.replace("boundary p p f", "boundary f f p"), tmp_path).stdout
    warnings = re.findall(r"WARNING: Fix wall/luding: none of the 2 particles of group all is inside "
                          r"region (\w+) \(side (\w+)\)", out)
    assert warnings == [("can", "out")], out[-3000:]


def test_a_size_ratio_that_puts_the_plastic_limit_beyond_the_radius_is_warned_about(tmp_path):
    """phi_f = 0.7 with k1/k2 = 0.2 is legal between equal spheres (delta*_max = 0.875 a) but not
    between radii 1 and 3 (2 a12 / a_small = 1.5: 1.31 radii deep): warned, with the bound."""
    deck = SCENE + f"""
        set atom 2 diameter {6 * A}
        pair_style luding
        pair_coeff * * normal 20 100 100 0.7 2e-4
        run 0
        run 0
    """
    out = run_lmp(deck, tmp_path).stdout
    depth = 100 / 80 * 0.7
    reach = depth * 2 * 3 / 4
    found = re.findall(r"WARNING: Pair luding: the plastic limit of types (\d) (\d) \(phi_f 0.7\) lies "
                       r"([\d.]+) times the smaller radius deep between spheres of radii 0.0005 and "
                       r"0.0015: .* use phi_f <= ([\d.]+) for this size ratio", out)
    assert len(found) == 1, out[-3000:]   # once, not at every run
    assert found[0][:2] == ("1", "2")
    assert float(found[0][2]) == pytest.approx(reach, rel=5e-3)
    assert float(found[0][3]) == pytest.approx(0.7 / reach, rel=1e-3)
    # equal spheres with the same coefficients: nothing to say
    out = run_lmp(deck.replace(f"set atom 2 diameter {6 * A}", ""), tmp_path).stdout
    assert "plastic limit" not in out


def test_shrinking_particles_make_the_wall_recheck_its_time_step(tmp_path):
    """A wall's stable time step scales with sqrt(m): particles shrinking by fix grow (RATE < 0)
    make a step that was stable unstable during the run, and the wall's guard stops it there (not
    only the pair style's: here there is none)."""
    m = RHO * 4 / 3 * math.pi * A ** 3
    dt = 0.97 * 2 / math.sqrt(100 / m)    # 97 % of the undamped normal mode's limit against the wall
    deck = SCENE + f"""
        timestep {dt}
        fix w all wall/luding normal 100 100 0 0.05 0 zplane -0.01 NULL
        fix g all grow -20
        thermo 100
        run 2000
    """
    out = run_lmp(deck, tmp_path, check=False)
    text = out.stdout + out.stderr
    assert out.returncode != 0, text[-2000:]
    step = re.search(r"Fix wall/luding: timestep \S+ makes the integration unstable: normal mode of type "
                     r"\d against the wall", text)
    assert step, text[-2000:]
