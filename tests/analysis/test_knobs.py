"""The decks' knob schemas (luding_analysis.io.decks) against the decks, the docs made from them,
the run ids of every study, and provenance read through the names of the deck it names."""

from __future__ import annotations

import importlib.util
import json
import random
import re
import sys
from pathlib import Path

import pytest

from luding_analysis.io.decks import COMPRESS, PLATES, SCHEMAS, Schema, schema_for
from luding_analysis.io.provenance import PARAM_ALIASES, read_provenance
from luding_analysis.presentation.knobs import SECTIONS, current

ROOT = Path(__file__).resolve().parents[2]
INDEX = re.compile(r'^\s*variable\s+(\w+)\s+index\s+("[^"]*"|\S+)')
INCLUDE = re.compile(r"\binclude\s+(inputs/[\w${}./-]+\.in)")


def includes(deck: Path, schema: Schema) -> list[str]:
    """Every file the deck includes, at any depth, with ${knob} expanded over the knob's choices."""
    seen: list[str] = []
    todo = [deck]
    while todo:
        text = "\n".join(line for line in todo.pop().read_text().splitlines() if not line.lstrip().startswith("#"))
        for name in INCLUDE.findall(text):
            m = re.search(r"\$\{(\w+)\}", name)
            for path in ([name.replace(m[0], c) for c in schema.knob(m[1]).choices] if m else [name]):
                if path not in seen:
                    seen.append(path)
                    todo.append(ROOT / path)
    return seen


def index_variables(files: list[Path]) -> dict[str, str]:
    """NAME -> VALUE of the `variable NAME index VALUE` lines, the first definition winning (as in
    LAMMPS), less a stage's own: one redefined after `variable NAME delete` (tension.in's unloading
    targets) and a loop list advanced by `next NAME` (drive_stress.in's ptlist)."""
    out: dict[str, str] = {}
    for path in files:
        text = path.read_text()
        own = set(re.findall(r"^\s*variable\s+(\w+)\s+delete", text, re.M)) | set(re.findall(r"^\s*next\s+(\w+)", text, re.M))
        for line in text.splitlines():
            m = INDEX.match(line)
            if m and m[1] not in own:
                out.setdefault(m[1], m[2].strip('"'))
    return out


@pytest.mark.parametrize("schema", SCHEMAS, ids=lambda s: s.deck)
def test_the_schema_is_the_decks_index_lines(schema: Schema):
    deck = ROOT / schema.deck
    assert sorted(includes(deck, schema)) == sorted(schema.includes)
    deck_vars = index_variables([deck] + [ROOT / p for p in schema.includes])
    mine = {k.name: k for k in schema.knobs if k.deck}
    assert sorted(deck_vars) == sorted(mine), "knobs of the deck and of its schema differ"
    for name, text in deck_vars.items():
        knob = mine[name]
        value = text if isinstance(knob.default, str) else knob.type(text)
        assert value == knob.default, f"{schema.deck}: {name} index {text}, the schema says {knob.default!r}"
        assert not knob.choices or knob.default in knob.choices, name


def test_schemas_are_consistent():
    for schema in SCHEMAS:
        names = [k.name for k in schema.knobs]
        assert len(set(names)) == len(names) and "np" not in names and "label" not in names
        tokens = [k.token for k in schema.knobs if k.token]
        assert len(set(tokens)) == len(tokens)
        for k in schema.knobs:
            assert k.doc and (not k.joins or schema.knobs[names.index(k.joins) + 1] is k), k.name
    assert schema_for("inputs/in.plates") is PLATES and schema_for("results/x/in.compress") is COMPRESS
    assert schema_for("inputs/liggghts/in.compress_liggghts") is None


def test_the_docs_tables_are_the_schemas():
    for section in SECTIONS:
        assert current(ROOT, section) == section.make(), (
            f"{section.path}: section knobs:{section.name} is stale: run luding-analysis knobs --write")


@pytest.fixture(scope="module")
def reproduce():
    """inputs/reproduce.py, the catalogue of in.compress (it uses the package, not the reverse)."""
    spec = importlib.util.spec_from_file_location("reproduce_for_test_knobs", ROOT / "inputs" / "reproduce.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    yield module
    del sys.modules[spec.name]


def test_every_id_of_every_study_parses_back_to_its_spec(reproduce):
    studies = reproduce.studies()
    assert reproduce.DEFAULTS == COMPRESS.defaults
    for name, runs in studies.items():
        for r in runs:
            s = reproduce.parse_id(r.id)
            assert s is not None and (s.k, s.np) == (r.k, r.np), (name, r.id)
    assert len({r.id for r in studies["all"]}) == len(studies["all"])


def test_a_string_that_is_no_run_id_gives_none(reproduce):
    good = "mu0.01_mur0.1_gr0.2_N12_s4711_dtF25_un0.5at0.2_springbefore_stargets100-500_np2"
    assert reproduce.parse_id(good).id == good
    for bad in ("mu1e_x", "", "mu1e_mur0.1_gr0.2_N12_s4711", "mu1_mur0.1_gr0.2_N12_s4711_dt2e-06",
                "mu1_mur0.1_gr0.2_N12_s4711_springafter", "mu1_mur0.1_gr0.2_N12_s4711_np1",
                "mu1_mur0.1_gr0.2_N12_s4711_kc3_kc3", "mu1_mur0.1_gr0.2_N12_s4711_coulombnett",
                "mu1.0_mur0.1_gr0.2_N12_s4711", "mu1_mur0.1_gr0.2_N12_s4711_"):
        assert reproduce.parse_id(bad) is None, bad
    # nor does any mutilated id raise: it parses to the Spec it names, or to None
    rng = random.Random(25)
    alphabet = "0123456789._-+eatsNnpmu"
    for _ in range(3000):
        t = list(good)
        i = rng.randrange(len(t))
        if rng.random() < 0.5:
            del t[i]
        else:
            t.insert(i, rng.choice(alphabet))
        rid = "".join(t)
        s = reproduce.parse_id(rid)
        assert s is None or s.id == rid


def test_provenance_is_read_through_the_names_of_its_deck(tmp_path: Path):
    def read(deck: str | None, params: dict) -> dict:
        path = tmp_path / "provenance.json"
        path.write_text(json.dumps({**({"deck": deck} if deck else {}), "params": params}))
        return read_provenance(path).params

    # in.plates' tmax is its time limit, in.compress' the tension's largest strain
    assert read("inputs/in.plates", {"tmax": 20, "mur": 0.1, "ptarget": 500}) == {"tmax": 20, "mu_r": 0.1, "ptarget": 500}
    assert read("inputs/in.compress", {"tmax": 0.1, "gr": 0.2}) == {"tension_max": 0.1, "g_r": 0.2}
    assert read(None, {"gr": 0.2, "tdis": 0.1}) == {"g_r": 0.2, "disorder_time": 0.1}   # no deck: in.compress'
    assert read("inputs/liggghts/in.compress_liggghts", {"gr": 0.2}) == {"gr": 0.2}      # no schema: as written
    # the hand-kept table this replaces, still in the generated one
    old = {"gr": "g_r", "mur": "mu_r", "gb": "gamma_b", "gbr": "gamma_br", "spring": "spring_update",
           "gru": "g_r_unload", "tdis": "disorder_time"}
    assert old.items() <= PARAM_ALIASES.items() and PARAM_ALIASES == COMPRESS.aliases


def test_the_cost_model_takes_its_contact_duration_from_table_2(reproduce):
    from luding_analysis.io.decks import deck_numbers
    from luding_analysis.physics.stability import contact_duration

    t2 = deck_numbers(ROOT / "inputs" / "table2.in")
    assert (t2["a0"], t2["rho"], t2["k2"], t2["gn"]) == (5e-4, 2000.0, 100.0, 2e-4)
    # the paper's dt = 2e-6 is t_c/113 at a0 (docs/fix_dt_contact.rst)
    assert reproduce.TC0 == contact_duration(100.0, 2e-4, 2000 * 4 / 3 * 3.141592653589793 * 5e-4 ** 3 / 2)
    assert reproduce.TC0 / 2e-6 == pytest.approx(113.7, abs=0.05)
