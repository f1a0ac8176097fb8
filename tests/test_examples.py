"""The short examples in LAMMPS' manner (inputs/drum/in.drum.short, inputs/hopper/in.hopper.short,
inputs/in.compress.short) run as their headers say, on 2 ranks, and end as their reference logs
(log.25Dec26.<name>.g++.1 and .4) do: no error, nothing lost, no contact deeper than a radius, and
the same kind of state (the logs' numbers are chaotic trajectories: bands, not digits)."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from lammps_helpers import ROOT, _child_env

EXAMPLES = {   # name -> (folder it runs from, deck, what its end must show)
    # the drum's pour region reaches the box's top, where a sphere kicked upwards is lost (in.drum.short)
    "drum.short": ("inputs/drum", "in.drum.short", [r"CHECK atoms (59[5-9]|600)\b", r"CHECK deep_overlaps 0",
                                                    r"drum: contacts by type pair: .* 2-2 (\d+) \(all four modes\)"]),
    "hopper.short": ("inputs/hopper", "in.hopper.short", [r"CHECK lost 0", r"CHECK deep_overlaps 0",
                                                          r"CHECK discharged (\d+\.\d+)"]),
    "compress.short": (".", "inputs/in.compress.short", [r"compress: deep overlaps 0",
                                                         r"compress: done at nu = 0\.660000"]),
}


@pytest.mark.parametrize("name", EXAMPLES)
def test_the_example_runs_as_its_logs_say(tmp_path: Path, name: str):
    folder, deck, expected = EXAMPLES[name]
    # a copy of its folder (and of the decks it includes), so that its output stays out of the tree
    work = tmp_path / "run"
    if folder == ".":
        shutil.copytree(ROOT / "inputs", work / "inputs")
    else:
        shutil.copytree(ROOT / folder, work)
    log = tmp_path / "log.lammps"
    proc = subprocess.run(["mpirun", "-np", "2", "lmp", "-in", deck, "-log", str(log), "-nocite"], cwd=work,
                          capture_output=True, text=True, timeout=600, env=_child_env())
    text = log.read_text()
    assert proc.returncode == 0 and not re.search(r"^ERROR", text, re.M), proc.stdout[-3000:] + proc.stderr[-2000:]
    references = sorted((ROOT / deck).parent.glob(f"log.*.{name}.g++.*") if folder == "." else
                        (ROOT / folder).glob(f"log.*.{name}.g++.*"))
    assert [p.name.rsplit(".", 1)[1] for p in references] == ["1", "4"]
    for pattern in expected:
        for source in [text] + [p.read_text() for p in references]:
            m = re.search(pattern, source)
            assert m, f"{name}: '{pattern}' not at the end of a run or of its reference log"
            # a count or a mass that the run must have made (sticky contacts, the discharge)
            if m.groups():
                assert float(m.group(1)) > 0, (name, pattern, m.group(0))
