"""Studies declared as data (luding_analysis.studies.catalogue): the grammar of a studies file and
its errors, which name the study, the knob and the value."""

from __future__ import annotations

from pathlib import Path

import pytest

from luding_analysis.studies.catalogue import CatalogueError, load_catalogue

HEAD = """
[seeds]
two = [1, 2]
[methods]
FAST = {spring = "before", dtF = 25}
"""


def load(tmp_path: Path, text: str):
    path = tmp_path / "studies.toml"
    path.write_text(HEAD + text)
    return load_catalogue(path)


def test_axes_are_a_product_in_order_with_zipped_and_table_axes(tmp_path: Path):
    st = load(tmp_path, """
[study.a]
method = "FAST"
knobs = {mu = 1}
note = "mu {mu:g} {coulomb} np {np} s{seed} {label}"
[study.a.each]
"N,np" = [[8, 1], [24, 2]]
switch = [{label = "plain"}, {coulomb = "net", label = "net"}]
seed = "two"
""")
    runs = st["a"]
    assert len(runs) == 8
    assert runs[0].knobs == {"spring": "before", "dtF": 25.0, "mu": 1.0, "N": 8, "seed": 1} and runs[0].np == 1
    assert [r.note for r in runs[:3]] == ["mu 1 repulsive np 1 s1 plain", "mu 1 repulsive np 1 s2 plain",
                                         "mu 1 net np 1 s1 net"]
    assert runs[-1].np == 2 and runs[-1].knobs["N"] == 24 and runs[-1].knobs["coulomb"] == "net"


def test_unions_and_all(tmp_path: Path):
    st = load(tmp_path, """
[[study.a]]
knobs = {mu = 1}
note = "first"
[[study.a]]
knobs = {mu = 2}
note = "second"
[study.b]
knobs = {mu = 1.0, kc = 100}
note = "b"
[study.ab]
union = ["a", "b"]
[study.quick]
knobs = {N = 6}
[all]
except = ["quick"]
""")
    assert [r.note for r in st["a"]] == ["first", "second"]
    # b's run is a's first (kc = 100 is the default): a union keeps its place and the last note,
    # all the first note; quick stays out of all
    assert [r.note for r in st["ab"]] == ["b", "second"]
    assert [r.note for r in st["all"]] == ["first", "second"]


@pytest.mark.parametrize("block, words", [
    ("knobs = {muu = 1}", ["'s'", "muu", "1"]),                          # unknown knob
    ("knobs = {mu = 'x'}", ["'s'", "mu", "'x'", "float"]),               # wrong type
    ("knobs = {seed = 1.5}", ["'s'", "seed", "1.5", "int"]),
    ("knobs = {mu = true}", ["'s'", "mu", "True"]),
    ("knobs = {coulomb = 'nett'}", ["'s'", "coulomb", "'nett'", "repulsive"]),   # not one of the choices
    ("method = 'SLOW'", ["'s'", "unknown method", "'SLOW'", "FAST"]),
    ("each.seed = 'three'", ["'s'", "seed", "'three'", "two"]),          # no such seed list
    ("each.kc = [1, 'a']", ["'s'", "kc", "'a'"]),
    ("each.'mu,mur' = [[1, 0.1], [2]]", ["'s'", "mu,mur", "[2]"]),
    ("method = 'FAST'\nknobs = {dtF = 10}", ["'s'", "dtF", "twice"]),
    ("knobs = {np = 0}", ["'s'", "np", "0"]),
    ("note = '{muu}'", ["'s'", "note", "muu"]),
    ("nots = 'x'", ["'s'", "nots"]),
])
def test_a_bad_block_names_the_study_the_knob_and_the_value(tmp_path: Path, block: str, words: list[str]):
    with pytest.raises(CatalogueError) as err:
        load(tmp_path, f"[study.s]\n{block}\n")
    for w in words:
        assert w in str(err.value), (w, str(err.value))


def test_a_bad_method_or_reference_is_an_error(tmp_path: Path):
    with pytest.raises(CatalogueError, match="method 'BAD': unknown knob dtf = 1"):
        load(tmp_path, "[methods.BAD]\ndtf = 1\n")
    with pytest.raises(CatalogueError, match="union .*'nothing'"):
        load(tmp_path, "[study.u]\nunion = ['nothing']\n")
    with pytest.raises(CatalogueError, match="except names no study"):
        load(tmp_path, "[all]\nexcept = ['nothing']\n")
