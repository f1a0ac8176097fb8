#!/usr/bin/env python3
"""Two-sphere probes of LIGGGHTS 3.8.0's luding contact code (evidence for docs/liggghts.md).

Each probe writes a tiny LIGGGHTS deck (units lj, paper units), runs `liggghts` on it and
reads the force and torque on sphere 1 (and the velocities) at every step from the thermo
output.  Most probes are kinematic: no integrator, so positions and spins are held fixed
and the contact springs are driven at a constant rate.

    python inputs/liggghts/two_particle.py          # all probes, a table of numbers

Sphere 1 sits at -x, sphere 2 at +x: the contact normal n = (r_1 - r_2)/|r_1 - r_2| = -x.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field

A = 5e-4          # radius a0
RHO = 2000.0
K1, K2, KC = 20.0, 100.0, 100.0
PHIF = 0.05
GN = 2e-4
KT, GT = 20.0, 5e-5
KR, GR = 20.0, 5e-5
DT = 2e-6


def mass(a=A, rho=RHO):
    return rho * 4.0 / 3.0 * math.pi * a ** 3


def restitution_for_gamma(gamma_n, meff, k1=K1):
    """LIGGGHTS' gamma_n = sqrt(4 m_eff k1/(1 + (pi/ln e)^2)) solved for e."""
    return math.exp(-math.pi / math.sqrt(4 * meff * k1 / gamma_n ** 2 - 1))


def gamma_for_restitution(e, meff, k1=K1):
    return math.sqrt(4 * meff * k1 / (1 + (math.pi / math.log(e)) ** 2))


def rolling_visc_for_gamma(gamma_r, gamma_nL, m, k1=K1, kr2k1=4 * KR / K1):
    """coefficientRollingViscousDamping for a damping torque gamma_r a^2 per unit spin."""
    return gamma_r / (2 * gamma_nL * math.sqrt(0.175 * k1 * kr2k1 * m))


@dataclass
class Probe:
    """Inputs of one two-sphere LIGGGHTS run."""

    delta: float = 1e-5                    # initial overlap
    a: float = A
    rho: float = RHO
    v1: tuple = (0.0, 0.0, 0.0)
    v2: tuple = (0.0, 0.0, 0.0)
    w1: tuple = (0.0, 0.0, 0.0)
    w2: tuple = (0.0, 0.0, 0.0)
    steps: int = 10
    integrate: bool = False                # fix nve/sphere (else positions and spins are held)
    torsion: str = "off"
    k1: float = K1
    kn2k1: float = K2 / K1
    kn2kc: float = KC / K1
    mu: float = 1.0
    rmu: float = 0.2                        # coefficientRollingFriction (= 2 mu_r)
    e: float | None = None                 # None: mapped to gamma_n = GN for this mass
    rv: float | None = None                # None: mapped to gamma_r = GR for this mass
    kt2k1: float = KT / K1
    kr2k1: float = 4 * KR / K1
    fricvisc: float = GT / GN
    rotate_deg: float = 0.0                # after `steps`: turn the pair about z in 1-step runs
    rotate_chunks: int = 0
    free_steps: int = 0                    # after the turn: integrate this many steps
    extra: list = field(default_factory=list)


def _deck(p: Probe) -> tuple[str, str]:
    x = p.a - p.delta / 2
    L = 0.02
    data = (f"two spheres\n\n2 atoms\n1 atom types\n\n{-L} {L} xlo xhi\n{-L} {L} ylo yhi\n{-L} {L} zlo zhi\n\n"
            f"Atoms\n\n1 1 {2 * p.a!r} {p.rho!r} {-x!r} 0 0\n2 1 {2 * p.a!r} {p.rho!r} {x!r} 0 0\n\n"
            f"Velocities\n\n1 {' '.join(map(repr, p.v1))} {' '.join(map(repr, p.w1))}\n"
            f"2 {' '.join(map(repr, p.v2))} {' '.join(map(repr, p.w2))}\n")
    m = mass(p.a, p.rho)
    e = p.e if p.e is not None else restitution_for_gamma(GN, m / 2, p.k1)
    gnl = gamma_for_restitution(e, m / 2, p.k1) if e < 1 else 0.0
    rv = p.rv if p.rv is not None else (rolling_visc_for_gamma(GR, gnl, m, p.k1, p.kr2k1) if gnl else 1.0)
    props = [
        ("LoadingStiffness", p.k1), ("UnloadingStiffness", p.kn2k1),
        ("coefficientAdhesionStiffness", p.kn2kc), ("coefficientPlasticityDepth", PHIF),
        ("pullOffForce", 0.0), ("coefficientRestitution", e), ("coefficientFriction", p.mu),
        ("FluidViscosity", 1.0), ("FrictionViscosity", p.fricvisc),
        ("coeffFrictionStiffness", p.kt2k1), ("coefficientRollingFriction", p.rmu),
        ("coefficientRollingViscousDamping", rv), ("coeffRollingStiffness", p.kr2k1),
    ]
    lines = ["units lj", "atom_style sphere", "atom_modify map array", "boundary p p p", "newton off",
             "communicate single vel yes", "read_data two.data", "neighbor 2e-4 bin",
             "neigh_modify delay 0 every 1 check yes", f"timestep {DT!r}"]
    lines += [f"fix p{i} all property/global {n} peratomtypepair 1 {v!r}" for i, (n, v) in enumerate(props)]
    lines.append(f"pair_style gran model luding tangential tan_luding rolling_friction luding torsion {p.torsion}")
    lines.append("pair_coeff * *")
    if p.integrate:
        lines.append("fix integr all nve/sphere")
    cols = []
    for q in ("fx", "fy", "fz", "tqx", "tqy", "tqz", "vx", "vy", "vz", "x", "y", "z", "omegax", "omegay",
              "omegaz"):
        lines.append(f"variable {q}1 equal {q}[1]")
        cols.append(f"v_{q}1")
    lines.append(f"variable vx2 equal vx[2]")
    cols.append("v_vx2")
    lines.append("thermo_style custom step " + " ".join(cols))
    lines.append("thermo_modify format float %.15g norm no")
    lines.append("thermo 1")
    lines += p.extra
    lines.append(f"run {p.steps}")
    if p.rotate_chunks:
        lines.append("set atom * omegax 0 omegay 0 omegaz 0")
        d = p.rotate_deg / p.rotate_chunks
        lines.append(f"variable k loop {p.rotate_chunks}")
        lines.append("label rot")
        lines.append(f"displace_atoms all rotate 0 0 0 0 0 1 {d!r} units box")
        lines.append("run 1")
        lines.append("next k")
        lines.append("jump SELF rot")
    if p.free_steps:
        lines.append("fix integr2 all nve/sphere")
        lines.append(f"run {p.free_steps}")
    return data, "\n".join(lines) + "\n"


def run(p: Probe, keep: str | None = None) -> list[dict]:
    """Thermo rows (dicts) of all runs of the probe, in order (repeated first lines dropped)."""
    exe = shutil.which("liggghts")
    if exe is None:
        raise FileNotFoundError("liggghts not on PATH")
    data, deck = _deck(p)
    with tempfile.TemporaryDirectory() as tmp:
        d = keep or tmp
        os.makedirs(d, exist_ok=True)
        open(os.path.join(d, "two.data"), "w").write(data)
        open(os.path.join(d, "in.two"), "w").write(deck)
        r = subprocess.run([exe, "-in", "in.two", "-log", "log.two", "-screen", "none"], cwd=d,
                           capture_output=True, text=True, timeout=120)
        log = open(os.path.join(d, "log.two")).read()
    if r.returncode != 0 or "ERROR" in log:
        raise RuntimeError(f"liggghts failed:\n{log[-2000:]}")
    rows, names, seen = [], None, set()
    for line in log.splitlines():
        t = line.split()
        if t and t[0] == "Step":
            names = t
            continue
        if line.startswith("Loop time"):
            names = None
            continue
        if names and len(t) == len(names):
            try:
                vals = [float(v) for v in t]
            except ValueError:
                continue
            row = dict(zip(names, vals))
            key = (int(row["Step"]), len(rows) and rows[-1]["Step"] == row["Step"])
            if rows and rows[-1]["Step"] == row["Step"]:
                rows[-1] = row          # the first line of a run repeats the last of the previous
            else:
                rows.append(row)
    return rows


# ---------------------------------------------------------------- the probes

def probe_restitution():
    """Head-on elastic-linear collision (k1 = k2, kc = 0, mu = 0) with the mapped e, and the
    damping force at the first contact step for two sizes at that same e."""
    out = {}
    m = mass()
    e = restitution_for_gamma(GN, m / 2)
    v = 0.05
    p = Probe(delta=-2e-6, v1=(v, 0, 0), v2=(-v, 0, 0), integrate=True, steps=400, kn2k1=1.0, kn2kc=0.0,
              mu=0.0, rmu=0.0, e=e)
    rows = run(p)
    out["e_set"] = e
    out["e_measured"] = (rows[-1]["vx2"] - rows[-1]["vx1"]) / (2 * v)
    # linear spring-dashpot with k1 and gamma_n: the analytic restitution
    meff = m / 2
    eta = GN / (2 * meff)
    w = math.sqrt(K1 / meff - eta ** 2)
    out["e_lsd"] = math.exp(-eta * math.pi / w)
    # the damping force at fixed overlap and approach speed: gamma_n = (F - k1 delta)/v_n
    for label, a in (("a0", A), ("2a0", 2 * A)):
        delta = 1e-6
        p = Probe(a=a, delta=delta, v1=(v, 0, 0), v2=(-v, 0, 0), steps=0, kn2k1=1.0, kn2kc=0.0, mu=0.0,
                  rmu=0.0, e=e)
        f = -run(p)[0]["fx1"]           # force on 1 along -x (= n) is repulsive
        out[f"gamma_n_{label}"] = (f - K1 * delta) / (2 * v)
    return out


def probe_rolling(torsion="off", rho=RHO, e=None, rv=None, steps=20, w=0.01):
    """Pure relative rolling about y (sphere 1 spins +w, sphere 2 -w): no sliding (equal radii),
    the rolling torque on sphere 1 per step.  Returns spring rate and damping coefficient."""
    p = Probe(w1=(0, w, 0), w2=(0, -w, 0), steps=steps, torsion=torsion, rho=rho, e=e, rv=rv)
    rows = run(p)
    t = [r["tqy1"] for r in rows]
    rate = (t[-1] - t[-2]) / DT          # d torque / dt = -kr * 2w
    damp = t[0] - rate * DT              # torque at step 0 = -(kr dt 2w + c 2w): damping part
    return {"kr": -rate / (2 * w), "c_roll": -damp / (2 * w), "tq": t, "rows": rows}


def probe_twist(torsion="on", steps=20, w=0.01):
    p = Probe(w1=(w, 0, 0), w2=(-w, 0, 0), steps=steps, torsion=torsion)
    rows = run(p)
    t = [r["tqx1"] for r in rows]
    rate = (t[-1] - t[-2]) / DT
    return {"ko": -rate / (2 * w), "c_twist": -(t[0] - rate * DT) / (2 * w), "tq": t, "rows": rows}


def probe_roll_and_twist_slip(torsion="on", steps=800, w=10.0):
    """Rolling (about y) and twisting (about x) at once, long enough for both to slip."""
    p = Probe(w1=(w, w, 0), w2=(-w, -w, 0), steps=steps, torsion=torsion)
    rows = run(p)
    r = rows[-1]
    f_n = -rows[-1]["fx1"]
    # rolling_model_luding.h:325: limit rmu |F_n + k_c delta| reff, reff = a/2
    cap = 0.2 * abs(f_n + KC * 1e-5) * A / 2
    return {"tq_roll": abs(r["tqy1"]), "tq_twist": abs(r["tqx1"]), "f_n": f_n, "cap": cap,
            "tq_total": math.hypot(r["tqx1"], r["tqy1"])}


def probe_frame_rotation(steps=20, w=0.01, deg=90.0, chunks=45, free_steps=0):
    """Load the rolling spring (torsion off), stop the spins, then turn the pair rigidly by
    `deg` about z in `chunks` one-step runs: the stored rolling torque keeps its direction."""
    p = Probe(w1=(0, w, 0), w2=(0, -w, 0), steps=steps, torsion="off", rotate_deg=deg,
              rotate_chunks=chunks, free_steps=free_steps)
    rows = run(p)
    before, after = rows[steps], rows[steps + chunks]
    n_after = (after["x1"], after["y1"], 0.0)
    nn = math.hypot(*n_after[:2])
    tq = (after["tqx1"], after["tqy1"], after["tqz1"])
    tq_along_n = (tq[0] * n_after[0] + tq[1] * n_after[1]) / nn
    out = {"tq_before": (before["tqx1"], before["tqy1"], before["tqz1"]), "tq_after": tq,
           "n_after": tuple(c / nn for c in n_after), "tq_along_n": tq_along_n}
    if free_steps:
        # then released: the twisting torque spins the spheres up about n (nothing resists it)
        last = rows[-1]
        out["spin_about_n_after_free"] = (last["omegax1"] * n_after[0] + last["omegay1"] * n_after[1]) / nn
        out["free_time"] = free_steps * DT
        out["spin_expected"] = tq_along_n * free_steps * DT / (0.4 * mass() * A ** 2)
    return out


def probe_coulomb_tension(steps=0, vsep=2.0, vt=0.01):
    """A fresh contact pulled apart fast: f_n + k_c delta < 0.  Friction force at step 0."""
    p = Probe(delta=1e-6, v1=(-vsep / 2, vt / 2, 0), v2=(vsep / 2, -vt / 2, 0), steps=steps, mu=1.0)
    r = run(p)[0]
    return {"fn_plus_kc_delta": -r["fx1"] + KC * 1e-6, "ft": abs(r["fy1"])}


def main():
    m = mass()
    print(f"# LIGGGHTS two-sphere probes, a = {A}, rho = {RHO}, m = {m:.6g}, dt = {DT}")
    r = probe_restitution()
    print("restitution mapping:", {k: round(v, 8) for k, v in r.items()})
    for tor in ("off", "on"):
        pr = probe_rolling(tor)
        print(f"rolling, torsion {tor}: k_r(torque/angle) = {pr['kr']:.6g} (paper k_r a'^2 = "
              f"{KR * (A - 5e-6) ** 2:.6g}), damping = {pr['c_roll']:.6g} (paper gamma_r a'^2 = "
              f"{GR * (A - 5e-6) ** 2:.6g})")
    e0 = restitution_for_gamma(GN, m / 2)
    rv0 = rolling_visc_for_gamma(GR, GN, m)
    pr4 = probe_rolling("off", rho=4 * RHO, e=e0, rv=rv0)
    print(f"rolling damping at 4x density, same e and coefficient: {pr4['c_roll']:.6g}")
    pe = probe_rolling("off", e=0.5, rv=rv0)
    print(f"rolling damping at e = 0.5 instead of {e0:.4f}, same coefficient: {pe['c_roll']:.6g}")
    for tor in ("off", "on"):
        pt = probe_twist(tor)
        print(f"twist, torsion {tor}: k_o = {pt['ko']:.6g}, damping = {pt['c_twist']:.6g}")
    for tor in ("off", "on"):
        s = probe_roll_and_twist_slip(tor)
        print(f"roll+twist slip, torsion {tor}: {s}")
    fr = probe_frame_rotation(free_steps=100)
    print("frame rotation:", fr)
    print("coulomb in tension:", probe_coulomb_tension())


if __name__ == "__main__":
    main()
