#!/usr/bin/env python3
"""Overlay of e(p) and p(nu) from several codes, Bauer parameters per code (results/peers/).

    peers_figure.py --out results/peers LABEL=RUN_DIR [LABEL=RUN_DIR ...] [--ekep-max 0.1]

Reads each RUN_DIR with the analysis package (luding_analysis: log.lammps or log.liggghts,
provenance.json), fits the paper's two windows (p in [20, 200] and [500, 2000]) on the
quasi-static loading branch, and writes:
  curves_<label>.csv   nu, p, e, pdk, Ek_Ep of the loading branch (every line, few kB)
  bauer.csv / bauer.md e0, h_s, n_s per window and code, e at p = 20 ... 1500 (fit and data)
  peers.png / .pdf     e(p) and p d/k (nu) overlaid, provenance in the PNG metadata
  peers.json           provenance of every run and of this figure
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

from luding_analysis.physics.curves import e_at, ep_curve, phases
from luding_analysis.physics.paper import EKEP_MAX, FIXED_PRESSURES
from luding_analysis.physics.runs import FitSettings, fit_run, load_run


def estimate_ep(run) -> None:
    """Replace Ep and Ek_Ep of every thermo run by the virial estimate N_c F^2/(2 k2), F = W/(N_c d)."""
    prm = run.prov.params
    n, L, k2 = float(prm.get("n_particles", 1728)), float(prm.get("L", 0.025)), float(prm.get("k2", 100))
    V = L ** 3
    for r in run.log.runs:
        c = r.columns
        if not all(k in c for k in ("p", "nu", "Ek", "Ncontact")):
            continue
        a = (3 * c["nu"] * V / (4 * math.pi * n)) ** (1 / 3)
        W = 3 * V * c["p"]
        with np.errstate(divide="ignore", invalid="ignore"):
            c["Ep"] = W ** 2 / (2 * k2 * np.maximum(c["Ncontact"], 1e-300) * (2 * a) ** 2)
            c["Ek_Ep"] = c["Ek"] / (c["Ep"] + 1e-300)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=RUN_DIR")
    ap.add_argument("--out", default="results/peers")
    ap.add_argument("--ekep-max", type=float, default=EKEP_MAX)
    ap.add_argument("--bootstrap", type=int, default=100)
    ap.add_argument("--qs", choices=["own", "estimate"], default="own",
                    help="E_k/E_p of each log (own) or, for every code alike, E_p estimated from the "
                         "virial as in docs/liggghts.md (estimate)")
    ap.add_argument("--tag", default="", help="suffix of the table and figure names")
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    rows, prov = [], {}
    settings = FitSettings(n_boot=a.bootstrap, ekep_max=a.ekep_max, auto_crossover=False)
    for item in a.runs:
        label, path = item.split("=", 1)
        run = load_run(path)
        if a.qs == "estimate":
            estimate_ep(run)
        ph = phases(run.log)
        load = ph["phase"] == 1
        full = ep_curve(run.log, quasistatic=False)
        qs = ep_curve(run.log, ekep_max=a.ekep_max)
        cols = ["nu", "p", "e", "pdk", "Ek_Ep"]
        with open(out / f"curves_{label}.csv", "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["Step"] + cols)
            for k in np.flatnonzero(load):
                w.writerow([int(ph["Step"][k])] + [f"{ph[c][k]:.7g}" if c in ph else "" for c in cols])
        line, = ax1.semilogx(full.p, full.e, lw=0.8, alpha=0.35)
        ax1.semilogx(qs.p, qs.e, ".", ms=2, color=line.get_color(), label=f"{label} (E_k/E_p<{a.ekep_max:g})")
        ax2.semilogy(ph["nu"][load], ph["pdk"][load], lw=1, color=line.get_color(), label=label)
        fits = None
        try:
            fits = fit_run(run, settings)
        except Exception as exc:  # a run whose fit fails still gets its curve
            print(f"{label}: fit failed: {exc}", file=sys.stderr)
        # model-free e: local straight line in ln p through the quasi-static points within
        # +-20 % in p (the analysis' default +-5 % holds too few of our dnu-spaced lines)
        e_data = e_at(qs.p, qs.e, FIXED_PRESSURES, half_width=math.log(1.2), min_points=3) if len(qs) else \
            [math.nan] * len(FIXED_PRESSURES)
        e_fit = list(fits.windows.e_fixed) if fits else [math.nan] * len(FIXED_PRESSURES)
        for name, br in (("low", fits.windows.low if fits else None), ("high", fits.windows.high if fits else None)):
            r = {"code": label, "branch": name}
            if br is not None:
                d = br.as_dict()
                r.update(window=f"{d['window'][0]:g}-{d['window'][1]:g}", n=d["n"], e0=br.param("e0")[0],
                         h_s=br.param("hs")[0], n_s=br.param("ns")[0], rms=d["rms"],
                         e0_err=br.param("e0")[1], h_s_err=br.param("hs")[1], n_s_err=br.param("ns")[1])
                pp = np.geomspace(*d["window"], 50)
                ax1.semilogx(pp, br.predict(pp), "--", lw=0.8, color=line.get_color())
            rows.append(r)
        for kind, vals in (("data", e_data), ("fit", e_fit)):
            rows.append({"code": label, "branch": kind, **{f"e({p:g})": (None if math.isnan(v) else round(float(v), 5))
                                                            for p, v in zip(FIXED_PRESSURES, vals)}})
        prov[label] = {"run_dir": str(path), **run.prov.summary(),
                       "curve": qs.describe(), "log": str(run.files.log)}
    ax1.set_xlabel("p (paper units, 1e8 Pa)")
    ax1.set_ylabel("pore number e")
    ax1.set_xlim(1, 3e3)
    ax1.set_ylim(0.25, 1.0)
    ax1.legend(fontsize=7)
    ax2.set_xlabel("volume fraction nu")
    ax2.set_ylabel("p d / k")
    ax2.set_ylim(1e-6, 0.3)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    meta = {"Title": "e(p) and p(nu): our plugin and peers", "Source": f"inputs/liggghts/peers_figure.py @ {commit}",
            "Description": json.dumps({k: {"command": v["command"], "version": v["lammps_version"]} for k, v in prov.items()})}
    t = a.tag
    fig.savefig(out / f"peers{t}.png", dpi=130, metadata=meta)
    fig.savefig(out / f"peers{t}.pdf")
    keys = ["code", "branch", "window", "n", "e0", "e0_err", "h_s", "h_s_err", "n_s", "n_s_err", "rms"] + [f"e({p:g})" for p in FIXED_PRESSURES]
    with open(out / f"bauer{t}.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.5g}" if isinstance(v, float) else v) for k, v in r.items()})
    with open(out / f"bauer{t}.md", "w") as fh:
        fh.write("| code | window | n | e0 | h_s | n_s | rms |\n|---|---|---|---|---|---|---|\n")
        for r in rows:
            if r["branch"] in ("low", "high") and "e0" in r:
                fh.write(f"| {r['code']} | {r['window']} | {r['n']} | {r['e0']:.4f} +- {r['e0_err']:.4f} | "
                         f"{r['h_s']:.4g} +- {r['h_s_err']:.2g} | {r['n_s']:.4f} +- {r['n_s_err']:.4f} | "
                         f"{r['rms']:.2g} |\n")
        fh.write("\n| code | e from | " + " | ".join(f"e({p:g})" for p in FIXED_PRESSURES) + " |\n|---|---|"
                 + "---|" * len(FIXED_PRESSURES) + "\n")
        for r in rows:
            if r["branch"] in ("data", "fit"):
                fh.write(f"| {r['code']} | {r['branch']} | " + " | ".join("" if r[f'e({p:g})'] is None else f"{r[f'e({p:g})']:.4f}"
                                                      for p in FIXED_PRESSURES) + " |\n")
    json.dump({"figure_commit": commit, "qs": a.qs, "ekep_max": a.ekep_max, "runs": prov},
              open(out / f"peers{t}.json", "w"), indent=2, default=str)
    print((out / f"bauer{t}.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
