"""Command line: every command's --help, its outputs, and each error case with its message."""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from luding_analysis.cli import main

FAST = ["--bootstrap", "20"]


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("command", ["inspect", "fit", "structure", "figures", "compare", "fields"])
def test_help(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main([command, "--help"])
    assert exc.value.code == 0
    assert f"usage: luding-analysis {command}" in capsys.readouterr().out


def test_top_level_help(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert all(c in out for c in ("inspect", "fit", "structure", "figures", "compare"))


def test_missing_run_dir(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "fit", str(tmp_path / "nowhere"))
    assert code == 1 and "no such run directory or log file" in err


def test_folder_without_log(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "fit", str(tmp_path))
    assert code == 1 and "no log file in" in err and "--log NAME" in err


def test_named_log_missing(run_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "inspect", str(run_dir), "--log", "log.other")
    assert code == 1 and "log file not found" in err


def test_empty_log(tmp_path: Path, fixtures: Path, capsys: pytest.CaptureFixture[str]) -> None:
    shutil.copy(fixtures / "log.empty", tmp_path / "log.lammps")
    code, _, err = run_cli(capsys, "fit", str(tmp_path))
    assert code == 1 and "is empty" in err


def test_unreadable_logs(tmp_path: Path, fixtures: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "log.lammps").write_bytes(bytes(range(256)) * 4)
    code, _, err = run_cli(capsys, "fit", str(tmp_path))
    assert code == 1 and "not a text file" in err
    code, _, err = run_cli(capsys, "fit", str(fixtures / "log.nothermo"))
    assert code == 1 and "holds no thermo output" in err


def test_log_without_needed_columns(fixtures: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "fit", str(fixtures / "log.nopressure"), "--out", "/tmp/unused-la")
    assert code == 1 and "missing column(s) p, Ek_Ep" in err and "columns present: Step Time nu e pdk" in err
    # LIGGGHTS log: p and nu come by default aliases, E_k/E_p needs the user's
    code, _, err = run_cli(capsys, "fit", str(fixtures / "log.liggghts"))
    assert code == 1 and "missing column(s) Ek_Ep" in err and "--alias" in err


def test_fit_window_with_too_few_points(big_run: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "fit", str(big_run), *FAST, "--window", "20", "20.5", "--window", "500", "2000")
    assert code == 1 and "window p in [20, 20.5] has" in err and "need at least 8" in err
    code, _, err = run_cli(capsys, "fit", str(big_run), "--window", "20", "200")
    assert code == 1 and "give --window exactly twice" in err


def test_bad_alias(big_run: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "inspect", str(big_run), "--alias", "nonsense")
    assert code == 1 and "RAW=NAME" in err


def test_inspect(fixtures: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "inspect", str(fixtures / "log.killed.lammps"))
    assert code == 0
    assert "LAMMPS 4 Feb 2025" in out and "run 1: 30 lines" in out and "NOT complete" in out
    assert "last line was cut off" in out
    code, out, _ = run_cli(capsys, "inspect", str(fixtures / "log.liggghts"), "--alias", "c_ek=Ek", "--alias", "c_ep=Ep")
    assert code == 0 and "v_p->p" in out and "derived: e, Ek_Ep" in out


def test_fit_outputs(big_run: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_cli(capsys, "fit", str(big_run), *FAST)
    assert code == 0, err
    assert "two fixed windows" in out and "best by AIC: two-branch Bauer" in out
    res = json.loads((big_run / "analysis" / "fit.json").read_text())
    assert res["curve"]["removed_quasistatic"] == 30
    assert abs(res["crossover_search"]["crossover"] / 320 - 1) < 0.05
    low = res["two_windows"]["low"]
    assert abs(low["params"]["e0"] - 0.605) < 3 * low["stderr"]["e0"]
    assert low["corr"]["e0-ns"] < -0.9
    assert set(low["e_at"]) == {"20", "50", "100", "200", "500", "1000", "1500"}
    assert res["provenance"]["runs"][0]["params"]["mu"] == 1.0
    for name in ("results.csv", "results.md", "paper_comparison.csv", "paper_comparison.md"):
        assert (big_run / "analysis" / name).stat().st_size > 200
    md = (big_run / "analysis" / "paper_comparison.md").read_text()
    assert "| e0 | 0.605 |" in md and "| hs | 1620 |" in md and "| ns | 0.766 |" in md


def test_structure(run_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_cli(capsys, "structure", str(run_dir), "--rmax", "2.5", "--bins", "50")
    assert code == 0, err
    text = (run_dir / "analysis" / "structure.csv").read_text().splitlines()
    assert len(text) == 3 and text[0].startswith("step,file,N,log_step,log_p")
    assert (run_dir / "analysis" / "gr_run_mu1.png").exists()
    code, _, err = run_cli(capsys, "structure", str(run_dir), "--steps", "12345")
    assert code == 1 and "no dump frame at step(s) 12345" in err
    code, _, err = run_cli(capsys, "structure", str(run_dir), "--dumps", "none.*")
    assert code == 1 and "no dump files" in err


def test_figures_and_compare(big_run: Path, run_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from PIL import Image

    other = tmp_path / "run_two_b"
    shutil.copytree(big_run, other)
    prov = json.loads((other / "provenance.json").read_text())
    prov["params"]["seed"] = 99
    (other / "provenance.json").write_text(json.dumps(prov))
    out = tmp_path / "figs"
    code, _, err = run_cli(capsys, "figures", str(big_run), str(other), "--out", str(out), *FAST)
    assert code == 0, err
    for stem in ("fig1_pdk_nu", "fig2_e_p_sweep", "fig3_bauer_run_two", "fig3_bauer_run_two_b"):
        assert (out / f"{stem}.png").exists() and (out / f"{stem}.pdf").exists()
        caption = (out / f"{stem}.caption.md").read_text()
        assert "## Provenance" in caption and "inputs/in.compress" in caption
    meta = Image.open(out / "fig3_bauer_run_two.png").info
    assert json.loads(meta["Provenance"])["runs"][0]["params"]["seed"] == 4711
    assert b"inputs/in.compress" in (out / "fig1_pdk_nu.pdf").read_bytes()
    cmp_out = tmp_path / "cmp"
    code, out_text, err = run_cli(capsys, "compare", str(big_run), str(other), "--out", str(cmp_out), *FAST)
    assert code == 0, err
    assert "run_two_b" in out_text and (cmp_out / "ensembles.md").exists()
    assert "| e0 | mean" not in (cmp_out / "ensembles.md").read_text()
    # two runs equal but for their seed: the ensemble mean is their common value, the spread zero
    rows = list(csv.DictReader(open(cmp_out / "ensembles.csv")))
    e0_low = next(r for r in rows if r["branch"] == "low" and r["quantity"] == "e0")
    assert int(e0_low["n_runs"]) == 2 and float(e0_low["std"]) == 0.0
    low = [r for r in csv.DictReader(open(cmp_out / "results.csv")) if r["fit"] == "window low"]
    assert len(low) == 2 and float(low[0]["e0"]) == float(low[1]["e0"]) == float(e0_low["mean"])
    assert abs(float(e0_low["mean"]) - 0.605) < 0.05   # the synthetic run's planted low branch


def test_figures_skip_a_run_without_fit(run_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The small fixture log has no quasi-static points in [20, 200]: Fig. 3 is skipped (exit 1), the rest made."""
    out = tmp_path / "figs"
    code, _, err = run_cli(capsys, "figures", str(run_dir), "--out", str(out), *FAST)
    assert code == 1 and "skipped fig3_bauer" in err and "window p in [20, 200]" in err
    for stem in ("fig1_pdk_nu", "fig2_e_p_sweep", "fig4_gr"):
        assert (out / f"{stem}.png").exists() and (out / f"{stem}.caption.md").exists()
    assert not (out / "fig3_bauer.png").exists()


def test_reduce_and_table(big_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A run folder into the results layout, and the table over it: the curves hold what the log
    holds, the fit is the fit command's, the table's row the run's e at the fixed pressures."""
    from luding_analysis.io.logs import read_log
    from luding_analysis.jobs.results import e_fixed
    from luding_analysis.io.csvtable import read_csv

    out = tmp_path / "results" / "run_two"
    code, text, err = run_cli(capsys, "reduce", str(big_run), "--out", str(out))
    assert code == 0, err
    rows = read_log(big_run / "log.lammps").concatenated()
    pnu = read_csv(out / "p_nu.csv")
    assert np.array_equal(pnu["Step"], rows["Step"]) and np.allclose(pnu["p"], rows["p"], rtol=1e-9)
    fit = json.loads((out / "fit" / "fit.json").read_text())
    assert fit["curve"]["points"] == len(read_csv(out / "e_p_loading.csv")["p"])
    info = json.loads((out / "run.json").read_text())
    assert info["id"] == "run_two" and info["fit"] is True and "two fixed windows" in (out / "fit.txt").read_text()
    code, text, err = run_cli(capsys, "table", str(tmp_path / "results"))
    assert code == 0, err
    row = next(line for line in (tmp_path / "results" / "table.md").read_text().splitlines()
               if line.startswith("| run_two |"))
    e100 = e_fixed(out)[2][0]
    assert f"{e100:.4f}" in row and abs(e100 - 0.5374) < 0.01   # the planted curve at p = 100


def test_reductions_from_two_threads_keep_their_own_text(big_run: Path, tmp_path: Path) -> None:
    """The runner reduces runs from worker threads: two reductions at once each keep their fit's
    text, and the process' stdout is still its own afterwards (an in-process redirect lost both)."""
    import sys
    import threading

    from luding_analysis.jobs.results import reduce_run

    stdout = sys.stdout
    outs = [tmp_path / "results" / f"run_{k}" for k in range(2)]
    threads = [threading.Thread(target=reduce_run, args=(big_run, out, {"id": out.name})) for out in outs]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for out in outs:
        assert "two fixed windows" in (out / "fit.txt").read_text()
        assert json.loads((out / "run.json").read_text())["fit"] is True
    assert sys.stdout is stdout


def test_luding_run_help_needs_no_catalogue(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    """luding-run --help in a folder without a catalogue (and none in the environment) says what it
    is and how to give one; without --help the missing catalogue is an error."""
    from luding_analysis.jobs import runner

    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("LUDING_CATALOGUE", raising=False)
    monkeypatch.setattr("sys.argv", ["luding-run", "--help"])
    assert runner.cli() == 0
    assert "usage: luding-run --catalogue FILE" in capsys.readouterr().out
    monkeypatch.setattr("sys.argv", ["luding-run", "status"])
    assert runner.cli() == 2
    assert "no catalogue ''" in capsys.readouterr().err
