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
    assert "| μ = 1, coulomb net | no adhesion | 5 | 50–2000 |" in text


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
    assert ladder_line(_Run(mu=0.01, mu_r=0.1, drive="stress", tension_rate=0.2), path) is None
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
