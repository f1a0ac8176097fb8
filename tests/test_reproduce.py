"""inputs/reproduce.py and make run's pipeline (cmake/run_main.sh) on the short deck (216 spheres,
g_r = 2): reduced outputs end to end, skip when current, resume after a kill, --check, the Slurm
job array (dry run and one task executed by bash).  The checks against every committed result (the
table of them all, the default case rerun against its committed curve) are in
tests/results/test_reproduce_committed.py (make check-results)."""

from __future__ import annotations

import gzip
import json
import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from lammps_helpers import ROOT, _child_env, load_script
from luding_analysis.io.deck_runs import COMPRESS_RUNS

R = load_script(ROOT / "inputs" / "reproduce.py", "reproduce")   # the catalogue of studies and runs

QUICK = "mu1_mur0.1_gr2_N6_s4711"   # the short deck as a run id
MAIN = [r.id for r in R.studies()["quick"]]   # QUICK=1 make run: its method, both Coulomb readings
PY = sys.executable


def env_for(tmp, **extra):
    env = _child_env()
    env.update(LUDING_RUNS=str(tmp / "runs"), LUDING_RESULTS=str(tmp / "results"), **extra)
    return env


def repro(tmp, *args, timeout=300, **extra):
    return subprocess.run([PY, str(ROOT / "inputs" / "reproduce.py"), *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=timeout, env=env_for(tmp, **extra))


@pytest.fixture(scope="module")
def main_job(tmp_path_factory):
    """make run's script with QUICK=1: run, reduce, fit, figure, comparison."""
    out = tmp_path_factory.mktemp("main")
    env = _child_env()
    env.update(OUT=str(out), QUICK="1", PROGRESS="2")
    p = subprocess.run(["bash", str(ROOT / "cmake" / "run_main.sh")], cwd=ROOT, capture_output=True, text=True,
                       timeout=300, env=env)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    return out, p.stdout


def test_main_job_writes_reduced_outputs_fit_and_figure(main_job):
    out, stdout = main_job
    assert [R.resolve_targets([m])[0].k["coulomb"] for m in MAIN] == ["repulsive", "net"]
    for rid in MAIN:
        res = out / "results" / rid
        for name in ("p_nu.csv", "e_p_loading.csv", "fit/fit.json", "fit/paper_comparison.md", "provenance.json",
                     "run.json", "log.lammps.gz", "figures/packing.png"):
            assert (res / name).is_file(), (rid, name)
        pnu = np.genfromtxt(res / "p_nu.csv", delimiter=",", names=True)
        assert pnu["nu"].max() == pytest.approx(0.75, rel=1e-8)  # the line at numax has grow = 0
        ep = np.genfromtxt(res / "e_p_loading.csv", delimiter=",", names=True)
        assert len(ep) > 50 and np.all(ep["p"] > 0)
        info = json.loads((res / "run.json").read_text())
        assert info["steps"] > 50000 and info["key"]["deck_version"] == R.deck_version()
        # make run's method ran: dt = 8e-6 and the springs first, in the reading of the run id
        prov = json.loads((res / "provenance.json").read_text())["params"]
        assert (prov["dt"], prov["dtF"], prov["spring_update"]) == (8e-6, 0, "before")
        assert prov["coulomb"] == ("net" if rid.endswith("coulombnet") else "repulsive")
        log = gzip.decompress((res / "log.lammps.gz").read_bytes()).decode()
        assert re.search(r"^timestep\s+8e-06$", log, re.M) and not re.search(r"^fix\s+dtc", log, re.M)
        assert not (res / "log.lammps").exists() and info["loop_s"] > 0
    report = out / "results" / "report"
    for name in ("report.txt", "report.json", "e_p_readings.png", "e_p_readings.caption.md"):
        assert (report / name).is_file(), name
    # printed: a progress line per run, both readings beside the paper, what was written
    for rid in MAIN:
        assert f"[{rid}] nu = " in stdout and "ETA" in stdout
    assert "'coulomb net' takes the net normal force" in stdout and "The paper's numbers follow the net" in stdout
    assert "A repulsive" in stdout and "B net" in stdout and "paper" in stdout and "1500" in stdout
    # no undetermined number shown as a result: every 'value ± error' has an error below half the value
    for v, err in re.findall(r"(-?[\d.]+(?:e[+-]?\d+)?) ± ([\d.]+(?:e[+-]?\d+)?)", stdout):
        assert float(err) <= 0.5 * abs(float(v)), (v, err)
    assert str(report / "report.txt") in stdout


def test_main_job_pictures_are_not_blank(main_job):
    from PIL import Image

    out, _ = main_job
    for rid in MAIN:
        img = np.asarray(Image.open(out / "results" / rid / "figures" / "packing.png").convert("RGB"), dtype=float)
        # spheres in many colours on white: a blank or one-colour image fails
        assert img.std() > 30 and len(np.unique(img.reshape(-1, 3), axis=0)) > 200, rid


def test_main_job_again_skips_the_simulation(main_job):
    out, _ = main_job
    env = _child_env()
    env.update(OUT=str(out), QUICK="1")
    p = subprocess.run(["bash", str(ROOT / "cmake" / "run_main.sh")], cwd=ROOT, capture_output=True, text=True,
                       timeout=120, env=env)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.count("current, skipped") == len(MAIN) and "ETA" not in p.stdout


def test_check_reproduces_the_committed_curve_and_catches_a_changed_one(main_job, tmp_path):
    out, _ = main_job
    results = tmp_path / "results"
    (results / MAIN[0]).mkdir(parents=True)
    ref = out / "results" / MAIN[0] / "p_nu.csv"
    (results / MAIN[0] / "p_nu.csv").write_text(ref.read_text())
    p = repro(tmp_path, "--check", MAIN[0], "--check-numax", "0.45")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "OK" in p.stdout and "p identical (to 1e-8) on all" in p.stdout

    # a committed curve with 40 % more pressure above nu = 0.35 is not reproduced
    lines = ref.read_text().splitlines()
    names = lines[0].split(",")
    inu, ip = names.index("nu"), names.index("p")
    bad = [lines[0]]
    for line in lines[1:]:
        v = line.split(",")
        if float(v[inu]) > 0.35:
            v[ip] = repr(float(v[ip]) * 1.4)
        bad.append(",".join(v))
    (results / MAIN[0] / "p_nu.csv").write_text("\n".join(bad) + "\n")
    p = repro(tmp_path, "--check", MAIN[0], "--check-numax", "0.45")
    assert p.returncode == 1 and "DIFFERS" in p.stdout and "p identical" not in p.stdout


def test_a_killed_run_resumes_from_its_last_restart_file(tmp_path):
    d = tmp_path / "runs" / QUICK
    proc = subprocess.Popen([PY, str(ROOT / "inputs" / "reproduce.py"), QUICK, "--progress", "1"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=env_for(tmp_path, LUDING_RSTEPS="30000"), start_new_session=True)
    t0 = time.time()
    while time.time() - t0 < 120 and not list(d.glob("restart.load.1[5-9]0000")):
        time.sleep(0.2)
    # kill once that file is whole, its step behind the log's last thermo line: LAMMPS writes a
    # restart file in place, and on a loaded machine (make test's parallel workers) a kill as the file
    # appears can cut it short, which this test is not about
    seen = max([int(f.suffix[1:]) for f in d.glob("restart.load.1[5-9]0000")], default=0)
    while time.time() - t0 < 120 and seen and (COMPRESS_RUNS.last_thermo(d / COMPRESS_RUNS.log) or (0,))[0] <= seen:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)   # the driver, the wrapper and LAMMPS
    proc.wait()
    assert list(d.glob("restart.load.*")), "no restart file before the kill"
    assert not R.is_done(d)
    p = repro(tmp_path, QUICK, "--progress", "1", LUDING_RSTEPS="30000")
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert "resume" in p.stdout
    res = tmp_path / "results" / QUICK
    pnu = np.genfromtxt(res / "p_nu.csv", delimiter=",", names=True)
    assert np.all(np.diff(pnu["Step"]) > 0), "the joined log repeats or loses steps"
    load = pnu["phase"] == 1
    assert pnu["nu"].max() == pytest.approx(0.75, rel=1e-8)
    assert np.all(np.diff(pnu["nu"][load]) > 0)
    # at most two restart files per stage are kept
    assert len(list(d.glob("restart.load.*"))) <= 2
    segs = json.loads((res / "run.json").read_text())["segments"]
    assert [s["resume"] for s in segs][-1] is True


def test_slurm_job_array_dry_run_and_one_task_executed_by_bash(tmp_path):
    script = tmp_path / "sweep.sbatch"
    p = repro(tmp_path, "--slurm", str(script), "fig2mu", "--dry-run", "--time", "12:00:00")
    assert p.returncode == 0, p.stderr
    text = script.read_text()
    n = len(R.studies()["fig2mu"])
    assert f"#SBATCH --array=0-{n - 1}" in text and "#SBATCH --time=12:00:00" in text
    assert len(script.with_suffix(".tasks").read_text().split()) == n
    p = subprocess.run(["bash", str(script), "3"], cwd=ROOT, capture_output=True, text=True, timeout=60,
                       env=env_for(tmp_path))
    assert p.returncode == 0, p.stderr
    assert "would run" in p.stdout and R.studies()["fig2mu"][3].id in p.stdout

    # a real script for the short deck, its task 0 run by bash as a cluster node would
    script = tmp_path / "quick.sbatch"
    p = repro(tmp_path, "--slurm", str(script), QUICK)
    assert p.returncode == 0, p.stderr
    p = subprocess.run(["bash", str(script), "0"], cwd=ROOT, capture_output=True, text=True, timeout=300,
                       env=env_for(tmp_path))
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert (tmp_path / "results" / QUICK / "run.json").is_file()


def test_every_study_id_parses_back_and_the_cost_model():
    for r in R.studies()["all"]:
        s = R.parse_id(r.id)
        assert s is not None and s.key() == r.key(), r.id
    fixed = R.spec(mu=1, gr=0.2)
    fast = R.spec(mu=1, gr=0.2, dtF=113)
    # the growth stage with dt/contact 113 needs 1.77x fewer steps (docs/fix_dt_contact.rst)
    tdis_steps = R.DEFAULTS["tdis"] / 2e-6
    ratio = (fixed.expected_steps() - tdis_steps) / (fast.expected_steps() - tdis_steps)
    assert ratio == pytest.approx(1.77, rel=0.02)
    assert fixed.expected_steps() == pytest.approx(2.18e6, rel=0.02)


def test_an_unloading_run_starts_from_its_loading_runs_restart(main_job):
    out, _ = main_job
    loading = R.resolve_targets([MAIN[0]])[0]
    rid = R.spec(**{**loading.k, "unload": 0.5, "gru": 2.0}).id
    env = _child_env()
    env.update(LUDING_RUNS=str(out), LUDING_RESULTS=str(out / "results"))
    p = subprocess.run([PY, str(ROOT / "inputs" / "reproduce.py"), rid, "--progress", "1"], cwd=ROOT,
                       capture_output=True, text=True, timeout=200, env=env)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert "loading taken from " + MAIN[0] in p.stdout
    res = out / "results" / rid
    pnu = np.genfromtxt(res / "p_nu.csv", delimiter=",", names=True)
    load = np.genfromtxt(out / "results" / MAIN[0] / "p_nu.csv", delimiter=",", names=True)
    n = len(load)
    assert np.array_equal(pnu["Step"][:n], load["Step"]) and np.array_equal(pnu["p"][:n], load["p"])
    assert np.all(np.diff(pnu["Step"]) > 0)
    assert pnu["nu"][-1] == pytest.approx(0.5, rel=1e-9) and (pnu["phase"] == -1).sum() > 50
    prov = json.loads((res / "provenance.json").read_text())
    assert prov["params"]["unload"] == 0.5 and prov["seeded_from"]["run"] == MAIN[0]
    assert (res / "e_p_unloading.csv").is_file()


def test_paired_runs_make_their_gas_once_and_start_from_it(tmp_path):
    """Two methods of one seed with gas = start, run side by side: the gas of that N and seed is
    made once (the second run waits for the first), and both growths begin in the same state."""
    ids = ["mu0.01_mur0.1_gr2_N6_s4711_dtF25_springbefore_gasstart", "mu0.01_mur0.1_gr2_N6_s4711_gasstart"]
    for rid in ids:
        assert R.parse_id(rid) is not None and R.parse_id(rid).id == rid
    p = repro(tmp_path, *ids, "--jobs", "2", "--progress", "5")
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert p.stdout.count("making ") == 1, p.stdout
    gas = tmp_path / "runs" / "gas_N6_s4711" / "restart.gas"
    assert gas.is_file()
    first = []
    for rid in ids:
        prov = json.loads((tmp_path / "results" / rid / "provenance.json").read_text())["params"]
        assert prov["gas"] == "start" and prov["gasfile"] == str(gas)
        pnu = np.genfromtxt(tmp_path / "results" / rid / "p_nu.csv", delimiter=",", names=True)
        first.append([pnu[c][0] for c in ("Step", "Time", "nu", "C", "Ncontact")])
    assert first[0] == first[1] and first[0][0] == round(R.DEFAULTS["tdis"] / 2e-6)
    # a method against itself: the same run id, so the same gas and the same result (current)
    again = repro(tmp_path, ids[0])
    assert again.returncode == 0 and "current, skipped" in again.stdout


def test_a_contact_files_version_makes_only_its_models_runs_stale(tmp_path):
    """A result is current for its knobs, ranks, the deck's version and its contact model's file
    version (inputs/contact_<model>.in, contactv; 1 where a file or an older result names none):
    raising the peer's version makes the peer's results stale and leaves ours current."""
    from luding_analysis.jobs.runner import Runner

    assert R.contact_version(dict(R.DEFAULTS)) == 1
    assert R.contact_version({**R.DEFAULTS, "model": "granular"}) == 2
    runner = Runner(R.RUNNER.cat, runs=tmp_path / "runs", results=tmp_path / "results")
    for model in ("luding", "granular"):
        r = R.spec(model=model, mu=0.01)
        (tmp_path / "results" / r.id).mkdir(parents=True)
        key = r.key()
        write = lambda k: (tmp_path / "results" / r.id / "run.json").write_text(json.dumps({"id": r.id, "key": k}))
        write(key)
        assert runner.state(r) == "current"
        write({n: v for n, v in key.items() if n != "contact_version"})   # written before versions
        assert runner.state(r) == ("current" if model == "luding" else "stale")
