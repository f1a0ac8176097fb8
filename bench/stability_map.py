#!/usr/bin/env python3
"""Stability map of the contact modes: two spheres, each mode kicked alone, over a
grid of time step and damping ratio; stable or not as measured (energy grows a
hundredfold within 400 steps), against the limit the pair's time-step guard
uses and its warning threshold.

    python bench/stability_map.py [--out results/stability]

Writes stability_map.png/.pdf, stability_map.csv and a caption with the
command and commit.  Normal mode: Verlet limit omega0 dt < 2 (sqrt(1+z^2) - z).
Friction modes (sliding shown; rolling and torsion are the same map with their
own effective masses): the spring lag of the model's update shifts the damping
ratio to z - omega0 dt / 2.
"""

from __future__ import annotations

import argparse
import csv
import math
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from luding_analysis.physics.stability import INV_M12, MODES, STIFF, blows_up, limit  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def scan(mode: str, zetas: np.ndarray, ratios: np.ndarray) -> list[tuple[float, float, bool]]:
    """(zeta, omega0 dt, unstable) on the grid."""
    k = 100.0 if mode == "normal" else STIFF
    inv_mass = MODES[mode][1] * INV_M12
    omega0 = math.sqrt(k * inv_mass)
    rows = []
    for zeta in zetas:
        gamma = 2 * zeta * omega0 / inv_mass
        for r in ratios:
            rows.append((float(zeta), float(r), blows_up(mode, gamma, r / omega0)))
    return rows


def boundary(zetas: np.ndarray, lagged: bool) -> np.ndarray:
    """The guard's limit omega0 dt as a function of zeta."""
    k, inv_mass = 1.0, 1.0
    out = []
    for z in zetas:
        gamma = 2 * z  # unit mass and frequency
        out.append(limit(k, gamma, inv_mass, lagged))
    return np.array(out)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "stability")
    parser.add_argument("--points", type=int, default=14, help="grid points per axis")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    zetas = np.linspace(0.0, 2.0, args.points)
    ratios = np.linspace(0.05, 2.2, args.points)
    fine = np.linspace(0.0, 2.0, 200)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    table = []
    for ax, mode in zip(axes, ["normal", "tangential"]):
        rows = scan(mode, zetas, ratios)
        table += [(mode, *row) for row in rows]
        z, r, bad = (np.array(c) for c in zip(*rows))
        ax.scatter(z[~bad], r[~bad], marker="o", s=18, c="tab:green", label="measured: stable")
        ax.scatter(z[bad], r[bad], marker="x", s=22, c="tab:red", label="measured: blows up")
        lagged = mode != "normal"
        ax.plot(fine, boundary(fine, lagged), "k-", label="guard: error above")
        ax.plot(fine, 0.9 * boundary(fine, lagged), "k--", lw=0.8, label="guard: warning above (90%)")
        ax.axhline(2 * math.pi / 20, color="tab:blue", lw=0.8, ls=":",
                   label="guard: warning above T/20")
        ax.set_title(f"{mode} mode" + (" (spring lag: zeta - omega0 dt/2)" if lagged else ""))
        ax.set_xlabel("damping ratio zeta = gamma / (2 m_eff omega0)")
        ax.set_ylim(0, 2.3)
    axes[0].set_ylabel("omega0 dt")
    axes[0].legend(fontsize=7, loc="upper right")
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no",
                            "--", "plugin", "bench", "tests"], capture_output=True, text=True).stdout
    commit += "+modified" if dirty.strip() else ""
    command = "python bench/stability_map.py " + " ".join(sys.argv[1:])
    fig.suptitle(f"Two-sphere stability of pair luding; {command.strip()} @ {commit}", fontsize=8)
    fig.tight_layout()
    provenance = f"{command.strip()} at commit {commit}"
    fig.savefig(args.out / "stability_map.png", dpi=130,
                metadata={"Title": "Stability map of pair_style luding", "Description": provenance})
    fig.savefig(args.out / "stability_map.pdf",
                metadata={"Title": "Stability map of pair_style luding", "Subject": provenance})
    with open(args.out / "stability_map.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["mode", "zeta", "omega0_dt", "unstable"])
        w.writerows(table)
    (args.out / "stability_map.caption.md").write_text(
        "Two spheres held in contact by a pull-off force; the mode under test (normal with k = 100,"
        " or sliding with k_t = 1000) kicked alone and integrated 400 steps with fix nve/sphere."
        " Red: the energy grew a hundredfold. Lines: the pair's time-step guard (error above the"
        " solid line, warning above the dashed one and above dt = T/20). The friction spring is"
        " unstable at any dt without damping: the model's update takes the force from the spring"
        " before its increment, a viscosity -k dt.\n\n"
        f"Command: `{command.strip()}`; commit {commit}; deck: the two-sphere scene of"
        " tests/test_stability.py.\n")
    print(f"wrote {args.out}/stability_map.png, .pdf, .csv, .caption.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
