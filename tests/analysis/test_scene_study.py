"""A scene study's kept runs (luding_analysis.jobs.scene_study): what keep_run writes is current for
its knobs only, and only with every product beside it."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

from luding_analysis.jobs.scene_study import is_kept, keep_run


def test_a_kept_run_is_current_for_its_knobs_only(tmp_path: Path) -> None:
    log = tmp_path / "log.lammps"
    log.write_text("LAMMPS (4 Feb 2025)\nLoop time of 1 on 2 procs for 10 steps with 5 atoms\n")
    dest = tmp_path / "results" / "D5_s1"
    knobs = {"D": "5", "seed": "1"}
    keep_run(dest, log, root=tmp_path, deck="inputs/x/in.x", knobs=knobs,
             command=["mpirun", "-np", "2", "lmp", "-in", str(tmp_path / "inputs/x/in.x")], ranks=2, version="4 Feb 2025")
    prov = json.loads((dest / "provenance.json").read_text())
    assert prov["params"] == knobs and prov["ranks"] == 2 and prov["deck"] == "inputs/x/in.x"
    assert prov["command"] == "mpirun -np 2 lmp -in inputs/x/in.x"       # paths relative to the checkout
    assert gzip.open(dest / "log.lammps.gz", "rt").read() == log.read_text()
    assert is_kept(dest, knobs) and is_kept(dest, {"D": "5"})
    assert not is_kept(dest, {"D": "6", "seed": "1"})
    assert not is_kept(dest, knobs, products=("angles.csv",))
    (dest / "angles.csv").write_text("step,angle_deg,bins\n")
    assert is_kept(dest, knobs, products=("angles.csv",))
