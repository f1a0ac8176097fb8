"""The compression drivers of inputs/in.compress (-var drive grow|box): the box driver's
nu(t), its exact stop at the targets, its fixed particles, MPI, and bad knob values."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from grow_helpers import read_dump
from lammps_helpers import ROOT, assert_contacts_agree, run_compress
from luding_analysis.io.logs import read_log

A0, SPACING, NUMAX = 5e-4, 0.025 / 12, 0.75
NU0 = 4 / 3 * math.pi * A0 ** 3 / SPACING ** 3
A_F = A0 * (NUMAX / NU0) ** (1 / 3)   # the growth path's final radius
BOX = ["-var", "drive", "box", "-var", "N", "6", "-var", "gr", "2", "-var", "mu", "0.01", "-var", "dtF", "25",
       "-var", "spring", "before", "-var", "rsteps", "0"]




@pytest.fixture(scope="module")
def box_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("box")
    run_compress(out, *BOX, "-var", "unload", "0.5")
    return out


def test_box_compresses_as_growth_does_and_stops_exactly(box_run):
    """nu(t) = nu_0 exp(3 g_r (t - t_dis)) to print precision while the box shrinks, the largest
    nu is numax exactly, reached without overshoot, and unloading ends at its target exactly."""
    rows = read_log(box_run / "log.lammps").concatenated(["Time", "nu", "grow", "p"])
    t, nu, grow = rows["Time"], rows["nu"], rows["grow"]
    load = grow == 1
    np.testing.assert_allclose(nu[load], NU0 * np.exp(3 * 2 * (t[load] - 0.1)), rtol=1e-8)
    top = int(np.argmax(nu))
    assert nu[top] == pytest.approx(NUMAX, rel=1e-12) and np.all(np.diff(nu[:top + 1]) >= 0)
    assert nu[-1] == pytest.approx(0.5, rel=1e-12) and (grow == -1).sum() > 50
    assert rows["p"][top] > 100    # an adhesive, frictional packing carries load at numax


def test_box_particles_keep_the_final_size_and_mass(box_run):
    """The box path's spheres have the growth path's final radius from the start of compression
    (the gas scaled by a_f/a_0) to the end, at the material density."""
    for name in ("dump.load_nu0.500.lammpstrj", "dump.load_numax.lammpstrj"):
        frame = read_dump(box_run / name)[0]
        np.testing.assert_allclose(frame["radius"], A_F, rtol=1e-12)
        n = len(frame["radius"])
        nu = n * 4 / 3 * math.pi * A_F ** 3 / np.prod(frame["box"])
        assert nu == pytest.approx(0.75 if "numax" in name else 0.5, rel=1e-3 if "numax" not in name else 1e-10)
    log = (box_run / "log.lammps").read_text()
    assert "fix box all deform 1 x trate -2 y trate -2 z trate -2 remap x" in log
    assert not re.search(r"^fix\s+grow\s+all\s+grow", log, re.M)   # no growth in the box path


def atoms(lmp) -> dict:
    """The local atoms' state by id (one rank)."""
    n = lmp.extract_global("nlocal")
    order = np.argsort(lmp.numpy.extract_atom("id")[:n])
    return {name: np.array(lmp.numpy.extract_atom(name)[:n], dtype=float)[order]
            for name in ("x", "v", "omega", "radius", "rmass")}


def test_box_start_is_the_gas_in_units_of_the_final_size(lmp):
    """drive_box.in's start phase carries the gas made at a_0 to the final radius a_f: positions
    (about the box centre) and velocities times s = a_f/a_0, radii a_f, masses at the material
    density (s^3 times), angular velocities unchanged; so every dimensionless quantity of the gas
    (nu, the Mach-like v dt/a, the rotation) is the same."""
    n, spacing, a0, numax, rho = 4, SPACING, A0, NUMAX, 2000.0
    L = n * spacing
    lmp.commands_string(f"""
        units si
        atom_style sphere
        boundary p p p
        region box block 0 {L} 0 {L} 0 {L} units box
        create_box 1 box
        lattice sc {spacing} origin 0.5 0.5 0.5
        create_atoms 1 box
        displace_atoms all random {0.1 * spacing} {0.1 * spacing} {0.1 * spacing} 9 units box
        set type 1 diameter {2 * a0} density {rho}
        velocity all create 1e-3 5 dist gaussian mom yes rot no
        variable wx atom 100*(random(-1,1,3))
        set type 1 omega v_wx -50 25
        variable a0 equal {a0}
        variable numax equal {numax}
        variable spacing equal {spacing}
        variable N equal {n}
        variable rho equal {rho}
        variable phase string start
    """)
    gas = atoms(lmp)
    assert len(gas["radius"]) == n ** 3
    lmp.command(f"include {ROOT / 'inputs' / 'drive_box.in'}")
    scaled = atoms(lmp)
    s = A_F / A0
    centre = L / 2
    np.testing.assert_allclose(scaled["x"], centre + s * (gas["x"] - centre), rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(scaled["v"], s * gas["v"], rtol=1e-13, atol=0)
    np.testing.assert_allclose(scaled["radius"], A_F, rtol=1e-13)
    np.testing.assert_allclose(scaled["rmass"], rho * 4 / 3 * math.pi * A_F ** 3, rtol=1e-13)
    np.testing.assert_allclose(scaled["rmass"], s ** 3 * gas["rmass"], rtol=1e-12)
    np.testing.assert_array_equal(scaled["omega"], gas["omega"])
    box = lmp.extract_box()
    np.testing.assert_allclose(np.array(box[1]) - np.array(box[0]), s * L, rtol=1e-13)


def test_box_on_two_ranks_is_the_serial_run(tmp_path, box_run):
    """From one dense state (the box run's restart at nu = 0.5), a few hundred steps on 1 and on
    2 MPI ranks give the same pressure to 1e-8 and the same contact count (but for one at the edge
    of touching: CONTACT_SLACK)."""
    start = box_run / "restart.load_nu0.500"
    lines = {}
    for np_ in (1, 2):
        out = tmp_path / f"np{np_}"
        slow = [v if v != "2" else "0.2" for v in BOX]   # g_r = 0.2: about 300 steps to nu = 0.503
        run_compress(out, *slow, "-var", "gas", "start", "-var", "gasfile", str(start), "-var", "stopnu", "0.503",
                 "-var", "dumpnu", "0.9", np_=np_)
        rows = read_log(out / "log.lammps").concatenated(["Step", "nu", "p", "Ncontact"])
        lines[np_] = rows
        assert rows["Step"][-1] - rows["Step"][0] > 200
    a, b = lines[1], lines[2]
    assert np.array_equal(a["Step"], b["Step"])
    np.testing.assert_allclose(b["p"], a["p"], rtol=1e-8)
    assert_contacts_agree(b["Ncontact"], a["Ncontact"], slack=1)   # Ncontact: one per contact


@pytest.mark.parametrize("knobs, message", [
    (["-var", "drive", "piston"], "unknown drive piston (-var drive grow|box|stress)"),
    (["-var", "model", "hertz"], "unknown model hertz (-var model luding|granular)"),
    (["-var", "drive", "box", "-var", "model", "granular"], "-var drive box needs -var model luding"),
])
def test_an_unknown_driver_or_model_stops_by_name(tmp_path, knobs, message):
    proc = run_compress(tmp_path, "-var", "N", "4", *knobs, check=False)
    assert proc.returncode != 0
    assert message in proc.stdout + proc.stderr + (tmp_path / "log.lammps").read_text()


STRESS = ["-var", "drive", "stress", "-var", "N", "6", "-var", "gr", "2", "-var", "mu", "0.01", "-var", "dtF", "25",
          "-var", "spring", "before", "-var", "rsteps", "0"]


def test_stress_holds_each_target_and_writes_one_point_per_hold(tmp_path):
    """The servo reaches every target (loading and unloading) within the hold tolerance, the
    state is quasi-static there, and nu approaches a loading target from below (no overshoot
    beyond 1e-3 relative) and an unloading one from above."""
    targets = [20, 100, 500, 100]
    run_compress(tmp_path, *STRESS, "-var", "stargets", " ".join(map(str, targets)))
    pts = np.genfromtxt(tmp_path / "stress_points.csv", delimiter=",", names=True)
    assert pts["target"].tolist() == targets
    assert np.all(np.abs(pts["p"] / pts["target"] - 1) < 0.01) and np.all(pts["Ek_Ep"] < 0.01)
    assert np.all(np.diff(pts["nu"][:3]) > 0) and pts["nu"][3] < pts["nu"][2]
    rows = read_log(tmp_path / "log.lammps").concatenated(["Time", "nu", "grow"])
    t0 = 0.1
    for k, held in enumerate(pts):
        # the hold's lines (the first is the state the previous target left: skipped; held_time
        # is printed to 6 digits)
        seg = np.flatnonzero((rows["Time"] > t0) & (rows["Time"] <= t0 + held["held_time"] * (1 + 1e-5)))[1:]
        if k < 3:
            assert rows["nu"][seg].max() <= held["nu"] * (1 + 1e-3), k
            assert np.all(rows["grow"][seg] == 1)
        else:
            assert rows["nu"][seg].min() >= held["nu"] * (1 - 1e-3) and np.all(rows["grow"][seg] == -1)
        t0 += held["held_time"]
    assert len(list(tmp_path.glob("dump.stress_*.lammpstrj"))) == len(targets)


@pytest.mark.parametrize("knobs, message", [
    (["-var", "stargets", "20 -5"], "stress target -5 is not a positive pressure"),
    (["-var", "stargets", "20", "-var", "smaxhold", "1", "-var", "sptol", "1e-9"],
     "stress target 20 not held within 1 checks"),
])
def test_stress_refuses_bad_targets_and_reports_a_target_not_held(tmp_path, knobs, message):
    proc = run_compress(tmp_path, *STRESS, *knobs, check=False)
    assert proc.returncode != 0
    assert message in proc.stdout + proc.stderr + (tmp_path / "log.lammps").read_text()


def test_tension_after_consolidation_needs_adhesion(tmp_path):
    """Consolidated at p_c = 500 by the stress servo, unloaded to p = 1 and pulled along z: the
    adhesive packing (Table 2) carries a tensile stress of several per cent of p_c; without
    adhesion (k_c = 0) it carries none (sigma_t below 0.5 % of p_c) and is pulled to tmax."""
    from luding_analysis.studies.tension import read_tension

    strength = {}
    for kc in ("100", "0"):
        out = tmp_path / f"kc{kc}"
        run_compress(out, *[v if v != "0.01" else "1" for v in STRESS], "-var", "kc", kc, "-var", "stargets", "500",
                 "-var", "tension", "0.2", "-var", "tmax", "0.03")
        unloaded = np.genfromtxt(out / "tension_unload.csv", delimiter=",", names=True)
        assert abs(float(unloaded["p"]) - 1) < 0.01
        c = read_tension(out)
        assert c.strain[0] > 0 and np.all(np.diff(c.strain) > 0)
        strength[kc] = c.strength
        # no early end while the packing still pushes (sigma_zz < 0 before any tensile peak):
        # without adhesion the pull goes on to tmax
        if kc == "0":
            assert c.strain[-1] >= 0.03 - 1e-9, c.strain[-1]
        assert f"tension: peak sigma_zz = " in (out / "log.lammps").read_text()
    assert strength["100"] > 0.02 * 500 and strength["0"] < 0.005 * 500, strength


@pytest.mark.parametrize("knobs, message", [
    (["-var", "tension", "0.2", "-var", "tlateral", "free"], "unknown tlateral free (-var tlateral stress|fixed)"),
    (["-var", "tension", "0.2", "-var", "tpre", "-1"], "tpre -1 must be a positive pressure"),
])
def test_tension_refuses_bad_knobs(tmp_path, knobs, message):
    proc = run_compress(tmp_path, *STRESS, "-var", "stargets", "100", *knobs, check=False)
    assert proc.returncode != 0
    assert message in proc.stdout + proc.stderr + (tmp_path / "log.lammps").read_text()
