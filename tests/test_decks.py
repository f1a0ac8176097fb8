"""The compression deck inputs/in.compress: disordering stage, the short deck
on 1 and 2 MPI ranks, output files and provenance."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from grow_helpers import (HEADER, hard_sphere_gas, ks_distance, nearest_neighbor_distances,
                          read_dump, structure_factor_lattice, thermo_blocks)
from lammps_helpers import run_compress

UNLOAD = 0.6
ONSET_PDK = 1e-4   # p d / k above which the packing carries load




@pytest.fixture(scope="module")
def short_runs(tmp_path_factory):
    """The short deck with unloading, on 1 and on 2 ranks."""
    runs = {}
    for np_ in (1, 2):
        out = tmp_path_factory.mktemp(f"short{np_}")
        run_compress(out, "--quick", "-var", "unload", str(UNLOAD), np_=np_)
        runs[np_] = {"out": out, "blocks": thermo_blocks(out / "log.lammps")}
    return runs


def growth_rows(blocks, sign):
    """Thermo rows of the loading (sign 1) or unloading (sign -1) stage, up to
    and including the first row after it with grow = 0 (the state at its target)."""
    rows = np.concatenate([r for h, r in blocks[1:] if len(r)])  # blocks[0]: disordering
    # each run repeats the last step of the one before: keep one row per step
    rows = rows[np.concatenate([[True], np.diff(rows[:, 0]) > 0])]
    grow = rows[:, -1]
    inside = np.nonzero(grow == sign)[0]
    if not len(inside):
        return rows[:0]
    after = np.nonzero((grow == 0) & (np.arange(len(rows)) > inside[-1]))[0]
    last = after[0] if len(after) else inside[-1]
    return rows[inside[0]:last + 1]


# ---------------------------------------------------------------- disordering

def test_disordering_stage_forgets_the_lattice(tmp_path):
    """The full-size gas (N = 12) at the end of the disordering stage has no
    Bragg peaks of the start lattice left and the nearest-neighbour distances
    of a random hard-sphere gas; a lattice jittered by 0.3 spacings fails both."""
    run_compress(tmp_path, "-var", "stop", "disorder")
    frame = read_dump(tmp_path / "dump.disorder.lammpstrj")[0]
    x = np.stack([frame["x"], frame["y"], frame["z"]], axis=1)
    box = frame["box"]
    assert len(x) == 1728 and np.allclose(box, 0.025, rtol=1e-12)
    ref = hard_sphere_gas(1728, 5e-4, box, seed=11)
    nn_ref = nearest_neighbor_distances(ref, box)

    s_gas = structure_factor_lattice(x, box, 12)
    ks_gas = ks_distance(nearest_neighbor_distances(x, box), nn_ref)
    assert s_gas < 5.0, f"Bragg peaks of the lattice left: S = {s_gas} (lattice 1728, gas ~1)"
    assert ks_gas < 0.08, f"nearest-neighbour distances unlike a gas: KS = {ks_gas}"

    # the criteria can fail: a barely perturbed lattice
    spacing = 0.025 / 12
    grid = (np.stack(np.meshgrid(*[np.arange(12)] * 3, indexing="ij"), -1).reshape(-1, 3) + 0.5) * spacing
    jittered = grid + np.random.default_rng(5).normal(0, 0.3 * spacing, grid.shape)
    assert structure_factor_lattice(jittered, box, 12) > 20
    assert ks_distance(nearest_neighbor_distances(jittered, box), nn_ref) > 0.15


# ---------------------------------------------------------------- the short deck

def executed(log: Path) -> list[str]:
    """The commands LAMMPS ran, as its echo in the log shows them once every variable is
    substituted (the echo repeats a line at each substitution; commands inside 'if' appear too)."""
    words = ("pair_style", "pair_coeff", "fix", "unfix", "run", "velocity", "timestep")
    out = []
    for line in log.read_text().splitlines():
        if line.split(" ", 1)[0] in words and "$" not in line:
            out.append(" ".join(line.split("#")[0].split()))
    return out


def test_the_deck_runs_table2_and_passes_every_knob(tmp_path):
    """Every stage's pair_coeff, damping and growth read back from the log: the Table-2 values
    where the deck fixes them and each knob where the deck says it goes."""
    knobs = dict(mu=0.3, mur=0.2, kc=50, k1=30, phif=0.04, gb=3e-5, gbr=2e-5, spring="before", coulomb="net",
                 dtF=25, lever=0.5, seed=99, gr=2, numax=0.7, N=6, tdis=0.01, stopnu=0.1)
    run_compress(tmp_path, *[w for k, v in knobs.items() for w in ("-var", k, str(v))], "-var", "rsteps", "0")
    cmds = executed(tmp_path / "log.lammps")
    coeffs = [c for c in cmds if c.startswith("pair_coeff")]
    styles = [c for c in cmds if c.startswith("pair_style")]
    # stage 1: an elastic, non-adhesive, frictionless gas; stage 2: Table 2 with the knobs (the
    # rolling/torsion lever L = 0.5 enters as k L^2, gamma L^2, mu L)
    assert coeffs == ["pair_coeff * * normal 100 100 0 0.04 0 tangential 20 5e-05 1e-12 1e-12 "
                      "rolling 20 5e-05 1e-12 1e-12 twisting 20 5e-05 1e-12 1e-12",
                      "pair_coeff * * normal 30 100 50 0.04 0.0002 tangential 20 5e-05 0.3 0.3 "
                      "rolling 5 1.25e-05 0.1 0.1 twisting 5 1.25e-05 0.1 0.1"]
    assert styles == ["pair_style luding spring_update before coulomb net"] * 2
    first_run = cmds.index(next(c for c in cmds if c.startswith("run")))
    assert cmds[first_run] == f"run {round(0.01 / 2e-6)}"
    stage1, stage2 = cmds[:first_run], cmds[first_run:]
    assert not [c for c in stage1 if "viscous" in c], "no background damping while the gas disorders"
    assert "velocity all create 1.0471975511966001227e-08 99 dist gaussian mom yes rot no" in stage1
    for c in ("fix damp all viscous 3e-05", "fix dampr all viscous/sphere 2e-05 scale v_a2",
              "fix grow all grow 2 numax 0.7", "fix dtc all dt/contact 25"):
        assert c in stage2, (c, stage2[:12])
    assert "timestep 2e-6" in stage1
    prov = json.loads((tmp_path / "provenance.json").read_text())["params"]
    assert {k: prov[k] for k in ("mu", "mu_r", "kc", "k1", "phi_f", "gamma_b", "gamma_br", "spring_update", "coulomb",
                                 "dtF", "lever", "seed", "g_r", "numax", "N")} == \
        dict(mu=0.3, mu_r=0.2, kc=50, k1=30, phi_f=0.04, gamma_b=3e-5, gamma_br=2e-5, spring_update="before",
             coulomb="net", dtF=25, lever=0.5, seed=99, g_r=2, numax=0.7, N=6)


def test_both_contact_models_run_the_same_scene(tmp_path):
    """inputs/in.compress with pair_style luding and with LAMMPS' granular peer: every stage's
    commands are the same but the contact model's own (pair_style, pair_coeff), and so are the
    thermo header and the steps; only the included contact file differs."""
    short = ["-var", "N", "6", "-var", "gr", "2", "-var", "tdis", "0.01", "-var", "stopnu", "0.12", "-var", "rsteps", "0"]
    runs = {}
    for model in ("luding", "granular"):
        run_compress(tmp_path / model, *short, "-var", "model", model)
        cmds = executed(tmp_path / model / "log.lammps")
        runs[model] = (cmds, thermo_blocks(tmp_path / model / "log.lammps"))
        assert json.loads((tmp_path / model / "provenance.json").read_text())["params"]["model"] == model
    # the contact model's own: its pair, and the closing deep-overlap count (luding's compute)
    def own(cmds: list[str]) -> list[str]:
        if "fix deepnow all ave/time 1 1 1 c_deep[1]" in cmds:
            i = cmds.index("fix deepnow all ave/time 1 1 1 c_deep[1]")
            cmds = cmds[:i] + cmds[i + 2:]   # the fix and its run 0
        return [c for c in cmds if not c.startswith(("pair_style", "pair_coeff"))]

    scene = {m: own(cmds) for m, (cmds, _) in runs.items()}
    assert scene["luding"] == scene["granular"] and len(scene["luding"]) > 10
    assert [c for c in runs["granular"][0] if c.startswith("pair_style")] == ["pair_style granular"] * 2
    (hl, rl), (hg, rg) = (runs[m][1][-1] for m in ("luding", "granular"))
    assert hl == hg and np.array_equal(rl[:, 0], rg[:, 0])   # the same thermo steps
    assert (rg[:, hg.index("Nslide")] == 0).all()


def test_the_deck_prints_the_plugins_deep_overlap_count(tmp_path):
    """Growth so fast that contacts pass the smaller radius: the deck's closing count (compute pair
    luding) equals the sum of the pair's end-of-run warnings."""
    run_compress(tmp_path, "-var", "N", "6", "-var", "tdis", "0.01", "-var", "gr", "2000", "-var", "mu", "0.01",
             "-var", "rsteps", "0")
    log = (tmp_path / "log.lammps").read_text()
    warned = sum(int(n) for n in re.findall(r"WARNING: Pair luding: (\d+) contact evaluations had an overlap", log))
    printed = re.findall(r"^compress: deep overlaps (\d+)$", log, re.M)
    assert warned > 0 and printed == [str(warned)]


def test_paired_runs_start_from_the_same_gas(tmp_path):
    """-var gas save writes the disordered gas; a run of another method started from it
    (-var gas start -var gasfile ...) begins its growth in exactly that state: the same step,
    time, nu, kinetic energy and contacts, to the last printed digit, and it runs no disordering."""
    short = ["-var", "N", "6", "-var", "tdis", "0.01", "-var", "gr", "2", "-var", "stopnu", "0.1", "-var", "rsteps", "0"]
    run_compress(tmp_path / "a", *short, "-var", "gas", "save")
    gas = tmp_path / "a" / "restart.gas"
    assert gas.is_file()
    run_compress(tmp_path / "b", *short, "-var", "gas", "start", "-var", "gasfile", str(gas),
             "-var", "spring", "before", "-var", "coulomb", "net", "-var", "dtF", "25")
    a, b = (thermo_blocks(tmp_path / x / "log.lammps") for x in ("a", "b"))
    (ha, ra), (hb, rb) = a[1], b[0]   # a: disordering, then growth; b: growth only
    assert ha == hb and rb[0, 0] == ra[0, 0] == round(0.01 / 2e-6)
    for name in ("Step", "Time", "nu", "e", "Ek", "C", "Ncontact"):
        assert rb[0, hb.index(name)] == ra[0, ha.index(name)], name
    assert not [c for c in executed(tmp_path / "b" / "log.lammps") if c.startswith("velocity")]
    prov = json.loads((tmp_path / "b" / "provenance.json").read_text())["params"]
    assert prov["gas"] == "start" and prov["gasfile"] == str(gas)


def test_rolling_and_torsion_off_keep_their_blocks_and_start_from_the_gas(tmp_path):
    """-var rolling off / -var torsion off (the model ladder) set that block's coefficient to 1e-12 in
    the growth stage and keep the block, so a run starts from the gas of a full-model run (the pair
    refuses a restart whose blocks differ); each switch alone touches only its own block."""
    short = ["-var", "N", "6", "-var", "tdis", "0.01", "-var", "gr", "2", "-var", "stopnu", "0.1", "-var", "rsteps", "0"]
    run_compress(tmp_path / "gas", *short, "-var", "gas", "save")
    gas = tmp_path / "gas" / "restart.gas"
    mid = "normal 20 100 100 0.05 0.0002 tangential 20 5e-05 1 1"
    for rolling, torsion in (("off", "on"), ("on", "off"), ("off", "off")):
        out = tmp_path / f"r{rolling}_t{torsion}"
        run_compress(out, *short, "-var", "gas", "start", "-var", "gasfile", str(gas),
                     "-var", "rolling", rolling, "-var", "torsion", torsion)
        mr, mo = ("1e-12" if rolling == "off" else "0.1"), ("1e-12" if torsion == "off" else "0.1")
        coeffs = [c for c in executed(out / "log.lammps") if c.startswith("pair_coeff")]
        assert coeffs == [f"pair_coeff * * {mid} rolling 20 5e-05 {mr} {mr} twisting 20 5e-05 {mo} {mo}"]
        assert "compress: done at nu" in (out / "log.lammps").read_text()
        prov = json.loads((out / "provenance.json").read_text())["params"]
        assert (prov["rolling"], prov["torsion"], prov["mu_r"]) == (rolling, torsion, 0.1)


def test_the_default_deck_has_the_table2_damping(tmp_path):
    run_compress(tmp_path, "-var", "N", "6", "-var", "tdis", "0.002", "-var", "stopnu", "0.06", "-var", "rsteps", "0")
    cmds = executed(tmp_path / "log.lammps")
    assert "fix damp all viscous 2e-5" in cmds and "fix dampr all viscous/sphere 1e-5 scale v_a2" in cmds
    assert [c for c in cmds if c.startswith("pair_coeff")][-1] == (
        "pair_coeff * * normal 20 100 100 0.05 0.0002 tangential 20 5e-05 1 1 rolling 20 5e-05 0.1 0.1 "
        "twisting 20 5e-05 0.1 0.1")
    assert "pair_style luding spring_update after coulomb repulsive" in cmds


def test_thermo_header_matches_the_analysis_contract(short_runs):
    headers = {tuple(h) for h, _ in short_runs[1]["blocks"]}
    assert headers == {tuple(HEADER + ["grow"])}


def test_short_deck_reaches_numax_with_rising_pressure(short_runs):
    load = growth_rows(short_runs[1]["blocks"], 1)
    nu, p, pdk, ep = load[:, 2], load[:, 4], load[:, 5], load[:, 8]
    assert nu[-1] == pytest.approx(0.75, rel=1e-9) and load[-1, -1] == 0
    assert np.all(np.diff(nu) > 0)
    assert ep[-1] > 0 and load[-1, 10] > 216  # elastic energy and a contact network at numax
    below = np.nonzero(pdk < ONSET_PDK)[0]
    onset = below.max() + 1
    assert 0.15 < nu[onset] < 0.6, f"pressure onset at nu = {nu[onset]}"
    # p rises above the onset; 216 spheres give it small chaotic dips (seen: 1.7 % of p
    # just above the onset with one realization of the disordered gas), never large ones
    rising = np.diff(p[onset:])
    dips = rising < -0.05 * p[onset:-1]
    assert not dips.any(), f"pressure falls by > 5 % above the onset at nu = {nu[onset + 1:][dips]}"
    assert (rising < 0).sum() <= 0.05 * len(rising), "pressure falls on more than 5 % of the lines"
    assert pdk[-1] > 100 * ONSET_PDK


def test_unloading_ends_exactly_at_its_target(short_runs):
    unload = growth_rows(short_runs[1]["blocks"], -1)
    nu, p = unload[:, 2], unload[:, 4]
    assert np.all(np.diff(nu) < 0)
    assert nu[-1] == pytest.approx(UNLOAD, rel=1e-9) and unload[-1, -1] == 0
    assert p[-1] < 0.5 * p[0]


def test_one_and_two_ranks_agree(short_runs):
    a = growth_rows(short_runs[1]["blocks"], 1)
    b = growth_rows(short_runs[2]["blocks"], 1)
    # nu(t) is the closed form on both: same output steps, same nu
    assert np.array_equal(a[:, 0], b[:, 0])
    assert np.allclose(a[:, 2], b[:, 2], rtol=1e-9, atol=0)
    # p(nu) is chaotic in its details (216 particles, summation order differs):
    # compare means over windows of nu where the packing is loaded.  Seen: 17 %
    # at nu = 0.5, 5 % at 0.7; coordination numbers agree to 2 %
    for lo, tol in ((0.50, 0.3), (0.60, 0.2), (0.70, 0.15)):
        m = (a[:, 2] >= lo) & (a[:, 2] < lo + 0.05)
        pa, pb = a[m, 4].mean(), b[m, 4].mean()
        assert abs(pa / pb - 1) < tol, f"p at nu in [{lo}, {lo + 0.05}): {pa} vs {pb}"
        ca, cb = a[m, 6].mean(), b[m, 6].mean()
        assert abs(ca / cb - 1) < 0.05, f"C at nu in [{lo}, {lo + 0.05}): {ca} vs {cb}"


def test_output_files_and_provenance(short_runs):
    out = short_runs[1]["out"]
    prov = json.loads((out / "provenance.json").read_text())
    assert prov["command"].startswith("inputs/run_compress.sh") and "--quick" in prov["command"]
    assert prov["equivalent_command"].startswith("lmp -in inputs/in.compress -var N 6 ")
    assert len(prov["git_commit"]) == 40
    assert prov["lammps_version"] == "20250204"
    params = prov["params"]
    assert params["N"] == 6 and params["g_r"] == 2 and params["mu"] == 1 and params["mu_r"] == 0.1
    assert params["unload"] == UNLOAD and params["k"] == 100 and params["a0"] == 5e-4

    expected = {"disorder": None, "load_nu0.500": 0.5, "load_nu0.600": 0.6, "load_nu0.700": 0.7,
                "load_numax": 0.75, "unload_nu0.600": UNLOAD}
    for label, nu in expected.items():
        frame = read_dump(out / f"dump.{label}.lammpstrj")[0]
        assert len(frame["id"]) == 216
        assert {"x", "y", "z", "radius", "vx", "vy", "vz", "type"} <= set(frame)
        nu_dump = np.sum(4 / 3 * np.pi * frame["radius"] ** 3) / np.prod(frame["box"])
        if nu is not None:
            exact = label in ("load_numax", f"unload_nu{UNLOAD:.3f}")
            assert nu_dump == pytest.approx(nu, rel=1e-12 if exact else 1e-3)
    assert (out / "restart.numax").is_file()
    assert not list(out.glob(".*")), "helper files left in the output folder"


def test_dumps_read_with_mdanalysis(short_runs):
    import MDAnalysis as mda   # pinned in cmake/python-requirements.txt: missing, the test fails

    u = mda.Universe(str(short_runs[1]["out"] / "dump.load_numax.lammpstrj"), format="LAMMPSDUMP")
    assert len(u.atoms) == 216


def test_resume_skips_a_restart_file_cut_short(tmp_path):
    """A run killed while LAMMPS writes a restart file leaves it cut short: --resume takes the newest
    one LAMMPS can read back (here the newest is truncated to half, deterministically), says so,
    and the run ends as a run that was not killed does."""
    out = tmp_path / "run"
    run_compress(out, "--quick", "-var", "rsteps", "20000", "-var", "stopnu", "0.6")
    restarts = sorted(out.glob("restart.load.*"), key=lambda p: int(p.suffix[1:]))
    assert len(restarts) >= 2, restarts
    newest, second = restarts[-1], restarts[-2]
    data = newest.read_bytes()
    newest.write_bytes(data[:len(data) // 2])
    proc = run_compress(out, "--quick", "--resume", "-var", "rsteps", "20000")
    assert f"{newest} cannot be read (cut short?): an older one" in proc.stdout
    assert f"resuming from {second} (step {second.suffix[1:]}, stage load)" in proc.stdout
    assert "compress: done at nu = 0.75" in (out / "log.lammps").read_text()
