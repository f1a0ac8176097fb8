"""Polydisperse starts of inputs/in.compress (-var dist uniform|lognormal, -var width W):
the drawn radii, their independence of the rank count, fix grow keeping their ratios, the
time-step guard's smallest pair, and a tiny adhesive run through the analysis."""

from __future__ import annotations

import re
import subprocess

import numpy as np
import pytest

from grow_helpers import read_dump
from lammps_helpers import _child_env, run_compress
from luding_analysis.io.logs import read_log

A0 = 5e-4
START = ["-var", "N", "6", "-var", "stop", "disorder", "-var", "tdis", "0.001"]




def radii_by_id(path) -> np.ndarray:
    """The radii of a dump's first frame, in the order of the atom IDs."""
    return np.asarray(read_dump(path)[0]["radius"], dtype=float)


@pytest.fixture(scope="module")
def uniform3(tmp_path_factory):
    out = {}
    for np_ in (1, 2):
        d = tmp_path_factory.mktemp(f"uniform{np_}")
        run_compress(d, *START, "-var", "dist", "uniform", "-var", "width", "3", np_=np_)
        out[np_] = radii_by_id(d / "dump.disorder.lammpstrj")
    return out


def test_uniform_start_keeps_the_mean_volume_and_spans_the_width(uniform3):
    a = uniform3[1]
    assert len(a) == 216
    assert np.mean(a ** 3) == pytest.approx(A0 ** 3, rel=1e-12)   # nu_0 of the monodisperse lattice
    assert a.max() / a.min() == pytest.approx(3.0, rel=1e-12)
    # uniform in a: the sample's quartiles near those of U(a_min, a_max)
    u = (np.sort(a) - a.min()) / (a.max() - a.min())
    assert np.abs(u - np.linspace(0, 1, len(u))).max() < 0.12


def test_radii_depend_on_the_seed_not_on_the_ranks(tmp_path, uniform3):
    np.testing.assert_allclose(uniform3[2], uniform3[1], rtol=1e-14)  # the sum over ranks rounds apart
    run_compress(tmp_path, *START, "-var", "dist", "uniform", "-var", "width", "3", "-var", "seed", "99")
    other = radii_by_id(tmp_path / "dump.disorder.lammpstrj")
    assert not np.allclose(other, uniform3[1])


def test_lognormal_start_has_the_asked_deviation(tmp_path):
    run_compress(tmp_path, *START, "-var", "dist", "lognormal", "-var", "width", "0.2")
    a = radii_by_id(tmp_path / "dump.disorder.lammpstrj")
    assert np.std(np.log(a)) == pytest.approx(0.2, rel=1e-9)
    assert np.mean(a ** 3) == pytest.approx(A0 ** 3, rel=1e-12)


@pytest.mark.parametrize("knobs, message", [
    (("-var", "dist", "bimodal"), r"unknown dist bimodal"),
    (("-var", "dist", "uniform", "-var", "width", "0.5"), r"dist uniform needs width >= 1"),
    (("-var", "dist", "lognormal", "-var", "width", "0"), r"dist lognormal needs width > 0"),
    (("-var", "dist", "uniform", "-var", "width", "2", "-var", "drive", "box"), r"-var dist uniform needs -var drive grow"),
    (("-var", "dist", "lognormal", "-var", "width", "0.6"), r"dist lognormal width 0.6 draws a diameter \S+ beyond the lattice spacing"),
])
def test_bad_distributions_stop_by_name(tmp_path, knobs, message):
    proc = run_compress(tmp_path, *START, *knobs, check=False)
    log = (tmp_path / "log.lammps").read_text() if (tmp_path / "log.lammps").is_file() else ""
    assert proc.returncode != 0
    assert re.search("ERROR: in.compress: " + message, log + proc.stdout), log[-2000:]


@pytest.fixture(scope="module")
def grown(tmp_path_factory):
    """A tiny adhesive uniform w = 3 packing grown to nu = 0.6 with dt = t_c/25 (fix dt/contact)."""
    d = tmp_path_factory.mktemp("grown")
    run_compress(d, "-var", "N", "5", "-var", "dist", "uniform", "-var", "width", "3", "-var", "gr", "2",
             "-var", "numax", "0.6", "-var", "dtF", "25", "-var", "spring", "before", "-var", "tdis", "0.01",
             "-var", "rsteps", "0", "-var", "dumpnu", "0.5")
    return d


def test_growth_keeps_every_radius_ratio(grown):
    start = radii_by_id(grown / "dump.disorder.lammpstrj")
    end = radii_by_id(grown / "dump.load_numax.lammpstrj")
    factor = end / start
    assert factor.std() / factor.mean() < 1e-12
    assert end.max() / end.min() == pytest.approx(3.0, rel=1e-12)


def test_time_step_follows_the_smallest_pair(grown):
    """dt/contact takes t_c of the lightest pair: with a_min = a0 (8/80)^(1/3) (w = 3, equal mean
    volume) the first growth step is (a_min/a0)^(3/2) of the monodisperse t_c/25."""
    log = read_log(grown / "log.lammps")
    rows = log.concatenated()
    growing = np.nonzero(rows["grow"] == 1)[0]
    first, second = growing[0], growing[1]
    dt = [(rows["Time"][second] - rows["Time"][first]) / (rows["Step"][second] - rows["Step"][first])]
    a_min = radii_by_id(grown / "dump.disorder.lammpstrj").min()
    m12 = 0.5 * 2000 * 4 / 3 * np.pi * a_min ** 3
    eta = 2e-4 / (2 * m12)
    t_c = np.pi / np.sqrt(100 / m12 - eta ** 2)
    assert dt[0] == pytest.approx(t_c / 25, rel=2e-2)


def test_polydisperse_run_through_the_analysis(grown, tmp_path):
    """luding-analysis reads the run as any other: e(p) with p d/k for d = 2<a>, and g(r) in
    units of the mean diameter with its first peak near one mean diameter."""
    log = read_log(grown / "log.lammps").concatenated()
    a_mean = radii_by_id(grown / "dump.load_numax.lammpstrj").mean()
    last = -1
    assert log["pdk"][last] == pytest.approx(log["p"][last] * 2 * a_mean / 100, rel=1e-6)
    out = tmp_path / "report"
    proc = subprocess.run(["luding-analysis", "structure", str(grown), "--out", str(out)], capture_output=True,
                          text=True, env=_child_env(), timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    text = "\n".join(p.read_text() for p in out.rglob("*") if p.is_file() and p.suffix in (".txt", ".md", ".csv"))
    assert "q6" in text
    # g(r) in units of the mean diameter: at the densest dump its first peak lies within the
    # size spread of contact (W = 3: diameters from 0.5 to 1.5 of the mean), near one
    gr = np.genfromtxt(out / "gr.csv", delimiter=",", names=True)
    last = gr.dtype.names[-1]                           # g_step<S> of the densest dump
    # the frames' bins differ here (r_max is half the box in growing mean diameters): each has its r
    r = gr[last.replace("g_step", "r_over_d_step")]
    peak = r[int(np.argmax(gr[last]))]
    assert 0.8 < peak < 1.1, (last, peak)
    assert np.all(gr[last][r < 0.4] == 0.0)            # no pair closer than the smallest spheres allow
