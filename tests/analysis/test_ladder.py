"""The model ladder's analysis (luding_analysis.studies.ladder) on planted data: the verdict rule, the
paired comparison, the table writer and the verdicts file the end-of-run report reads."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from luding_analysis.io.provenance import Provenance
from luding_analysis.presentation.report import ladder_line, ladder_rows
from luding_analysis.studies import ladder as L

SEEDS = (4711, 4712, 4713, 4714, 4715)
P = np.geomspace(20, 2500, 400)


# the seeds' offsets: mean 0, standard deviation (ddof 1) exactly 1
Z = np.array([-2.0, -1.0, 0.0, 1.0, 2.0]) / np.sqrt(2.5)


def planted(scale: float, noise: float) -> dict[int, L.Curve]:
    """Five seeds' e(p): each the reference's seed curve plus the reference's mean times
    (scale + noise z_seed), so that the relative paired difference is `scale` at every pressure with
    the standard error noise/sqrt(5)."""
    base = [0.6 * np.exp(-(P / 1500) ** 0.8) * (1 + 0.02 * math.sin(i + 1)) for i in range(len(SEEDS))]
    mean = np.mean(base, axis=0)
    return {s: (P, base[i] + mean * (scale + noise * Z[i])) for i, s in enumerate(SEEDS)}


def reference() -> dict[int, L.Curve]:
    return planted(0.0, 0.0)


def test_the_verdict_rule():
    # not needed: shown below the tolerance; needed: shown above it; else unresolved
    assert L.verdict(0.009, 0.001, 0.01) == "not needed"
    assert L.verdict(0.05, 0.011, 0.01) == "needed"
    assert L.verdict(0.05, 0.009, 0.01) == "unresolved"
    assert L.verdict(0.011, -0.002, 0.01) == "unresolved"
    assert L.verdict(0.0299, 0.02, 0.03) == "not needed"
    # the bound exactly at the tolerance is not below it; the lower limit exactly at it not above
    assert L.verdict(0.01, 0.005, 0.01) == "unresolved"
    assert L.verdict(0.02, 0.01, 0.01) == "unresolved"
    assert L.verdict(math.nan, math.nan, 0.01) == "unresolved"


def test_planted_rungs_get_their_verdicts():
    ref = reference()
    s5 = math.sqrt(5)
    cases = {   # scale, noise -> bound = scale + 2 noise/sqrt(5), lower = scale - 2 noise/sqrt(5)
        "tiny": (0.001, 0.0005, ("not needed", "not needed")),
        "two percent": (0.02, 0.0005, ("needed", "not needed")),
        "five percent": (0.05, 0.0005, ("needed", "needed")),
        # bound 1.69 %, lower -0.09 %: not shown either way at 1 %
        "noisy, below one percent": (0.008, 0.01, ("unresolved", "not needed")),
        # the largest difference 1.2 % lies above 1 %, but less 2 sigma (0.75 %) not: unresolved
        "above one percent, not shown": (0.012, 0.005, ("unresolved", "not needed")),
        # below the tolerance, but not shown below it (bound 3.4 %): unresolved at 3 %
        "below three percent, not shown": (0.025, 0.01, ("needed", "unresolved")),
        "a negative difference": (-0.05, 0.0005, ("needed", "needed")),
    }
    for name, (scale, noise, want) in cases.items():
        r = L.compare("μ = 1, coulomb repulsive", 1.0, "repulsive", "no adhesion", planted(scale, noise), ref)
        assert r.seeds == SEEDS and (r.p_lo, r.p_hi) == pytest.approx((50, 2000)), name
        assert r.verdicts() == want, (name, r)
        assert r.bias == pytest.approx(scale, abs=1e-12), name
        assert r.worst == pytest.approx(abs(scale), abs=1e-12) and r.worst_sem == pytest.approx(noise / s5), name
        assert r.bound == pytest.approx(abs(scale) + 2 * noise / s5) and r.lower == pytest.approx(abs(scale) - 2 * noise / s5)


def test_a_rung_with_fewer_quasistatic_pressures_is_compared_where_all_are():
    ref = reference()
    late = {s: (p[p > 300], e[p > 300]) for s, (p, e) in planted(0.002, 0.0).items()}
    r = L.compare("c", 0.01, "repulsive", "no plasticity", late, ref)
    assert r.p_lo == pytest.approx(300, rel=0.02) and "from p = " in r.note


def test_the_rungs_of_the_study_are_named_from_their_knobs():
    full = dict(model="luding", rolling="on", torsion="on", kc=100.0, k1=20.0, gbr=1e-5)
    assert L.rung_of(full) == L.FULL
    assert L.rung_of({**full, "torsion": "off"}) == "torsion off"
    assert L.rung_of({**full, "rolling": "off"}) == "rolling off"
    assert L.rung_of({**full, "rolling": "off", "torsion": "off"}) == "rolling and torsion off"
    assert L.rung_of({**full, "rolling": "off", "gbr": 0.0}) == "rolling off and no rotational background damping"
    assert L.rung_of({**full, "rolling": "off", "torsion": "off", "kc": 0.0, "k1": 100.0}) == "sliding only"
    assert L.rung_of({**full, "k1": 100.0}) == "no plasticity"
    assert L.rung_of({**full, "kc": 0.0}) == "no adhesion"
    assert L.rung_of({**full, "gbr": 0.0}) == "no rotational background damping"
    assert L.rung_of({**full, "model": "granular"}) == L.PEER


def planted_ladder() -> list[L.Rung]:
    curves = {(0.01, "repulsive", L.FULL): reference(), (1.0, "net", L.FULL): reference(),
              (0.01, "repulsive", "torsion off"): planted(0.001, 0.0005),
              (0.01, "repulsive", "no adhesion"): planted(0.05, 0.0005),
              (0.01, "repulsive", L.PEER): planted(0.02, 0.0005),
              (1.0, "net", "no adhesion"): planted(0.008, 0.01)}
    return L.ladder_rungs(curves, {"torsion off": 0.8, "no adhesion": 0.97, L.PEER: 1.9})


def test_the_table_names_each_reading_and_every_verdict():
    rungs = planted_ladder()
    # the peer (no reading) stands against both cases' full models where its mu matches
    assert [(r.case, r.rung) for r in rungs] == [
        ("μ = 0.01, coulomb repulsive", "torsion off"), ("μ = 0.01, coulomb repulsive", "no adhesion"),
        ("μ = 0.01, coulomb repulsive", L.PEER), ("μ = 1, coulomb net", "no adhesion")]
    text = "\n".join(L.ladder_table(rungs))
    head = next(line for line in text.splitlines() if line.startswith("| rung"))
    assert "μ = 0.01, coulomb repulsive" in head and "μ = 1, coulomb net" in head
    row = next(line for line in text.splitlines() if line.startswith("| torsion off (torsion)"))
    assert "0.80" in row and "not needed / not needed" in row
    row = next(line for line in text.splitlines() if line.startswith("| no adhesion (adhesion)"))
    cells = [c.strip() for c in row.split("|")[1:-1]]
    assert cells[2].endswith("needed / needed") and cells[3].endswith("unresolved / not needed")
    assert "| μ = 1, coulomb net | no adhesion | 5 | e(p), 50–2000 |" in text


class _Run:
    def __init__(self, **params):
        self.prov = Provenance("x", {"coulomb": "repulsive", **params}, deck="inputs/in.compress")


def test_the_verdicts_file_gives_the_report_its_line(tmp_path: Path):
    path = L.write_verdicts(planted_ladder(), tmp_path / "verdicts.csv")
    run = _Run(mu=0.01, mu_r=0.1, g_r=0.2, kc=100, k1=20, phi_f=0.05, lever=1, drive="grow", model="luding")
    rows = ladder_rows(run, path)
    assert [r["rung"] for r in rows] == ["torsion off", "no adhesion", L.PEER]
    line = ladder_line(run, path)
    assert str(tmp_path / "table.md") in line and "coulomb repulsive" in line
    assert "not needed at 1 %: torsion; at 3 %: torsion, Luding's law" in line
    # another reading, friction, rolling coefficient, adhesion or scene: not covered
    assert ladder_line(_Run(mu=0.01, mu_r=0.1, coulomb="net"), path) is None
    assert ladder_line(_Run(mu=1, mu_r=0.1), path) is None
    assert ladder_line(_Run(mu=0.01, mu_r=0.3), path) is None
    assert ladder_line(_Run(mu=0.01, mu_r=0.1, kc=0), path) is None
    assert ladder_line(_Run(mu=0.01, mu_r=0.1, drive="stress", tension_rate=0.2, stress_targets="500"), path) is None
    assert ladder_line(_Run(mu=0.01, mu_r=0.1, drive="box"), path) is None
    assert ladder_line(run, tmp_path / "missing.csv") is None
    net = _Run(mu=1, mu_r=0.1, coulomb="net")
    assert ladder_line(net, path).endswith("not needed at 1 %: none; at 3 %: adhesion (of those left out, each rung "
                                           "alone: adhesion)")
    assert ladder_line(_Run(mu=1, mu_r=0.1, coulomb="repulsive"), path) is None


def test_the_bench_costs_are_read_as_ratios(tmp_path: Path):
    f = tmp_path / "cost.csv"
    f.write_text("variant,ns_median,ns_min,ns_max,ratio,ratio_paired,reference\n"
                 "ladder: full model,150,149,151,1,1,ladder: full model\n"
                 "ladder: torsion off,120,119,121,0.8,0.79,ladder: full model\n"
                 "luding full,150,149,151,1,1,ladder: full model\n")
    assert L.read_cost(f) == {L.FULL: 1.0, "torsion off": 0.79}
    assert L.read_cost(tmp_path / "none.csv") == {}
    json.dumps(L.read_cost(f))


# ------------------------------------------------------------------ one number per run: tension, the die

def planted_scalars(scale: float, noise: float, base: float = 40.0) -> tuple[dict[int, float], dict[int, float]]:
    """(rung, full model) per seed: the full model's values scatter by 10 % around `base`; the
    rung's differ from them by base (scale + noise z_seed), so the relative paired difference is
    `scale` with the standard error noise/sqrt(5)."""
    full = {s: base * (1 + 0.1 * math.sin(i + 1)) for i, s in enumerate(SEEDS)}
    mean = float(np.mean(list(full.values())))
    return {s: full[s] + mean * (scale + noise * Z[i]) for i, s in enumerate(SEEDS)}, full


def test_a_scalar_observable_is_compared_seed_by_seed():
    s5 = math.sqrt(5)
    for scale, noise, want in ((0.002, 0.001, ("not needed", "not needed")), (0.02, 0.001, ("needed", "not needed")),
                               (-0.3, 0.02, ("needed", "needed")), (0.02, 0.02, ("unresolved", "unresolved"))):
        rung, full = planted_scalars(scale, noise)
        r = L.compare_scalar("σ_t", 1.0, "repulsive", "torsion off", rung, full, "σ_t")
        assert r.seeds == SEEDS and r.observable == "σ_t" and r.span == "σ_t"
        assert r.bias == pytest.approx(scale, abs=1e-12) and r.bias_sem == pytest.approx(noise / s5)
        assert r.bound == pytest.approx(abs(scale) + 2 * noise / s5) and r.lower == pytest.approx(abs(scale) - 2 * noise / s5)
        assert r.verdicts() == want, (scale, noise, r)
    # the pairing matters: the full model's own 10 % scatter between seeds is not the rung's error
    rung, full = planted_scalars(0.0, 0.0)
    assert L.compare_scalar("c", 1.0, "repulsive", "x", rung, full, "K₀").bound == pytest.approx(0, abs=1e-12)
    # no strength without adhesion: -100 %, needed at both tolerances
    r = L.compare_scalar("c", 1.0, "repulsive", "no adhesion", {s: 0.0 for s in SEEDS}, full, "σ_t")
    assert r.bias == pytest.approx(-1.0) and r.verdicts() == ("needed", "needed")
    one = L.compare_scalar("c", 1, "repulsive", "x", {4711: 1.0}, full, "σ_t")
    assert "1 paired seed(s)" in one.note and one.verdicts() == ("unresolved", "unresolved")


def test_the_die_compares_its_loading_front_and_k0(tmp_path: Path):
    """Planted in.plates runs: the die ladder finds its runs by their provenance, reads e on the
    loading front and K₀ at the hold, and leaves out another scene's run."""
    def write(name: str, seed: int, e_shift: float, k0: float, **params) -> None:
        d = tmp_path / name
        d.mkdir()
        sig = np.geomspace(1, 1100, 60)
        wobble = sig * (1 - 0.3 * (np.arange(60) % 3 == 1))      # every third row falls back: not the front
        rows = ["phase,time,H,e,sigma_top,sigma_bottom,sigma_xx,sigma_yy,K0,C,Ek_Ep"]
        for i, (s, w) in enumerate(zip(sig, wobble)):
            e = 2.0 - 0.15 * math.log(s) + e_shift
            rows.append(f"load,{i},1,{e},{w if i % 3 == 1 else s},{s},0,0,0,3,0.1")
        rows.append(f"hold,61,1,1.0,1050,1050,{k0 * 1050},{k0 * 1050},{k0},4,0.01")
        rows.append("unload,62,1,1.01,10,10,1,1,0.1,3,0.01")
        (d / "plates.csv").write_text("\n".join(rows) + "\n")
        (d / "provenance.json").write_text(json.dumps({"deck": "inputs/in.plates", "params": {
            "test": "compact", "lateral": "periodic", "sides": "pair", "ptarget": 1000, "seed": seed, **params}}))

    for i, s in enumerate(SEEDS):
        write(f"die_periodic_s{s}", s, 0.01 * i, 0.15 + 0.01 * i)
        write(f"ladder_die_no_rolling_s{s}", s, 0.01 * i - 0.05, (0.15 + 0.01 * i) * 1.2, rolling="off")
    write("die_walls_s4711", 4711, 0.0, 0.2, lateral="walls")          # another scene
    write("pull_pc500_s4711", 4711, 0.0, 0.2, test="tension", ptarget=500)
    runs = L.die_runs(tmp_path)
    assert sorted(d.name for _, d in runs) == sorted([f"die_periodic_s{s}" for s in SEEDS]
                                                     + [f"ladder_die_no_rolling_s{s}" for s in SEEDS])
    rungs = L.die_rungs(runs, {"rolling off": 0.8})
    assert [(r.rung, r.observable, r.scene) for r in rungs] == [("rolling off", "e(σ_top)", "die"),
                                                                ("rolling off", "K₀", "die")]
    e_rung, k0_rung = rungs
    assert (e_rung.p_lo, e_rung.p_hi) == pytest.approx((50, 1000))
    # Δe = -0.05 at every stress: relative -0.05/e, largest where e is smallest (σ_top = 1000)
    e_1000 = 2.0 - 0.15 * math.log(1000) + 0.02
    assert e_rung.worst == pytest.approx(0.05 / e_1000, rel=1e-3) and e_rung.worst_sem == pytest.approx(0, abs=1e-9)
    assert k0_rung.bias == pytest.approx(0.2) and k0_rung.cost_ratio == 0.8
    assert [r["observable"] for r in _csv(L.write_verdicts(rungs, tmp_path / "v.csv"))] == ["e(σ_top)", "K₀"]


def _csv(path: Path) -> list[dict[str, str]]:
    import csv
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_a_tension_run_gets_the_tension_ladders_line(tmp_path: Path):
    rung, full = planted_scalars(0.002, 0.001)
    r = L.compare_scalar("σ_t after p_c = 500, μ = 1, coulomb repulsive", 1.0, "repulsive", "torsion off", rung,
                         full, "σ_t")
    r.scene = "tension"
    path = L.write_verdicts(planted_ladder() + [r], tmp_path / "verdicts.csv")
    pull = _Run(mu=1, mu_r=0.1, drive="stress", tension_rate=0.2, stress_targets="500", tension_lateral="stress")
    line = ladder_line(pull, path)
    assert str(tmp_path / "tension.md") in line and "sigma_t after p_c = 500" in line
    assert "not needed at 1 %: torsion; at 3 %: torsion" in line
    # another p_c, lateral condition or a compression at mu = 1: not this scene's line
    assert ladder_line(_Run(mu=1, mu_r=0.1, drive="stress", tension_rate=0.2, stress_targets="100"), path) is None
    assert ladder_line(_Run(mu=1, mu_r=0.1, drive="stress", tension_rate=0.2, stress_targets="500",
                            tension_lateral="fixed"), path) is None
    assert "e(p) over p = 50-2000" in ladder_line(_Run(mu=1, mu_r=0.1, coulomb="net"), path)


def test_the_drum_names_its_rungs_and_compares_the_angle(tmp_path: Path):
    scene = {"tpour": "20000", "trot": "40000", "dumpevery": "1000"}
    rough = {**scene, "grains": "rough", "model": "luding"}
    assert L.drum_rung(rough) == L.FULL
    assert L.drum_rung({**rough, "torsion": "off"}) == "torsion off"
    assert L.drum_rung({**rough, "rolling": "off"}) == "rolling off"
    assert L.drum_rung({**rough, "rolling": "off", "torsion": "off"}) == "rolling and torsion off"
    assert L.drum_rung({**rough, "k1": "10000"}) == "no plasticity"
    assert L.drum_rung({**scene, "grains": "plain", "model": "luding"}) == "sliding only"
    assert L.drum_rung({**scene, "grains": "plain", "model": "granular"}) == L.PEER
    # not the ladder's: the mixture, LIGGGHTS, another scene, two pieces at once
    assert L.drum_rung({**scene, "grains": "mixture", "model": "luding"}) is None
    assert L.drum_rung({**scene, "grains": "plain", "program": "liggghts"}) is None
    assert L.drum_rung({**rough, "trot": "2000"}) is None
    assert L.drum_rung({**rough, "k1": "10000", "rolling": "off"}) is None

    def write(name: str, seed: int, angle: float, **params) -> None:
        d = tmp_path / name
        d.mkdir()
        # the first half of the turn is not the steady part: only the second half counts
        angles = [99.0] * 20 + [angle + 0.5 * (-1) ** i for i in range(20)]
        (d / "angles.csv").write_text("step,angle_deg,bins\n" + "".join(f"{1000 * i},{a},12\n" for i, a in enumerate(angles)))
        (d / "provenance.json").write_text(json.dumps({"deck": "inputs/drum/in.drum", "params": {**params, "seed": str(seed)}}))

    for i, s in enumerate(SEEDS):
        write(f"rough_s{s}", s, 30.0 + i, **rough)
        write(f"rough_norolling_s{s}", s, 30.0 + i - 6.4, **rough, rolling="off")   # the full mean is 32: -20 %
        write(f"mixture_s{s}", s, -40.0, **scene, grains="mixture", model="luding")
    runs = L.drum_runs(tmp_path)
    assert len(runs) == 10 and {k["rung"] for k, _ in runs} == {L.FULL, "rolling off"}
    (r,) = L.drum_rungs(runs, {"rolling off": 0.8})
    assert (r.rung, r.scene, r.observable, r.seeds) == ("rolling off", "drum", "angle", SEEDS)
    assert r.bias == pytest.approx(-0.2) and r.bias_sem == pytest.approx(0, abs=1e-12)
    assert r.verdicts() == ("needed", "needed") and r.cost_ratio == 0.8


def test_the_silo_names_its_rungs():
    flow = {"stage": "flow", "seed": "4711", "D": "6.5", "kc": "0", "tflow": "35"}
    assert L.hopper_rung(flow) == L.FULL
    assert L.hopper_rung({**flow, "k1r": "1"}) == "no plasticity"
    assert L.hopper_rung({**flow, "model": "granular"}) == L.PEER
    # the fill, LIGGGHTS and adhesive discharges are not the ladder's
    assert L.hopper_rung({"stage": "fill", "seed": "4711"}) is None
    assert L.hopper_rung({**flow, "program": "liggghts"}) is None
    assert L.hopper_rung({**flow, "kc": "1000"}) is None
