"""Log reader on the odd cases of real LAMMPS/LIGGGHTS logs (hand-made fixtures, see fixtures/make_fixtures.py)."""

from __future__ import annotations

import gzip
from pathlib import Path

import numpy as np
import pytest

from luding_analysis.errors import LogReadError, MissingColumnsError, MissingFileError
from luding_analysis.io.logs import parse_aliases, read_log

HEADER = "Step Time nu e p pdk C Ek Ep Ek_Ep Ncontact Nslide".split()


def test_several_runs_with_warnings(fixtures: Path) -> None:
    log = read_log(fixtures / "log.compress.lammps")
    assert (log.program, log.version) == ("LAMMPS", "4 Feb 2025")
    assert [len(r) for r in log.runs] == [60, 6, 12]
    assert all(r.complete for r in log.runs)
    assert all(r.names == HEADER for r in log.runs)
    assert [w[0] for w in log.warnings] == [46, 71]  # the two WARNING lines, by line number
    run = log.runs[0]
    assert run["Step"].dtype == np.int64
    assert run["Step"][:3].tolist() == [0, 1000, 2000]
    # the warning sits between steps 6000 and 7000: no line lost around it
    assert np.all(np.diff(run["Step"]) == 1000)
    assert run["nu"][0] == 0.4 and run["e"][0] == 1.5
    assert run["nu"][-1] == pytest.approx(0.75, abs=0)
    np.testing.assert_allclose(run["e"], 1 / run["nu"] - 1, rtol=1e-7)


def test_a_compressed_log_reads_as_the_plain_one(fixtures: Path, tmp_path: Path) -> None:
    """results/<run>/ keeps its log gzip-compressed; the reader and the run-folder lookup take it."""
    from luding_analysis.io.rundir import find_log

    plain = read_log(fixtures / "log.compress.lammps")
    (tmp_path / "log.lammps.gz").write_bytes(gzip.compress((fixtures / "log.compress.lammps").read_bytes()))
    assert find_log(tmp_path).name == "log.lammps.gz"
    packed = read_log(find_log(tmp_path))
    assert [len(r) for r in packed.runs] == [len(r) for r in plain.runs]
    assert (packed.loop_steps, packed.loop_seconds, packed.version) == (plain.loop_steps, plain.loop_seconds, plain.version)
    np.testing.assert_array_equal(packed.concatenated()["p"], plain.concatenated()["p"])


def test_concatenation_drops_repeated_first_line(fixtures: Path) -> None:
    log = read_log(fixtures / "log.compress.lammps")
    rows = log.concatenated()
    assert len(rows["Step"]) == 60 + 6 + 12 - 2
    assert np.all(np.diff(rows["Step"]) > 0)
    assert rows["run"].tolist().count(2) == 11


def test_changing_columns(fixtures: Path) -> None:
    log = read_log(fixtures / "log.grow.lammps")
    assert "grow" not in log.runs[0] and "grow" in log.runs[1]
    assert log.names == HEADER + ["grow"]
    rows = log.concatenated()
    assert np.isnan(rows["grow"][:5]).all()
    # each later run repeats the previous run's last line as its first: dropped
    assert len(rows["grow"]) == 5 + 39 + 7
    assert set(rows["grow"][5:44].tolist()) == {1.0}
    assert set(rows["grow"][44:].tolist()) == {-1.0}


def test_killed_run_truncated_last_line(fixtures: Path) -> None:
    log = read_log(fixtures / "log.killed.lammps")
    assert log.truncated_last_line
    assert [r.complete for r in log.runs] == [True, False]
    assert len(log.runs[1]) == 30  # the half line is dropped, the rest kept
    assert log.runs[1]["Step"][-1] == 31000


def test_cut_line_with_newline_and_garbage(tmp_path: Path, fixtures: Path) -> None:
    text = (fixtures / "log.killed.lammps").read_text()
    # a cut line that did get its newline, then a line of binary garbage and a nan value
    lines = text.splitlines()[:-1]
    good = lines[-1].split()
    lines.append(" ".join(good[:5]))
    lines.append("\x00\x00\x00\ufffd")
    nan_line = list(good)
    nan_line[0] = str(int(good[0]) + 1000)
    nan_line[4] = "-nan"
    lines.append("   ".join(nan_line))
    path = tmp_path / "log.cut"
    path.write_text("\n".join(lines) + "\n")
    log = read_log(path)
    assert not log.truncated_last_line
    run = log.runs[1]
    assert len(run) == 31 and run.skipped_lines == 2  # the '-nan' line is a valid thermo line
    assert np.isnan(run["p"][-1]) and run["Step"][-1] == 32000 and run["Step"][-2] == 31000


def test_liggghts_default_aliases(fixtures: Path) -> None:
    log = read_log(fixtures / "log.liggghts")
    assert log.program == "LIGGGHTS"
    run = log.runs[0]
    assert {"p", "nu", "pdk", "C", "e"} <= set(run.names)
    assert run.renamed["v_p"] == "p" and run.renamed["f_grow[1]"] == "nu"
    assert run.derived == ["e"]
    np.testing.assert_allclose(run["e"], 1 / run["nu"] - 1)
    # c_ek / c_ep are not canonical (Ek, Ep): without a user alias there is no Ek_Ep
    assert "Ek_Ep" not in run


def test_user_aliases(fixtures: Path) -> None:
    aliases = parse_aliases(["c_ek=Ek", "c_ep=Ep", "KinEng=Ekin_trans"])
    run = read_log(fixtures / "log.liggghts", aliases).runs[0]
    assert {"Ek", "Ep", "Ek_Ep", "Ekin_trans"} <= set(run.names)
    np.testing.assert_allclose(run["Ek_Ep"], run["Ek"] / run["Ep"])
    with pytest.raises(ValueError, match="RAW=NAME"):
        parse_aliases(["nonsense"])


def test_user_alias_overrides_existing_column(tmp_path: Path) -> None:
    path = tmp_path / "log.x"
    path.write_text("   Step           p            v_p2     \n         0   1              2            \n"
                    "         1   3              4            \nLoop time of 1 on 1 procs for 1 steps with 1 atoms\n")
    assert read_log(path).runs[0]["p"].tolist() == [1.0, 3.0]
    assert read_log(path, {"v_p2": "p"}).runs[0]["p"].tolist() == [2.0, 4.0]


def test_errors(fixtures: Path, tmp_path: Path) -> None:
    with pytest.raises(MissingFileError, match="not found"):
        read_log(tmp_path / "nope.log")
    with pytest.raises(LogReadError, match="is empty"):
        read_log(fixtures / "log.empty")
    with pytest.raises(LogReadError, match="no thermo output"):
        read_log(fixtures / "log.nothermo")
    log = read_log(fixtures / "log.nopressure")
    with pytest.raises(MissingColumnsError, match=r"missing column\(s\) p, Ek_Ep"):
        log.require(["p", "e", "Ek_Ep"], "the e(p) curve")
    (tmp_path / "multi.log").write_text("---------------- Step        0 ----- CPU =      0.0000 (sec) ----\n"
                                        "TotEng   =    -6.7733 KinEng   =     1.4996\n")
    with pytest.raises(LogReadError, match="thermo_style multi"):
        read_log(tmp_path / "multi.log")


def test_a_set_up_run_with_another_thermo_style_is_not_the_scene(tmp_path):
    """A deck's `run 0` before its own thermo output (the polydisperse radius draw) has other
    columns: the e(p) curve comes from the runs that have its columns; a log without them is refused."""
    from luding_analysis.physics.curves import ep_curve
    from luding_analysis.errors import MissingColumnsError
    from luding_analysis.io.logs import read_log
    head = "Step Temp E_pair E_mol TotEng Press\n         0   0   0   0   0   0\nLoop time of 1e-06 on 1 procs for 0 steps with 8 atoms\n"
    scene = ("Step Time nu e p Ek_Ep grow\n" + "".join(f"{k} {k * 0.1} {0.5 + 0.01 * k} {1 / (0.5 + 0.01 * k) - 1} "
                                                    f"{10.0 * (k + 1)} 0.01 1\n" for k in range(5))
             + "Loop time of 1e-06 on 1 procs for 4 steps with 8 atoms\n")
    log = tmp_path / "log.lammps"
    log.write_text(head + scene)
    assert ep_curve(read_log(log)).p[-1] == 50.0   # the scene's rows are the curve
    log.write_text(head)
    with pytest.raises(MissingColumnsError):
        ep_curve(read_log(log))
