#!/usr/bin/env python3
"""Where the growth scene fails: growth so fast that overlaps pass the plasticity limit
delta*_max or the radius, and adhesion so stiff that the adhesive collapse is violent.

    python bench/failure_modes.py [--out results/stability] [--N 6]

Runs inputs/in.compress (216 spheres, mu = 0.01, mu_r = 0.1, the paper's dt) with the growth
rate g_r and the adhesion stiffness k_c swept one at a time, and reads from each run: whether
it finished, the pair style's warnings (overlaps beyond the radius), from the final state
(nu = 0.75) the largest overlap in radii and in delta*_max = k2/(k2-k1) phi_f 2 a12 and the
fraction of contacts beyond delta*_max, the largest E_k/E_p once p > 1 (nu > 0.3), and e at nu = 0.75.
Writes failure_modes.md and failure_modes.csv with the commands and the commit.
"""

from __future__ import annotations

import argparse
import csv
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from luding_analysis.io.dumps import read_frames
from luding_analysis.io.logs import read_log
from luding_analysis.io.provenance import analysis_commit, read_provenance
from luding_analysis.physics.structure import contacts

ROOT = Path(__file__).resolve().parents[1]
# (what is swept, deck knobs)
CASES = ([("g_r", {"gr": g}) for g in (0.2, 2, 20, 200, 2000)]
         + [("k_c", {"gr": 2, "kc": kc}) for kc in (400, 1600, 6400, 25600)])


def final_overlaps(out: Path) -> tuple[float, float, float]:
    """(max delta/a, max delta/delta*, fraction of contacts with delta > delta*) of the run's dump at
    numax, with the run's own k1, k2 and phi_f (its provenance)."""
    params = read_provenance(out / "provenance.json").params
    frame = next(read_frames(out / "dump.load_numax.lammpstrj"))
    pairs, delta = contacts(frame.positions, frame.radii, frame.box)
    ai, aj = frame.radii[pairs[:, 0]], frame.radii[pairs[:, 1]]
    a12 = ai * aj / (ai + aj)
    dstar = params["k2"] / (params["k2"] - params["k1"]) * params["phi_f"] * 2 * a12
    return float((delta / np.minimum(ai, aj)).max()), float((delta / dstar).max()), float((delta > dstar).mean())


def run_case(knobs: dict, n: int, out: Path) -> dict:
    args = ["-var", "N", str(n), "-var", "mu", "0.01", "-var", "mur", "0.1", "-var", "rsteps", "0"]
    for k, v in knobs.items():
        args += ["-var", k, f"{v:g}"]
    cmd = ["bash", str(ROOT / "inputs" / "run_compress.sh"), str(out)] + args
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    log = (out / "log.lammps").read_text() if (out / "log.lammps").exists() else ""
    row = {"command": "inputs/run_compress.sh OUT " + " ".join(args), "finished": "compress: done" in log,
           "rc": proc.returncode}
    # the plugin's count (compute pair luding), which the deck prints at its end
    m = re.search(r"^compress: deep overlaps (\d+)", log, re.M)
    row["overlap_warnings"] = int(m.group(1)) if m else 0
    row["error"] = next((line.strip() for line in log.splitlines() if line.startswith("ERROR")), "")
    th = read_log(out / "log.lammps").concatenated(["p", "Ek_Ep", "Ep", "e", "nu"])
    # once contacts carry the pressure (a gas has E_p = 0 and a huge ratio)
    grown = (th["p"] > 1) & (th["Ep"] > 0) & (th["nu"] > 0.3)
    row["max_Ek_Ep_p>1"] = float(np.nanmax(th["Ek_Ep"][grown])) if grown.any() else float("nan")
    row["nan_in_log"] = bool(np.isnan(th["p"]).any())
    row["e_final"] = float(th["e"][-1])
    row["p_final"] = float(th["p"][-1])
    if (out / "dump.load_numax.lammpstrj").exists():
        row["max_delta_over_a"], row["max_delta_over_dstar"], row["frac_beyond_dstar"] = final_overlaps(out)
    return row


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "stability")
    parser.add_argument("--N", type=int, default=6)
    args = parser.parse_args()
    commit = analysis_commit()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for swept, knobs in CASES:
            row = run_case(knobs, args.N, Path(tmp) / "_".join(f"{k}{v:g}" for k, v in knobs.items()))
            row.update({"swept": swept, "g_r": knobs.get("gr"), "k_c": knobs.get("kc", 100)})
            rows.append(row)
            print(row, flush=True)

    args.out.mkdir(parents=True, exist_ok=True)
    keys = ["swept", "g_r", "k_c", "finished", "error", "overlap_warnings", "max_delta_over_a",
            "max_delta_over_dstar", "frac_beyond_dstar", "max_Ek_Ep_p>1", "e_final", "p_final", "nan_in_log",
            "command"]
    with open(args.out / "failure_modes.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    fmt = lambda v: f"{v:.3g}" if isinstance(v, float) else str(v)  # noqa: E731
    lines = [f"# Failure modes of the growth scene ({args.N ** 3} spheres, μ = 0.01, μ_r = 0.1, Δt = 2·10⁻⁶)",
             "", f"Made by `python bench/failure_modes.py` at commit {commit}; each run is "
             "`inputs/run_compress.sh OUT -var N 6 -var mu 0.01 -var mur 0.1 -var rsteps 0` plus the knobs "
             "in the row (Table 2 otherwise, k_c = 100). Overlaps at ν = 0.75 from the final dump; δ* = "
             "k₂/(k₂−k₁) φ_f 2a₁₂ is where plasticity saturates; E_k/E_p > 0.1 means not quasi-static.", "",
             "| swept | g_r | k_c | finished | pair warnings (overlap > radius) | max δ/a | max δ/δ* | "
             "contacts beyond δ* | max E_k/E_p (p > 1) | e at ν = 0.75 | p at ν = 0.75 |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| " + " | ".join(fmt(r.get(k, "")) for k in
                                        ("swept", "g_r", "k_c", "finished", "overlap_warnings", "max_delta_over_a",
                                         "max_delta_over_dstar", "frac_beyond_dstar", "max_Ek_Ep_p>1",
                                         "e_final", "p_final")) + " |")
    (args.out / "failure_modes.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
