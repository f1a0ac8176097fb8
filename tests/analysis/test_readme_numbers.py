"""The e(p) tables of results/README.md hold the numbers of their source, results/table.md, as
printed there and rounded as the README prints them (pure Python, committed files only).

Source: the seed-ensemble table of results/table.md ("## e(p) against the paper's fitted curve",
`inputs/reproduce.py --table`): per run group its seeds and, at each fixed pressure, mean ± standard
deviation over the seeds and, in brackets, the difference to the paper's curve in %.

"e at fixed pressures (the primary comparison)", README row <- table.md row:

- paper (fitted, g_r = 0.02)                               <- paper (fitted)
- slow run, g_r = 0.02 (1 seed)                            <- mu0.01_mur0.1_gr0.02_N12_s*_un0.5at0.2
- fast, g_r = 0.2, paper's Δt (3 seeds)                    <- mu0.01_mur0.1_gr0.2_N12_s*
- fast, the fast method (3 seeds)                          <- mu0.01_mur0.1_gr0.2_N12_s*_dtF25_springbefore
- slow, g_r = 0.02, the fast method, `coulomb net` (1 seed) <- mu0.01_mur0.1_gr0.02_N12_s*_dtF25_springbefore_coulombnet
- fast, the fast method, `coulomb net` (3 seeds)           <- mu0.01_mur0.1_gr0.2_N12_s*_dtF25_springbefore_coulombnet

each cell's e, its ± and its % from the same cell of the source; "n/a" where the source's cell is
empty; "(x fit)" (the slow `coulomb net` run at p = 20 and 50) from that run's own low branch,
whose committed record is table.md's per-run table (column "e0/hs/ns low", three significant
digits): x must be what e0 exp(-(p/h_s)^n_s) gives for some parameters that print so.

"Why the project's e lies above the paper's: one model detail at a time", README row <- table.md
row (e at p = 100 ... 1500):

- μ = 0.01: Table 2, the page's conventions (`coulomb repulsive`) <- mu0.01_mur0.1_gr0.2_N12_s*_dtF25_springbefore (the μ = 0.01 reference)
- no rotational background damping (γ_br = 0)              <- mu0.01_mur0.1_gr0.2_N12_s*_dtF25_gbr0_springbefore
- rolling/torsion lever arm a/2 (...)                      <- mu0.01_mur0.1_gr0.2_N12_s*_dtF25_springbefore_lever0.5
- three times longer disordering (0.3 t_u)                 <- mu0.01_mur0.1_gr0.2_N12_s*_dtF25_springbefore_tdis0.3
- Coulomb limit from the net normal force (`coulomb net`)  <- mu0.01_mur0.1_gr0.2_N12_s*_dtF25_springbefore_coulombnet
- paper (fitted)                                           <- paper (fitted)
- μ = 1: Table 2, the page's conventions (`coulomb repulsive`) <- mu1_mur0.1_gr0.2_N12_s*_dtF25_springbefore (the μ = 1 reference)
- no rotational background damping                         <- mu1_mur0.1_gr0.2_N12_s*_dtF25_gbr0_springbefore
- rolling/torsion lever arm a/2                            <- mu1_mur0.1_gr0.2_N12_s*_dtF25_springbefore_lever0.5
- Coulomb limit from the net normal force (`coulomb net`)  <- mu1_mur0.1_gr0.2_N12_s*_dtF25_springbefore_coulombnet

each e and ± from the source's cell; a variant's % is its change against its block's reference
row, (source mean / reference's source mean − 1), from the two means as table.md prints them.
Seed counts in the labels ("(3 seeds)", "(1 seed)", the header's "(3 seeds each)") are the
source's seeds column; the pressures of the headers are the source's.
"""

from __future__ import annotations

import math
import re
from decimal import ROUND_HALF_UP, Decimal
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "results" / "README.md"
TABLE = ROOT / "results" / "table.md"

FIXED = "### e at fixed pressures (the primary comparison)"
DETAILS = "### Why the project's e lies above the paper's: one model detail at a time"
ENSEMBLES = "## e(p) against the paper's fitted curve"

G = "mu0.01_mur0.1_gr0.2_N12_s*"
G1 = "mu1_mur0.1_gr0.2_N12_s*"
FIXED_ROWS = {
    "paper (fitted, g_r = 0.02)": "paper (fitted)",
    "slow run, g_r = 0.02 (1 seed)": "mu0.01_mur0.1_gr0.02_N12_s*_un0.5at0.2",
    "fast, g_r = 0.2, paper's Δt (3 seeds)": G,
    "fast, the fast method (3 seeds)": G + "_dtF25_springbefore",
    "slow, g_r = 0.02, the fast method, `coulomb net` (1 seed)": "mu0.01_mur0.1_gr0.02_N12_s*_dtF25_springbefore_coulombnet",
    "fast, the fast method, `coulomb net` (3 seeds)": G + "_dtF25_springbefore_coulombnet",
}
# (README label, source row, True for a block's reference row)
DETAIL_ROWS = [
    ("μ = 0.01: Table 2, the page's conventions (`coulomb repulsive`)", G + "_dtF25_springbefore", True),
    ("no rotational background damping (γ_br = 0)", G + "_dtF25_gbr0_springbefore", False),
    ("rolling/torsion lever arm a/2 (as granular's R_eff and LIGGGHTS)", G + "_dtF25_springbefore_lever0.5", False),
    ("three times longer disordering (0.3 t_u)", G + "_dtF25_springbefore_tdis0.3", False),
    ("Coulomb limit from the net normal force (`coulomb net`)", G + "_dtF25_springbefore_coulombnet", False),
    ("paper (fitted)", "paper (fitted)", False),
    ("μ = 1: Table 2, the page's conventions (`coulomb repulsive`)", G1 + "_dtF25_springbefore", True),
    ("no rotational background damping", G1 + "_dtF25_gbr0_springbefore", False),
    ("rolling/torsion lever arm a/2", G1 + "_dtF25_springbefore_lever0.5", False),
    ("Coulomb limit from the net normal force (`coulomb net`)", G1 + "_dtF25_springbefore_coulombnet", False),
]

NUM = r"[+\-]?\d+(?:\.\d+)?"
# a README cell: "0.612", "0.548 ± 0.004", "0.679 (+16.1 %)", "0.548 ± 0.004 (+2.0 %)"
README_CELL = re.compile(rf"^(?P<v>{NUM})(?: ± (?P<s>{NUM}))?(?: \((?P<pct>{NUM}) %\))?$")
README_FIT = re.compile(rf"^\((?P<v>{NUM}) fit\)$")
# a table.md cell: "0.6596±0.0040 (+16.9±0.7)", "0.6786 (+16.1)", "0.5845"
SOURCE_CELL = re.compile(rf"^~?(?P<v>{NUM})(?:±(?P<s>{NUM}))?(?: \((?P<pct>{NUM})(?:±{NUM})?\))?$")


def clean(cell: str) -> str:
    return cell.strip().replace("**", "").replace("−", "-").strip()


def section_table(text: str, heading: str) -> list[list[str]]:
    """The first Markdown table after `heading`: its rows as cells (the separator line dropped)."""
    lines = text.splitlines()
    start = lines.index(heading)
    rows, inside = [], False
    for line in lines[start + 1:]:
        if line.startswith("|"):
            inside = True
            if not re.match(r"^\|[-:| ]+\|$", line):
                rows.append([c.strip() for c in line.strip().strip("|").split("|")])
        elif inside or line.startswith("#"):
            break
    assert rows, f"no table after {heading!r}"
    return rows


def source() -> tuple[list[float], dict[str, tuple[str, list[str]]], dict[str, list[str]]]:
    """table.md: the ensemble table's pressures and rows (group -> (seeds, cells)), and the
    per-run table's rows by run id."""
    text = TABLE.read_text()
    rows = section_table(text, ENSEMBLES)
    pressures = [float(re.match(r"e\((\d+)\)", h).group(1)) for h in rows[0][2:]]
    groups = {r[0]: (r[1], r[2:]) for r in rows[1:]}
    first = section_table(text, text.splitlines()[0])
    head = first[0]
    runs = {r[0]: dict(zip(head, r)) for r in first[1:]}
    return pressures, groups, runs


def rounded(value: str | Decimal, like: str) -> Decimal:
    """value rounded half up to the decimals of `like` (as the README prints it)."""
    exponent = Decimal(like).as_tuple().exponent
    return Decimal(value).quantize(Decimal(1).scaleb(exponent), rounding=ROUND_HALF_UP)


def seeds_in(label: str) -> str | None:
    m = re.search(r"\((\d+) seeds?( each)?\)", label)
    return m.group(1) if m else None


def check_value(where: str, readme: str, src: str | None) -> list[str]:
    """A README number against the source's number as printed, rounded as the README prints."""
    if src is None:
        return [f"{where}: README prints {readme}, the source has none"]
    if rounded(src, readme) != Decimal(readme):
        return [f"{where}: README {readme}, source {src} (rounds to {rounded(src, readme)})"]
    return []


def fit_interval(params: str, p: float) -> tuple[float, float]:
    """The range of e0 exp(-(p/hs)^ns) over the parameters that print as `params` ("e0/hs/ns",
    three significant digits each); the law is monotonic in each, so the corners bound it."""
    values = [float(x) for x in params.split("/")]
    halves = [0.5 * 10 ** (math.floor(math.log10(abs(v))) - 2) for v in values]
    corners = [[v + sgn * h for v, h, sgn in zip(values, halves, signs)]
               for signs in [(a, b, c) for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)]]
    e = [e0 * math.exp(-((p / hs) ** ns)) for e0, hs, ns in corners]
    return min(e), max(e)


def fixed_pressure_problems() -> list[str]:
    pressures, groups, runs = source()
    rows = section_table(README.read_text(), FIXED)
    problems = []
    assert [float(x) for x in rows[0][1:]] == pressures, "the README's pressures are not table.md's"
    labels = [r[0] for r in rows[1:]]
    assert sorted(labels) == sorted(FIXED_ROWS), f"README rows not mapped to a source row: {set(labels) ^ set(FIXED_ROWS)}"
    for row in rows[1:]:
        label, group = row[0], FIXED_ROWS[row[0]]
        seeds, cells = groups[group]
        if seeds_in(label) and seeds_in(label) != seeds:
            problems.append(f"{label}: {seeds_in(label)} seeds in the README, {seeds} in table.md ({group})")
        for p, mine, theirs in zip(pressures, row[1:], cells):
            where = f"{label} at p = {p:g} ({group})"
            mine, theirs = clean(mine), clean(theirs)
            if mine == "n/a":
                if theirs:
                    problems.append(f"{where}: README n/a, source {theirs}")
                continue
            fit = README_FIT.match(mine)
            if fit:
                (run,) = [r for r in runs if re.fullmatch(re.escape(group).replace(r"\*", r"\d+"), r)]
                lo, hi = fit_interval(runs[run]["e0/hs/ns low ; high"].split(";")[0].strip(), p)
                v, h = float(fit["v"]), 0.5 * 10 ** Decimal(fit["v"]).as_tuple().exponent
                if not (v - h <= hi and v + h >= lo):
                    problems.append(f"{where}: README fit {fit['v']}, the low branch of {run} gives {lo:.4f}–{hi:.4f}")
                continue
            found, m, s = cell_problems(where, mine, theirs)
            problems += found
            if s and m["pct"]:
                problems += check_value(where + " %", m["pct"], s["pct"])
    return problems


def cell_problems(where: str, mine: str, theirs: str) -> tuple[list[str], re.Match, re.Match | None]:
    """A README cell against its source cell: the value and its ± as printed; the matches back."""
    m, s = README_CELL.match(mine), SOURCE_CELL.match(theirs)
    assert m, f"{where}: README cell {mine!r} not understood"
    if not s:
        return [f"{where}: README {mine}, source cell {theirs!r}"], m, None
    problems = check_value(where, m["v"], s["v"])
    if m["s"]:
        problems += check_value(where + " ±", m["s"], s["s"])
    return problems, m, s


def detail_problems() -> list[str]:
    pressures, groups, _ = source()
    rows = section_table(README.read_text(), DETAILS)
    mine_p = [float(re.match(r"e\((\d+)\)", h).group(1)) for h in rows[0][1:]]
    columns = [pressures.index(p) for p in mine_p]
    each = seeds_in(rows[0][0])
    labels = [r[0] for r in rows[1:]]
    expected = [label for label, _, _ in DETAIL_ROWS]
    assert [clean(x) for x in labels] == [clean(x) for x in expected], "README rows not mapped to a source row"
    problems, reference = [], None
    for row, (label, group, is_reference) in zip(rows[1:], DETAIL_ROWS):
        seeds, cells = groups[group]
        cells = [clean(cells[j]) for j in columns]
        if group != "paper (fitted)" and each and seeds != each:
            problems.append(f"{label}: 3 seeds each in the README, {seeds} in table.md ({group})")
        if is_reference:
            reference = cells
        for k, (p, mine) in enumerate(zip(mine_p, row[1:])):
            where = f"{label} at p = {p:g} ({group})"
            found, m, s = cell_problems(where, clean(mine), cells[k])
            problems += found
            if s and m["pct"]:
                ref = SOURCE_CELL.match(reference[k])["v"]
                change = (Decimal(s["v"]) / Decimal(ref) - 1) * 100
                problems += check_value(f"{where} % against {ref}", m["pct"], str(change))
    return problems


def test_the_readme_prints_the_fixed_pressure_table_of_table_md():
    problems = fixed_pressure_problems()
    assert not problems, "\n".join(problems)


def test_the_readme_prints_the_model_details_of_table_md():
    problems = detail_problems()
    assert not problems, "\n".join(problems)


def test_a_changed_readme_number_is_caught(monkeypatch: pytest.MonkeyPatch):
    """One digit changed in each table is reported (the checks read what they claim to)."""
    text = README.read_text()
    for old, new in (("| 0.640 (+13.4 %) |", "| 0.641 (+13.4 %) |"), ("| 0.5510 (−0.5 %) |", "| 0.5510 (−0.6 %) |")):
        assert text.count(old) == 1
        changed = text.replace(old, new)
        monkeypatch.setattr(Path, "read_text", lambda self, *a, _t=changed, **k: _t if self == README
                            else Path.read_bytes(self).decode())
        assert fixed_pressure_problems() + detail_problems(), f"{new} not caught"
