"""The styles' doc pages in LAMMPS' format (docs/*.rst, issue 38): each parses as reStructuredText
without a warning, opens with the `.. index::` entries of its styles and has LAMMPS' sections in
LAMMPS' order; every keyword and block that the style's parser accepts (read from its C++ source)
is in its Syntax section; and its Examples run in LAMMPS (after a set-up of atoms they take for
granted, then `run 0`)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from lammps_helpers import ROOT, close_all, new_lammps

DOCS = ROOT / "docs"
PLUGIN = ROOT / "plugin"

# page -> (index entries, the parsers' sources, the sections between Description and Restrictions)
PAGES = {
    "pair_luding": (["pair_style luding", "pair_style luding/omp", "pair_style luding/kk"],
                    ["luding_model.cpp", "luding_coeffs.cpp"],
                    ["Mixing, shift, table, tail correction, restart, rRESPA info", "KOKKOS: luding/kk"]),
    "fix_wall_luding": (["fix wall/luding", "fix wall/luding/kk"], ["fix_wall_luding.cpp", "luding_model.cpp"],
                        ["Output"]),
    "fix_grow": (["fix grow", "fix grow/kk"], ["fix_grow.cpp"],
                 ["Restart, fix_modify, output, run start/stop, minimize info"]),
    "fix_dt_contact": (["fix dt/contact"], ["fix_dt_contact.cpp"],
                       ["Restart, fix_modify, output, run start/stop, minimize info"]),
}

# what an example takes for granted: spheres of Table 2 in a box (walls: closed; growth: atom_style
# sphere 1), and after it whatever a pair style needs before `run 0`
SPHERES = """
units si
atom_style sphere {dynamic}
comm_modify vel yes
boundary {boundary}
region box block -0.005 0.005 -0.005 0.005 -0.005 0.005 units box
create_box 1 box
lattice sc 1.2e-3 origin 0.5 0.5 0.5
region start block -0.0024 0.0024 -0.0024 0.0024 0.0006 0.0036 units box
create_atoms 1 region start
set group all diameter 1e-3 density 2000
timestep 1e-6
"""
TABLE2 = "normal 20 100 100 0.05 2e-4 tangential 20 5e-5 1 1"
SET_UP = {
    "pair_luding": (SPHERES.format(dynamic="", boundary="p p p"), ""),
    "fix_wall_luding": (SPHERES.format(dynamic="", boundary="f f f") + f"pair_style luding\npair_coeff * * {TABLE2}\n", ""),
    "fix_grow": (SPHERES.format(dynamic="1", boundary="p p p") + f"pair_style luding\npair_coeff * * {TABLE2}\n", ""),
    "fix_dt_contact": (SPHERES.format(dynamic="1", boundary="p p p"), f"pair_coeff * * {TABLE2}\n"),
}


def page(name: str) -> str:
    return (DOCS / f"{name}.rst").read_text()


def sections(text: str) -> dict[str, str]:
    """Section title -> its text (titles underlined with LAMMPS' double quotes)."""
    lines = text.splitlines()
    starts = [i for i in range(1, len(lines)) if lines[i] and set(lines[i]) == {'"'} and len(lines[i]) == len(lines[i - 1])]
    return {lines[s - 1]: "\n".join(lines[s + 1:(starts[k + 1] - 1 if k + 1 < len(starts) else len(lines))])
            for k, s in enumerate(starts)}


def code_blocks(text: str) -> list[str]:
    """The LAMMPS code blocks of a text, dedented, `&` continuations joined."""
    blocks, lines = [], text.splitlines()
    for i, line in enumerate(lines):
        if line.strip() != ".. code-block:: LAMMPS":
            continue
        body = []
        for l in lines[i + 2:]:
            if l and not l.startswith("   "):
                break
            body.append(l[3:])
        blocks.append(re.sub(r"&\n\s*", " ", "\n".join(body).strip()))
    return blocks


@pytest.mark.parametrize("name", PAGES)
def test_the_page_is_lammps_rst(name: str):
    docutils = pytest.importorskip("docutils.core")
    from docutils.parsers.rst import Directive, directives

    class Index(Directive):     # Sphinx's, as LAMMPS' manual uses it: nothing to render here
        required_arguments, final_argument_whitespace = 1, True

        def run(self):
            return []

    directives.register_directive("index", Index)
    text = page(name)
    index, _, middle = PAGES[name]
    assert text.splitlines()[:len(index)] == [f".. index:: {entry}" for entry in index]
    title = index[0] + " command"
    assert f"\n{title}\n{'=' * len(title)}\n" in text
    assert list(sections(text)) == ["Syntax", "Examples", "Description", *middle, "Restrictions",
                                    "Related commands", "Default"]
    # LAMMPS' own roles and directives aside, the page is plain reStructuredText without a warning
    messages = []
    docutils.publish_doctree(text, settings_overrides={"report_level": 2, "halt_level": 5, "syntax_highlight": "none",
                                                       "warning_stream": _Collect(messages)})
    assert not messages, "".join(messages)


class _Collect:
    def __init__(self, into: list[str]):
        self.into = into

    def write(self, text: str) -> None:
        self.into.append(text)

    def flush(self) -> None:
        pass


@pytest.mark.parametrize("name", PAGES)
def test_every_keyword_of_the_parser_is_in_the_syntax(name: str):
    _, sources, _ = PAGES[name]
    code = "\n".join((PLUGIN / s).read_text() for s in sources)
    # the words a parser compares its arguments with: key == "x", style == "x", word == "x", ...
    words = set(re.findall(r'\b(?:key|style|first|word)\s*[!=]=\s*"([a-z_/]+)"', code))
    assert len(words) >= 2, words
    syntax = sections(page(name))["Syntax"]
    missing = sorted(w for w in words if not re.search(rf"\b{re.escape(w)}\b", syntax))
    assert not missing, f"{name}.rst: the Syntax section lacks {missing}"


@pytest.mark.parametrize("name", PAGES)
def test_the_examples_run(name: str):
    examples = code_blocks(sections(page(name))["Examples"])
    assert examples
    prelude, postlude = SET_UP[name]
    lines = [l.split("#")[0].strip() for block in examples for l in block.splitlines()]
    # atom_style is the set-up's (it must precede the box)
    commands = [l for l in lines if l and not l.startswith("atom_style")]
    lmp = new_lammps()
    try:
        lmp.commands_string(prelude)
        for command in commands:
            lmp.command(command)
        lmp.commands_string(postlude + "run 0\n")
    finally:
        close_all()
