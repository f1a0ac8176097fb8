"""LIGGGHTS 3.8.0 peer (docs/liggghts.md): the restitution mapping, the defects of its luding
rolling/torsion code on two-sphere cases, and a short scene run read by the analysis package.

Needs Debian's `liggghts` on PATH (skipped otherwise).  About 30 s.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from lammps_helpers import load_script

ROOT = Path(__file__).resolve().parents[1]
tp = load_script(ROOT / "inputs" / "liggghts" / "two_particle.py", "two_particle")

pytestmark = pytest.mark.skipif(shutil.which("liggghts") is None, reason="liggghts not installed")

M = tp.mass()
A_PRIME = tp.A - 0.5 * 1e-5          # a' = a - delta/2 at the probes' overlap


def test_restitution_mapping_gives_gamma_n_and_scales_with_sqrt_mass():
    r = tp.probe_restitution()
    # the e that LIGGGHTS' formula (normal_model_luding.h:137) turns into gamma_n = 2e-4 ...
    assert r["gamma_n_a0"] == pytest.approx(tp.GN, rel=1e-6)
    # ... is the restitution of the linear spring-dashpot with k1 and that gamma_n
    assert r["e_set"] == pytest.approx(r["e_lsd"], rel=1e-12)
    assert r["e_measured"] == pytest.approx(r["e_lsd"], abs=5e-3)   # time discretisation
    # the consequence: at fixed e, gamma_n grows as sqrt(m_eff) (x sqrt(8) at twice the radius)
    assert r["gamma_n_2a0"] / r["gamma_n_a0"] == pytest.approx(math.sqrt(8), rel=1e-6)


def test_rolling_mapping_torsion_off():
    r = tp.probe_rolling("off")
    # coeffRollingStiffness = 4 k_r/k1: torque stiffness k_r a^2 (paper: k_r a'^2, 2 % apart here)
    assert r["kr"] == pytest.approx(tp.KR * tp.A ** 2, rel=1e-6)
    assert r["kr"] == pytest.approx(tp.KR * A_PRIME ** 2, rel=0.03)
    # coefficientRollingViscousDamping mapped for this mass: gamma_r a^2
    assert r["c_roll"] == pytest.approx(tp.GR * tp.A ** 2, rel=1e-6)


def test_defect_torsion_on_drops_rolling_damping():
    # rolling_model_luding.h:240 passes r_torque to calcTorTorque: the torsion result
    # overwrites the rolling torque, whose viscous part is lost
    off, on = tp.probe_rolling("off"), tp.probe_rolling("on")
    assert on["kr"] == pytest.approx(off["kr"], rel=1e-9)
    assert off["c_roll"] == pytest.approx(tp.GR * tp.A ** 2, rel=1e-6)
    assert abs(on["c_roll"]) < 1e-6 * off["c_roll"]
    tw = tp.probe_twist("on")
    assert tw["ko"] == pytest.approx(tp.KR * tp.A ** 2, rel=1e-6)      # torsion itself works
    assert tp.probe_twist("off")["ko"] == 0.0


def test_defect_rolling_and_torsion_share_one_spring_and_one_limit():
    # c_tor_history = &contact_history[history_offset] (lines 297, 357): the same three values
    # as the rolling spring, so with torsion on one spring holds the whole relative rotation
    # and one Coulomb limit caps rolling and torsion together
    off = tp.probe_roll_and_twist_slip("off")
    on = tp.probe_roll_and_twist_slip("on")
    assert off["tq_roll"] == pytest.approx(off["cap"], rel=1e-9)     # rolling slips at its limit
    assert on["tq_total"] == pytest.approx(on["cap"], rel=1e-9)      # both together at one limit
    assert on["tq_roll"] < 0.75 * on["cap"] and on["tq_twist"] < 0.75 * on["cap"]
    # the paper (docs/pair_luding.rst): each mode its own limit -> |total| = sqrt(2) cap


def test_defect_rolling_spring_not_turned_with_the_contact():
    # calcRollTorque (lines 286-348) never projects the stored torque on the new tangent
    # plane: after a rigid 90-degree turn of the pair the rolling torque points along n,
    # a twisting torque although torsion is off
    r = tp.probe_frame_rotation(free_steps=100)
    before = math.sqrt(sum(c * c for c in r["tq_before"]))
    assert before > 0
    assert abs(r["tq_along_n"]) == pytest.approx(before, rel=1e-9)
    # released, the pair spins up about n at torque/inertia: an energy source (the cause of the
    # spin-up of the torsion-off scene, docs/liggghts.md); the paper's spring stays tangential
    assert r["spin_about_n_after_free"] == pytest.approx(r["spin_expected"], rel=1e-6)
    assert abs(r["spin_about_n_after_free"]) > 1e-3


def test_defect_rolling_damping_is_not_a_viscosity():
    # line 343: gammat * coefficientRollingViscousDamping * 2 sqrt(I kr): proportional to the
    # normal damping (so to m_eff at fixed e, and to the restitution) and to sqrt(m)
    e0 = tp.restitution_for_gamma(tp.GN, M / 2)
    rv0 = tp.rolling_visc_for_gamma(tp.GR, tp.GN, M)
    base = tp.probe_rolling("off", e=e0, rv=rv0)["c_roll"]
    heavy = tp.probe_rolling("off", rho=4 * tp.RHO, e=e0, rv=rv0)["c_roll"]
    assert heavy / base == pytest.approx(4.0, rel=1e-6)            # paper: 1 (gamma_r a'^2)
    lossy = tp.probe_rolling("off", e=0.5, rv=rv0)["c_roll"]
    ratio = tp.gamma_for_restitution(0.5, M / 2) / tp.gamma_for_restitution(e0, M / 2)
    assert lossy / base == pytest.approx(ratio, rel=1e-6)           # paper: 1


def test_defect_friction_limit_in_tension_uses_abs():
    # tangential_model_luding_tn.h:145 and rolling_model_luding.h:325: mu |F_n + k_c delta|;
    # the paper's limit max(0, f_n + k_c delta) is 0 for a contact pulled apart this fast
    r = tp.probe_coulomb_tension()
    assert r["fn_plus_kc_delta"] < 0
    assert r["ft"] > 0


def test_short_scene_is_read_by_the_analysis_package(tmp_path):
    from luding_analysis.physics.curves import ep_curve
    from luding_analysis.physics.runs import load_run

    out = tmp_path / "lig"
    env = dict(os.environ)
    r = subprocess.run(["bash", str(ROOT / "inputs/liggghts/run_liggghts.sh"), str(out), "--quick",
                        "-var", "mu", "0.01"], cwd=ROOT, env=env, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (out / "log.liggghts").exists() and (out / "provenance.json").exists()
    run = load_run(out)
    assert run.log.program == "LIGGGHTS"
    for col in ("Step", "Time", "nu", "e", "p", "pdk", "C", "Ek", "Ep", "Ek_Ep", "Ncontact", "grow"):
        assert col in run.log.names, col
    assert run.prov.params["mu"] == 0.01 and run.prov.params["g_r"] == 2.0
    assert run.prov.raw["units"]["si"]["k2"] == pytest.approx(1e8)   # both unit systems
    curve = ep_curve(run.log, quasistatic=False)
    assert len(curve) > 50
    assert curve.nu.max() == pytest.approx(0.75, abs=1e-5)
    assert curve.p.max() > 100
    # the columns mean what the analysis reads them as: e = 1/nu - 1, p d/k with d = 2a(nu) at
    # fixed particle number (a = a0 (nu/nu0)^(1/3)), E_k/E_p the ratio of its columns
    rows = run.log.concatenated()
    ok = rows["Ep"] > 0
    np.testing.assert_allclose(rows["e"], 1 / rows["nu"] - 1, rtol=1e-6)
    nu0 = 216 * 4 / 3 * np.pi * 5e-4 ** 3 / (6 * 0.025 / 12) ** 3
    d = 2 * 5e-4 * (rows["nu"] / nu0) ** (1 / 3)
    loaded = rows["p"] > 1
    np.testing.assert_allclose(rows["pdk"][loaded], rows["p"][loaded] * d[loaded] / 100, rtol=1e-5)
    np.testing.assert_allclose(rows["Ek_Ep"][ok], rows["Ek"][ok] / rows["Ep"][ok], rtol=1e-5)
