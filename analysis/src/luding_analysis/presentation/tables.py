"""Results tables (CSV and Markdown): fitted parameters per run, and the paper side by side."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from luding_analysis.physics import bauer as B
from luding_analysis.io.csvtable import write_csv
from luding_analysis.physics.paper import FIXED_PRESSURES, PAPER_BAUER
from luding_analysis.physics.runs import RunFits

E_COLS = [f"e({p:g})" for p in FIXED_PRESSURES]


def _fit_row(f: RunFits, tag: str, x: B.Fit, crossover: float | None) -> dict[str, Any]:
    row: dict[str, Any] = {"run": f.run.name, "label": f.run.label, "fit": tag, "model": x.model,
                           "p_lo": x.window[0], "p_hi": x.window[1], "n": x.n,
                           "removed_qs": f.curve.n_removed_qs, "crossover": crossover}
    for name in ("e0", "hs", "ns", "e_ref", "beta"):
        if name in x.names:
            i = x.names.index(name)
            row[name], row[f"{name}_err"], row[f"{name}_err_naive"] = x.params[i], x.stderr[i], x.stderr_naive[i]
        else:
            row[name] = row[f"{name}_err"] = row[f"{name}_err_naive"] = None
    row["corr_e0_ns"] = x.corr[0, 2] if x.model == "bauer" else None
    row["determined"] = x.undetermined() is None
    row["undetermined_reason"] = x.undetermined()
    row["rms"] = x.rms
    row["n_eff"] = x.n_eff
    for col, v in zip(E_COLS, x.e_fixed):
        row[col] = v
    return row


def results_rows(fits: Iterable[RunFits]) -> list[dict[str, Any]]:
    """One row per run and fit (fixed windows, searched crossover, single Bauer, power law) plus the data."""
    rows = []
    for f in fits:
        data = {"run": f.run.name, "label": f.run.label, "fit": "data (model-free)", "model": "data",
                "n": len(f.curve), "removed_qs": f.curve.n_removed_qs}
        data.update(dict(zip(E_COLS, f.e_data)))
        rows.append(data)
        if f.windows:
            rows.append(_fit_row(f, "window low", f.windows.low, f.windows.crossover))
            rows.append(_fit_row(f, "window high", f.windows.high, f.windows.crossover))
        if f.low_joined:
            rows.append(_fit_row(f, "window low, e0 joined", f.low_joined, f.windows.crossover))
        if f.search:
            rows.append(_fit_row(f, "search low", f.search.low, f.search.crossover))
            rows.append(_fit_row(f, "search high", f.search.high, f.search.crossover))
        if f.comparison:
            for tag, x in (("single Bauer", f.comparison.single), ("power law", f.comparison.power)):
                if x is not None:
                    r = _fit_row(f, tag, x, None)
                    r["best_bic"] = f.comparison.best("bic")
                    rows.append(r)
    return rows


def _fmt(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, (float, np.floating)):
        if math.isnan(v):
            return ""
        return f"{v:.4g}"
    return str(v)


def markdown(rows: Sequence[dict[str, Any]], columns: Sequence[str]) -> str:
    out = ["| " + " | ".join(columns) + " |", "|" + "|".join("---" for _ in columns) + "|"]
    for r in rows:
        out.append("| " + " | ".join(_fmt(r.get(c)) for c in columns) + " |")
    return "\n".join(out) + "\n"


def with_errors(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Rows with 'value ± error' strings for the Markdown table ('n.d.' where the run does not
    determine the fit)."""
    out = []
    for r in rows:
        r2 = dict(r)
        for name in ("e0", "hs", "ns", "e_ref", "beta"):
            if r.get(name) is not None:
                r2[name] = f"{r[name]:.4g} ± {r[f'{name}_err']:.2g}" if r.get("determined", True) else "n.d."
        out.append(r2)
    return out


MD_COLUMNS = ["run", "label", "fit", "p_lo", "p_hi", "n", "e0", "hs", "ns", "corr_e0_ns", "rms", "n_eff",
              "crossover"] + E_COLS + ["undetermined_reason"]


def write_results(fits: Sequence[RunFits], out: Path, provenance: dict[str, Any], stem: str = "results") -> list[Path]:
    """results.csv, results.md (with a provenance footer)."""
    rows = results_rows(fits)
    out.mkdir(parents=True, exist_ok=True)
    csv_path = write_csv(rows, out / f"{stem}.csv")
    md = (f"# Fitted parameters\n\nErrors: block bootstrap where done, else curve_fit's covariance "
          f"(too small for correlated thermo lines). e(p) columns: e of each fit at fixed pressures; the "
          f"'data' row reads e off the curve itself; n.d.: not determined by this run (the reason in the "
          f"last column).\n\n" + markdown(with_errors(rows), MD_COLUMNS)
          + f"\n<!-- provenance: {json.dumps(provenance)} -->\n")
    md_path = out / f"{stem}.md"
    md_path.write_text(md)
    return [csv_path, md_path]


def paper_rows(f: RunFits) -> list[dict[str, Any]]:
    """The paper's two-branch parameters and e(p) beside this run's fixed-window fit."""
    rows = []
    two = f.windows
    for name in ("e0", "hs", "ns"):
        row: dict[str, Any] = {"quantity": name, "paper low": PAPER_BAUER[name][0], "paper high": PAPER_BAUER[name][1]}
        for tag, x in (("low", two.low if two else None), ("high", two.high if two else None)):
            if x is not None and x.undetermined():
                row[f"run {tag}"] = "n.d."
            elif x is not None:
                v, err = x.param(name)
                row[f"run {tag}"], row[f"run {tag} err"] = v, err
                row[f"{tag} diff/err"] = (v - PAPER_BAUER[name][0 if tag == "low" else 1]) / err if err else None
        rows.append(row)
    p = np.array(FIXED_PRESSURES)
    pl, ph, paper_e = B.bauer(p, *B.paper_branch(0)), B.bauer(p, *B.paper_branch(1)), B.paper_curve(p)
    for i, pr in enumerate(FIXED_PRESSURES):
        rows.append({"quantity": f"e({pr:g})", "paper low": pl[i], "paper high": ph[i], "paper": paper_e[i],
                     "run data": f.e_data[i], "run fit": two.e_fixed[i] if two else None,
                     "run fit err": (two.e_fixed_err[i] if two is not None and two.e_fixed_err is not None else None),
                     "data - paper": f.e_data[i] - paper_e[i]})
    return rows


PAPER_COLUMNS = ["quantity", "paper low", "run low", "run low err", "low diff/err", "paper high", "run high",
                 "run high err", "high diff/err", "paper", "run data", "run fit", "run fit err", "data - paper"]


def write_paper_comparison(fits: Sequence[RunFits], out: Path, provenance: dict[str, Any]) -> list[Path]:
    """paper_comparison.csv/.md: per run, the paper's numbers beside the run's."""
    out.mkdir(parents=True, exist_ok=True)
    all_rows, md = [], ["# Against the paper (g_r = 0.02, mu = 0.01, mu_r = 0.1; windows [20, 200], [500, 2000])\n",
                        "Parameters of the two Bauer branches, then e at fixed pressures: the paper's branches, "
                        "the run's curve read directly ('run data') and the run's fit. Parameter sets can differ "
                        "while e(p) agrees: compare e first.\n"]
    for f in fits:
        rows = paper_rows(f)
        all_rows += [{"run": f.run.name, **r} for r in rows]
        md.append(f"\n## {f.run.name} ({f.run.label})\n\n" + markdown(rows, PAPER_COLUMNS))
    md.append(f"\n<!-- provenance: {json.dumps(provenance)} -->\n")
    csv_path = write_csv(all_rows, out / "paper_comparison.csv")
    md_path = out / "paper_comparison.md"
    md_path.write_text("".join(md))
    return [csv_path, md_path]


def write_ensembles(groups: dict[str, list[RunFits]], out: Path, provenance: dict[str, Any]) -> list[Path]:
    """Seed ensembles: mean ± std over runs that differ only in their seed (fixed-window branches)."""
    rows = []
    for key, fits in groups.items():
        if len(fits) < 2:
            continue
        for tag in ("low", "high"):
            branch = [getattr(f.windows, tag) for f in fits if f.windows]
            for q, st in B.ensemble(branch).items():
                rows.append({"group": key, "branch": tag, "quantity": q, **st})
    if not rows:
        return []
    out.mkdir(parents=True, exist_ok=True)
    csv_path = write_csv(rows, out / "ensembles.csv")
    md_path = out / "ensembles.md"
    md_path.write_text("# Seed ensembles (runs equal but for their seed)\n\n"
                       + markdown(rows, ["group", "branch", "quantity", "mean", "std", "sem", "n_runs"])
                       + f"\n<!-- provenance: {json.dumps(provenance)} -->\n")
    return [csv_path, md_path]
