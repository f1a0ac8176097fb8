"""pair_style luding/kk (issue 28) against pair_style luding: the same scene run by the CPU style
(the project's LAMMPS) and by the kk style (the KOKKOS LAMMPS, OpenMP back end, 2 threads), on 1
and 2 MPI ranks and through a restart; every mode, both spring orders, both Coulomb readings, a
mixture whose type pairs have different modes.

Needs the KOKKOS build (KOKKOS_SOURCE=... make setup: $LMP_KOKKOS); without it the tests are
skipped, unless LUDING_REQUIRE_KOKKOS=1 (CI), where a missing build fails."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from grow_helpers import LATTICE_BOX, lattice_spheres
from lammps_helpers import _child_env, kokkos_binary, run_compress

LMP_KOKKOS = kokkos_binary(module_level=True)

# the kk command line: 2 OpenMP threads, or what LUDING_KOKKOS_ARGS says (bench/gpu.sh: -k on g 1 ...)
KK = os.environ.get("LUDING_KOKKOS_ARGS", "-k on t 2 -sf kk -pk kokkos newton off neigh half").split()
TABLE2 = ("normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 1 rolling 20 5e-5 0.1 0.1 "
          "twisting 20 5e-5 0.1 0.1")
PLAIN = "normal 100 100 0 0.05 2e-4 tangential 20 5e-5 0.5 0.5"


L = LATTICE_BOX


def write_disordered_spheres(path: Path) -> Path:
    """The spheres of lattice_spheres at 80 % of their diameter, placed at random (no two closer
    than 1.04 of the largest shrunk diameter), volume fraction 0.28: grown, they pack as a random
    packing does, some with 10 contacts."""
    rng = np.random.default_rng(4711)
    n = 216
    d = 0.8e-3 * (0.97 + 0.06 * rng.random(n))
    xyz: list[np.ndarray] = []
    while len(xyz) < n:
        p = rng.random(3) * L
        sep = np.array(xyz) - p if xyz else np.zeros((0, 3))
        sep -= L * np.round(sep / L)
        if not len(xyz) or (sep * sep).sum(axis=1).min() >= (0.8e-3 * 1.04) ** 2:
            xyz.append(p)
    v = 1e-3 * rng.standard_normal((n, 3))
    w = 4 * (rng.random((n, 3)) - 0.5)
    lines = ["disordered spheres for tests/test_kokkos.py", "", f"{n} atoms", "2 atom types", "",
             f"0 {L!r} xlo xhi", f"0 {L!r} ylo yhi", f"0 {L!r} zlo zhi", "", "Atoms # sphere", ""]
    lines += [f"{k + 1} {1 + k % 2} {float(d[k])!r} 2000 " + " ".join(repr(float(c)) for c in xyz[k])
              for k in range(n)]
    lines += ["", "Velocities", ""]
    lines += [f"{k + 1} " + " ".join(repr(float(c)) for c in (*v[k], *w[k])) for k in range(n)]
    path.write_text("\n".join(lines) + "\n")
    return path


def scene(pair_style: str, coeffs: str, runs: tuple[int, ...], *, start: str = "read_data spheres.data",
          restart: str = "") -> str:
    """The spheres of lattice_spheres (or a restart file: start), periodic, damped as the compression
    deck is, run for each of `runs` steps; ends with a dump of the state."""
    return f"""
        units lj
        atom_style sphere
        atom_modify map array
        boundary p p p
        newton off
        comm_modify vel yes
        {start}
        {pair_style}
        {coeffs}
        neighbor 2e-4 bin
        neigh_modify delay 0 every 1 check yes
        fix nve all nve/sphere
        fix damp all viscous 2e-5
        timestep 2e-6
        thermo_style custom step pe press
        thermo_modify format float %.15g
        thermo 100
        {chr(10).join(f"run {n}" for n in runs)}
        {f"write_restart {restart}" if restart else ""}
        write_dump all custom state.dump id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz &
            modify sort id format float %.17g
    """


def run(binary: list[str], deck: str, tmp: Path, np_: int = 1, args: list[str] = (),
        spheres=lattice_spheres) -> np.ndarray:
    tmp.mkdir(parents=True, exist_ok=True)
    spheres(tmp / "spheres.data")
    (tmp / "in.test").write_text(deck)
    cmd = binary + ["-in", "in.test", "-log", "log.lammps", "-screen", "none", "-nocite", *args]
    if np_ > 1:
        cmd = ["mpirun", "-np", str(np_)] + cmd
    env = {**_child_env(), "OMP_PROC_BIND": "false"}
    proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=600, env=env)
    log = (tmp / "log.lammps").read_text() if (tmp / "log.lammps").is_file() else ""
    assert proc.returncode == 0, f"{' '.join(cmd)}:\n{log[-2000:]}\n{proc.stderr[-2000:]}"
    return np.loadtxt(tmp / "state.dump", skiprows=9)


def last_thermo(path: Path) -> np.ndarray:
    """The last thermo row of the last run in a log."""
    lines = path.read_text().split("Loop time")[-2].splitlines()
    return np.array([float(v) for v in lines[-1].split()])


def column_differences(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per column of two state dumps (id first), the largest difference of a from b over b's scale."""
    assert a.shape == b.shape and np.array_equal(a[:, 0], b[:, 0])
    out = []
    for col in range(1, a.shape[1]):
        diff = a[:, col] - b[:, col]
        if col <= 3:   # positions: the same sphere may be mapped to either side of the box
            diff -= L * np.round(diff / L)
        out.append(np.abs(diff).max() / max(np.abs(b[:, col]).max(), 1e-300))
    return np.array(out)


#: how much further than the CPU style's own twin a kk run may lie (see assert_same)
TWIN_FACTOR = 10


def assert_same(kk: np.ndarray, cpu: np.ndarray, rtol: float = 1e-9, twin: np.ndarray | None = None) -> None:
    """Positions, velocities and spins, forces and torques of every sphere equal to round-off
    (each column against its own scale).  A trajectory through many changing contacts amplifies
    round-off: there `twin` is the CPU style's own run on another number of ranks (another
    summation order, as kk's threads and a GPU have), and kk may lie TWIN_FACTOR times as far
    from the CPU run as that twin does (measured on the growth run: the twin 4.9e-10, kk 4.6e-10,
    two kk runs 4.7e-10 apart: their atomic sums change order from run to run)."""
    allowed = np.full(kk.shape[1] - 1, rtol)
    if twin is not None:
        allowed = np.maximum(allowed, TWIN_FACTOR * column_differences(twin, cpu))
    far = column_differences(kk, cpu) > allowed
    assert not far.any(), (f"columns {np.flatnonzero(far) + 1} differ by {column_differences(kk, cpu)[far]} "
                           f"(allowed {allowed[far]})")


def cpu() -> list[str]:
    return ["lmp"]


def kokkos() -> list[str]:
    return [LMP_KOKKOS]


@pytest.mark.parametrize("settings", ["", "spring_update before", "coulomb net", "spring_update before coulomb net"])
def test_every_mode_equals_the_cpu_style(tmp_path: Path, settings: str):
    deck = scene(f"pair_style luding {settings}", f"pair_coeff * * {TABLE2}", (300,))
    ref = run(cpu(), deck, tmp_path / "cpu")
    got = run(kokkos(), deck, tmp_path / "kk", args=KK)
    assert_same(got, ref)
    # the contacts did their work: forces, spins and torques are not zero
    assert np.abs(ref[:, 10:13]).max() > 0 and np.abs(ref[:, 13:16]).max() > 0


# TABLE2's blocks one by one
BLOCKS = {"normal": "normal 20 100 100 0.05 2e-4", "tangential": "tangential 20 5e-5 1 1",
          "rolling": "rolling 20 5e-5 0.1 0.1", "twisting": "twisting 20 5e-5 0.1 0.1"}
assert " ".join(BLOCKS.values()) == TABLE2


@pytest.mark.parametrize("modes", ["", "tangential", "rolling", "twisting", "tangential rolling",
                                   "tangential twisting", "rolling twisting", "tangential rolling twisting"])
def test_each_uniform_mode_set_equals_the_cpu_style(tmp_path: Path, modes: str):
    """Every pair with the same mode set: luding/kk runs that set's own kernel for the whole loop
    (all 8, not the mixed loop), and it gives the CPU style's state."""
    coeffs = " ".join(BLOCKS[b] for b in ["normal", *modes.split()])
    deck = scene("pair_style luding", f"pair_coeff * * {coeffs}", (150,))
    ref = run(cpu(), deck, tmp_path / "cpu")
    assert_same(run(kokkos(), deck, tmp_path / "kk", args=KK), ref)
    # the style says which kernel it runs: this set's for every pair, not the mixture's
    log = (tmp_path / "kk" / "log.lammps").read_text()
    assert f"Pair luding: one kernel for every type pair: '{' '.join(['normal', *modes.split()])}'" in log
    assert np.abs(ref[:, 10:13]).max() > 0
    if modes:
        assert np.abs(ref[:, 13:16]).max() > 0     # the modes' torques acted


def test_a_mixture_of_modes_equals_the_cpu_style(tmp_path: Path):
    """Type 1 plain (normal and tangential), type 2 all four modes, 1-2 plain: the kernel of each
    pair's modes (luding/kk's MIXED loop)."""
    coeffs = f"pair_coeff 1 1 {PLAIN}\n pair_coeff 2 2 {TABLE2}\n pair_coeff 1 2 {PLAIN}"
    deck = scene("pair_style luding", coeffs, (300,))
    assert_same(run(kokkos(), deck, tmp_path / "kk", args=KK), run(cpu(), deck, tmp_path / "cpu"))
    assert ("Pair luding: a mixture: contacts with the kernel of their own mode set of 'normal tangential', "
            "'normal tangential rolling twisting'") in (tmp_path / "kk" / "log.lammps").read_text()


def test_two_ranks_and_a_restart_give_the_same_state(tmp_path: Path):
    """2 MPI ranks (histories handed between ranks as spheres cross) against one; a run split by
    a restart file against two runs in one deck (each run's set-up evaluates the forces once
    without advancing the history: a continued run and a restarted one start alike)."""
    deck = scene("pair_style luding", f"pair_coeff * * {TABLE2}", (200, 200))
    ref = run(cpu(), deck, tmp_path / "cpu")
    assert_same(run(kokkos(), deck, tmp_path / "kk2", np_=2, args=KK), ref)
    first = scene("pair_style luding", f"pair_coeff * * {TABLE2}", (200,), restart="half.restart")
    run(kokkos(), first, tmp_path / "split", args=KK)
    second = scene("", "", (200,), start="read_restart half.restart")
    assert_same(run(kokkos(), second, tmp_path / "split", args=KK), ref)


@pytest.mark.parametrize("ranks", [1, 2])
def test_compute_pair_local_reads_the_same_contacts(tmp_path: Path, ranks: int):
    """single() under kk (compute pair/local, as the compression deck's sliding count uses it)
    against the CPU style's after 300 steps: every pair's delta, delta_max, f_n, |f_t|, |f_r|,
    |f_o| and slip flags (its own list: pairs under either atom, so the history is read from
    either side and its tag-signed slots must read back)."""
    pairs = ("compute pa all property/local patom1 patom2 cutoff radius\n"
             "compute pl all pair/local p1 p2 p3 p4 p5 p6 p7 p8 p9 cutoff radius\n"
             "run 0\n"
             "write_dump all local pairs.dump c_pa[1] c_pa[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] &\n"
             "    c_pl[6] c_pl[7] c_pl[8] c_pl[9] modify format float %.17g")
    deck = scene("pair_style luding", f"pair_coeff * * {TABLE2}", (300,)) + pairs

    def contacts(binary: list[str], where: Path, args: list[str] = ()) -> np.ndarray:
        run(binary, deck, where, np_=ranks, args=args)
        rows = np.loadtxt(where / "pairs.dump", skiprows=9, ndmin=2)
        rows = rows[rows[:, 2] > 0]    # in touch (pair/local lists pairs within the radii's sum)
        return rows[np.lexsort(rows[:, ::-1].T[-2:])] if len(rows) else rows

    ref, got = contacts(cpu(), tmp_path / "cpu"), contacts(kokkos(), tmp_path / "kk", KK)
    assert len(ref) > 50 and ref.shape == got.shape
    assert np.array_equal(ref[:, :2], got[:, :2])
    for col in range(2, ref.shape[1]):
        scale = max(np.abs(ref[:, col]).max(), 1e-300)
        assert np.abs(got[:, col] - ref[:, col]).max() <= 1e-8 * scale, col
    # the history mattered: delta_max above delta somewhere, rolling and torsion loaded, some sliding
    assert (ref[:, 3] > ref[:, 2] * (1 + 1e-6)).any() and ref[:, 6].max() > 0 and ref[:, 7].max() > 0
    assert ref[:, 8].sum() > 0


def test_the_energy_and_pressure_equal_the_cpu_styles(tmp_path: Path):
    deck = scene("pair_style luding", f"pair_coeff * * {TABLE2}", (100,))
    run(cpu(), deck, tmp_path / "cpu")
    run(kokkos(), deck, tmp_path / "kk", args=KK)

    ref, got = last_thermo(tmp_path / "cpu" / "log.lammps"), last_thermo(tmp_path / "kk" / "log.lammps")
    assert ref[1] > 0 and ref[2] > 0
    assert got == pytest.approx(ref, rel=1e-10)


def test_newton_on_is_refused_by_name(tmp_path: Path):
    deck = scene("pair_style luding", f"pair_coeff * * {TABLE2}", (10,)).replace("newton off", "newton on")
    lattice_spheres(tmp_path / "spheres.data")
    (tmp_path / "in.test").write_text(deck)
    proc = subprocess.run([LMP_KOKKOS, "-in", "in.test", "-log", "none", "-nocite",
                           *[a if a != "off" else "on" for a in KK]], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300, env=_child_env())
    assert proc.returncode != 0 and "Pair luding/kk requires newton off" in proc.stdout + proc.stderr


def growth(steps: int, numax: float = 0.6, shrink: bool = True) -> str:
    """The compression scene's growth stage in small: the spheres of lattice_spheres shrunk to 85 %
    of their radius (apart; shrink), grown at g_r = 50 by fix grow (grow/kk with the suffix)
    towards numax with fix dt/contact (dt = t_c/25) and Table 2's background damping,
    the springs first; the radii, masses, contacts and time step of a Table-2 run prefix.
    The thermo output's last column is the most contacts a sphere has."""
    return f"""
        units lj
        atom_style sphere 1
        atom_modify map array
        boundary p p p
        newton off
        comm_modify vel yes
        read_data spheres.data
        {"variable d atom 1.7*radius" if shrink else ""}
        {"set group all diameter v_d" if shrink else ""}
        set group all density 2000
        velocity all set 0 0 0
        pair_style luding spring_update before
        pair_coeff * * {TABLE2}
        neighbor 2e-4 bin
        neigh_modify delay 0 every 1 check yes
        fix nve all nve/sphere
        fix grow all grow 50 numax {numax}
        fix dt all dt/contact 25
        fix damp all viscous 2e-5
        variable a2 atom radius*radius
        fix dampr all viscous/sphere 1e-5 scale v_a2
        timestep 2e-6
        compute contacts all contact/atom
        compute most all reduce max c_contacts
        thermo_style custom step dt f_grow[1] pe press c_most
        thermo_modify format float %.15g
        thermo 500
        run {steps}
        info fixes out log
        write_dump all custom state.dump id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz radius mass &
            modify sort id format float %.17g
    """


def test_a_growth_run_equals_the_cpu_styles(tmp_path: Path):
    """fix grow/kk and luding/kk against fix grow and luding over a growth prefix in which the
    spheres come into contact: positions, velocities, forces, radii and masses to round-off."""
    deck = growth(4000)
    ref = run(cpu(), deck, tmp_path / "cpu")
    got = run(kokkos(), deck, tmp_path / "kk", args=KK)
    log = (tmp_path / "kk" / "log.lammps").read_text()
    assert "grow/kk" in log and "luding/kk" in log
    assert_same(got, ref, twin=run(cpu(), deck, tmp_path / "twin", np_=2))
    # it grew (radii, masses) and the contacts formed (forces)
    assert ref[:, 16].min() > 0.85 * 0.97e-3 / 2 * 1.15 and np.abs(ref[:, 10:13]).max() > 0


@pytest.mark.parametrize("ranks", [1, 2])
def test_a_random_packing_equals_the_cpu_styles(tmp_path: Path, ranks: int):
    """Disordered spheres grown to nu = 0.75, where some have 10 contacts: more partners than
    fix NEIGH_HISTORY/KK starts with (8); its subclass sizes them before the contacts are copied
    (the base class, grown mid-copy, scrambled neighbouring records: O(1) off here)."""
    deck = growth(3000, numax=0.75, shrink=False)
    ref = run(cpu(), deck, tmp_path / "cpu", np_=ranks, spheres=write_disordered_spheres)
    got = run(kokkos(), deck, tmp_path / "kk", np_=ranks, args=KK, spheres=write_disordered_spheres)
    assert_same(got, ref, twin=run(cpu(), deck, tmp_path / "twin", np_=3 - ranks, spheres=write_disordered_spheres))
    lines = (tmp_path / "cpu" / "log.lammps").read_text().split("Loop time")[0].splitlines()
    assert float(lines[-1].split()[-1]) >= 10


WALLS = {
    # a floor and a lid moving down onto the spheres (planes: on the device)
    "planes": ("p p f", "", "variable zlid equal {L}+2e-5-0.05*time\n"
               "fix floor all wall/luding pair zplane 0 NULL\n"
               "fix lid all wall/luding pair zplane NULL v_zlid"),
    # a z cylinder touching the corner columns (on the device)
    "cylinder": ("f f p", "change_box all x final {m} {h} y final {m} {h} remap units box",
                 "fix floor all wall/luding pair zcylinder 0.0039\nfix lid all wall/luding pair zcylinder 0.00395"),
    # the same cylinder as a region (LAMMPS' regions are host objects: fix wall/luding's host code)
    "region": ("f f p", "change_box all x final {m} {h} y final {m} {h} remap units box",
               "region can cylinder z 0 0 0.0039 INF INF side in\nregion can2 cylinder z 0 0 0.00395 INF INF side in\n"
               "fix floor all wall/luding pair region can\nfix lid all wall/luding pair region can2"),
}


def walled(kind: str, coeffs: str, runs: tuple[int, ...], **kw) -> str:
    """The spheres of scene() with the walls of WALLS[kind] (two fixes, floor and lid, each with
    the pair's coefficients per type), their forces in the thermo output, and the fix styles in
    the log (info fixes)."""
    boundary, move, fixes = WALLS[kind]
    words = dict(L=repr(L), m=repr(-L / 2), h=repr(L / 2))
    return (scene("pair_style luding", coeffs, runs, **kw)
            .replace("boundary p p p", f"boundary {boundary}")
            .replace("fix nve all nve/sphere", f"{move.format(**words)}\nfix nve all nve/sphere\n"
                     f"{fixes.format(**words)}\ninfo fixes out log")
            .replace("thermo_style custom step pe press", "thermo_style custom step pe press f_floor[1] f_floor[3] "
                     "f_floor[4] f_lid[1] f_lid[3] f_lid[4]"))


@pytest.mark.parametrize("kind,coeffs", [("planes", f"pair_coeff * * {TABLE2}"), ("cylinder", f"pair_coeff * * {TABLE2}"),
                                         ("region", f"pair_coeff * * {TABLE2}"),
                                         ("planes", f"pair_coeff 1 1 {PLAIN}\npair_coeff 2 2 {TABLE2}\n"
                                                    f"pair_coeff 1 2 {PLAIN}")])
def test_walls_equal_the_cpu_styles(tmp_path: Path, kind: str, coeffs: str):
    """fix wall/luding/kk beside luding/kk against the CPU styles: the state, the walls' forces
    and contact counts; planes and the cylinder on the device, a region on the host, one set of
    modes for all types or (a mixture) each type's."""
    deck = walled(kind, coeffs, (300,))
    ref = run(cpu(), deck, tmp_path / "cpu")
    got = run(kokkos(), deck, tmp_path / "kk", args=KK)
    assert "wall/luding/kk" in (tmp_path / "kk" / "log.lammps").read_text()
    assert_same(got, ref)
    ref_t, got_t = last_thermo(tmp_path / "cpu" / "log.lammps"), last_thermo(tmp_path / "kk" / "log.lammps")
    assert ref_t[5] > 0 and ref_t[8] > 0    # both walls touch spheres
    assert got_t == pytest.approx(ref_t, rel=1e-9, abs=1e-15)


def test_walls_on_two_ranks_and_through_a_restart(tmp_path: Path):
    """The walls' contact histories handed between ranks and kept in a restart file: 2 ranks
    against one, and a run split by a restart against two runs in one deck."""
    deck = walled("planes", f"pair_coeff * * {TABLE2}", (200, 200))
    ref = run(cpu(), deck, tmp_path / "cpu")
    assert_same(run(kokkos(), deck, tmp_path / "kk2", np_=2, args=KK), ref)
    run(kokkos(), walled("planes", f"pair_coeff * * {TABLE2}", (200,), restart="half.restart"), tmp_path / "split",
        args=KK)
    second = walled("planes", "", (200,), start="read_restart half.restart").replace("pair_style luding\n", "")
    assert_same(run(kokkos(), second, tmp_path / "split", args=KK), ref)


def test_the_compression_deck_runs_with_kk(tmp_path: Path):
    """inputs/run_compress.sh --kk 2: the paper's deck itself (its growth, guard, sliding count by
    compute pair/local, dumps and restarts) with luding/kk and grow/kk; its thermo output equals
    the CPU run's while the two trajectories are still one (the gas is chaotic: round-off
    differences grow, measured: none through step 15 000, at most 5e-10 through 17 500, 4e-9 at
    20 000, 2.5e-8 at 25 000, 7e-5 at 35 000; compared through 17 500 to 1e-6, 2000 times the
    largest difference seen there)."""
    short = ["-var", "N", "6", "-var", "gr", "2", "-var", "tdis", "0.01", "-var", "stopnu", "0.3",
             "-var", "dtout", "0.001"]
    run_compress(tmp_path / "cpu", *short)
    run_compress(tmp_path / "kk", "--kk", "2", *short)
    log = (tmp_path / "kk" / "log.lammps").read_text()
    assert "KOKKOS mode" in log and "compress: done at nu = 0.3" in log
    assert "--kk 2" in json.loads((tmp_path / "kk" / "provenance.json").read_text())["command"]

    def thermo(path: Path) -> dict[int, np.ndarray]:
        """The rows of the runs' steps; a step printed more than once (a run's end and the next
        run's set-up) is left out: there compute contact/atom counts from the occasional list
        it built at the end of the run before, which LAMMPS 4 Feb 2025's KOKKOS neighbor build
        does not mark stale (Neighbor::build does; NeighborKokkos::build_kokkos does not), so
        after the set-up's sort its indices are old: at the growth stage's set-up it missed the
        one contact of step 5000 (C and Ncontact only; none missed with atom sorting off)."""
        rows: dict[int, list[np.ndarray]] = {}
        for line in path.read_text().splitlines():
            words = line.split()
            if len(words) == 13 and words[0].isdigit():
                rows.setdefault(int(words[0]), []).append(np.array([float(w) for w in words]))
        return {step: r[0] for step, r in rows.items() if len(r) == 1}

    ref, got = thermo(tmp_path / "cpu" / "log.lammps"), thermo(tmp_path / "kk" / "log.lammps")
    early = [s for s in sorted(ref) if s <= 17500]
    assert len(early) > 20 and set(early) <= set(got)
    for s in early:
        assert got[s] == pytest.approx(ref[s], rel=1e-6, abs=1e-12), s
    assert max(ref) == max(got) and ref[max(ref)][11] >= 0    # the same steps to nu = 0.3


@pytest.mark.parametrize("what", ["walls", "growth"])
def test_device_sort_and_exchange_equal_the_cpu_styles(tmp_path: Path, what: str):
    """Atoms sorted and exchanged on the device (-pk kokkos sort device comm device, a GPU's
    default) with their contact slots (wall/luding/kk) and densities and reference radii
    (grow/kk): 2 ranks, every sphere drifting along x at 2.5 (a lattice spacing every 200 steps),
    so that whole layers change rank; the state equals the CPU run's, and LAMMPS took the device
    path (it warns when a fix makes it fall back to the host's)."""
    drift = "velocity all set 2.5 NULL NULL sum yes"
    if what == "walls":
        deck = walled("planes", f"pair_coeff * * {TABLE2}", (400,)).replace(
            "fix nve all nve/sphere", f"{drift}\nfix nve all nve/sphere")
        spheres = lattice_spheres
    else:
        deck = growth(3000, numax=0.75, shrink=False).replace("velocity all set 0 0 0",
                                                              f"velocity all set 0 0 0\n{drift}")
        spheres = write_disordered_spheres
    deck = deck.replace("read_data spheres.data", "processors 2 1 1\nread_data spheres.data").replace(
        "atom_modify map array", "atom_modify map array sort 50 0.0")
    ref = run(cpu(), deck, tmp_path / "cpu", np_=2, spheres=spheres)
    got = run(kokkos(), deck, tmp_path / "kk", np_=2, args=KK + ["sort", "device", "comm", "device"], spheres=spheres)
    log = (tmp_path / "kk" / "log.lammps").read_text()
    assert "switching to classic" not in log and "not compatible" not in log
    twin = run(cpu(), deck.replace("processors 2 1 1\n", ""), tmp_path / "twin", spheres=spheres) \
        if what == "growth" else None
    assert_same(got, ref, twin=twin)
