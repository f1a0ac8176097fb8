"""The benchmark scripts run (benchmarks are not tests: nothing here looks at a time): bench/frozen.py
on a tiny state, bench/gas.py for a few steps in each code, bench/gpu.sh's refusals, and bench/bench_device.py through Kokkos' OpenMP back end,
the CPU check of the device script (its GPU run needs a lent device)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from lammps_helpers import ROOT, _child_env, kokkos_binary


def run(cmd: list[str], timeout: int = 600) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, cwd=ROOT, env=_child_env(), capture_output=True, text=True, timeout=timeout)


def test_frozen_bench_fits_every_variant_it_ran(tmp_path: Path) -> None:
    out = tmp_path / "frozen.md"
    proc = run([sys.executable, "bench/frozen.py", "--spheres", "300", "--steps", "20", "--repeats", "1",
                "--only", "luding normal tangential", "granular hooke + linear_history", "--out", str(out)])
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    table = out.read_text()
    assert table.startswith("Command: python bench/frozen.py --spheres 300")
    # both frictions, both variants, the like-for-like ratio column filled
    rows = [line for line in table.splitlines() if line.startswith("| luding normal tangential |")]
    assert len(rows) == 2 and all(row.count("/") == 2 for row in rows)
    assert table.count("| granular hooke + linear_history |") == 2


def test_gas_bench_runs_each_code_on_its_own_gas(tmp_path: Path) -> None:
    out = tmp_path / "gas.md"
    proc = run([sys.executable, "bench/gas.py", "--skip", "1500", "--steps", "200", "--repeats", "1", "--out", str(out)])
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    cells = [line.strip().strip("|").split("|") for line in out.read_text().splitlines()
             if line.startswith("| ") and "ns per" not in line]
    rows = {c[0].strip(): c[1:] for c in cells}
    assert rows["luding normal tangential"][2].strip() == "1.000"
    assert "LAMMPS granular hooke + linear_history" in rows
    # the lattice has melted: every code's spheres have neighbours, and contacts are counted
    assert all(float(cells[-2]) > 0 and float(cells[-1]) >= 0 for cells in rows.values()), rows


def test_frozen_bench_refuses_an_unknown_variant() -> None:
    proc = run([sys.executable, "bench/frozen.py", "--only", "luding sideways"])
    assert proc.returncode != 0 and "--only 'luding sideways': no such variant" in proc.stderr


@pytest.mark.parametrize("args, message", [
    (["--backend", "hip"], "--backend hip: give cuda or openmp"),
    (["--kokkos", "/nonexistent/kokkos.tar.xz", "--backend", "openmp"], "no Kokkos source at /nonexistent/kokkos.tar.xz"),
    (["--fast"], "unknown argument --fast"),
])
def test_gpu_script_refuses_bad_arguments_by_name(args: list[str], message: str) -> None:
    proc = run(["bash", "bench/gpu.sh", *args])
    assert proc.returncode != 0 and message in proc.stderr


def test_device_bench_runs_on_the_host_threads(tmp_path: Path) -> None:
    kokkos_binary()
    out = tmp_path / "device.md"
    proc = run([sys.executable, "bench/bench_device.py", "--device", "threads", "--threads", "2", "--sizes", "1728",
                "--steps", "20", "--repeats", "1", "--out", str(out)])
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    rows = [line for line in out.read_text().splitlines() if line.startswith("| 1728 |")]
    assert [row.split("|")[2].strip() for row in rows] == [
        "luding/kk, full Table-2 model", "luding/kk, normal tangential", "gran/hooke/history/kk"]
    assert rows[-1].rstrip().endswith("| 1.00 |")     # the reference against itself
