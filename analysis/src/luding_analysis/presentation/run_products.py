"""What one run's folder gets written from its data: the fit products (fit/ and the report text)
and the structure tables at its dumps with their g(r) picture.  `luding-analysis fit|structure`
and the reduction of runs into results/ (luding_analysis.jobs.results) both call these."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import numpy as np

from luding_analysis.io.csvtable import read_csv, write_csv
from luding_analysis.io.provenance import product_provenance
from luding_analysis.physics.runs import FitSettings, Run, fit_run, format_report
from luding_analysis.physics.structure import StructureAnalysis
from luding_analysis.presentation.figures import pair_correlations
from luding_analysis.presentation.tables import markdown, write_paper_comparison, write_results

STRUCTURE_COLUMNS = ["step", "log_p", "nu", "C", "C_no_rattlers", "rattler_fraction", "g_peak_r", "g_peak",
                     "g_rms_diff_to_last", "q6", "crystal_fraction"]


def json_default(o: Any) -> Any:
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


def settings_dict(s: FitSettings) -> dict[str, Any]:
    return {"windows": [list(w) for w in s.windows], "search_range": list(s.search_range),
            "auto_crossover": s.auto_crossover, "n_boot": s.n_boot, "min_points": s.min_points,
            "branch": s.branch, "quasistatic": s.quasistatic, "ekep_max": s.ekep_max, "seed": s.seed}


def write_fit(run: Run, settings: FitSettings, out: Path) -> str:
    """out/fit.json, results.* and paper_comparison.*; returns the report text."""
    fits = fit_run(run, settings)
    prov = product_provenance([(run.name, run.prov)], {"settings": settings_dict(settings)})
    out.mkdir(parents=True, exist_ok=True)
    written = write_results([fits], out, prov) + write_paper_comparison([fits], out, prov)
    fit_json = out / "fit.json"
    fit_json.write_text(json.dumps({"provenance": prov, **fits.as_dict()}, indent=1, default=json_default) + "\n")
    return format_report(fits) + f"\nwrote {', '.join(str(p) for p in [fit_json, *written])}\n"


def gr_table(steps: list[int], grs: list) -> list[dict[str, float]]:
    """g(r) of each frame as rows of gr.csv: one r_over_d column when the frames share their bins,
    else each frame's own (r_max is half the box in units of the frame's mean diameter, so the bins
    move as the particles grow)."""
    first = grs[0].r
    shared = all(len(pc.r) == len(first) and np.allclose(pc.r, first, rtol=1e-12, atol=0.0) for pc in grs)
    rows = []
    for i in range(len(first)):
        row: dict[str, float] = {"r_over_d": float(first[i])} if shared else {}
        for step, pc in zip(steps, grs):
            if not shared:
                row[f"r_over_d_step{step}"] = float(pc.r[i])
            row[f"g_step{step}"] = float(pc.g[i])
        rows.append(row)
    return rows


def gr_stem(name: str) -> str:
    return f"gr_{name}"


def write_structure(run: Run, out: Path, steps: list[int] | None = None, count: int = 6, rmax: float = 5.0,
                    bins: int = 200, rattler: int = 2, picture: bool = True) -> str:
    """out/structure.csv, structure.md, gr.csv, coordination.csv (and the g(r) picture) at the
    run's dumps; returns the table as text."""
    sa = StructureAnalysis(run, steps, count, rmax, bins, rattler).run()
    rows, grs, coords = sa.rows, sa.grs, sa.coords
    out.mkdir(parents=True, exist_ok=True)
    prov = product_provenance([(run.name, run.prov)], {"r_max": rmax, "bins": bins, "rattler_threshold": rattler})
    write_csv(rows, out / "structure.csv")
    (out / "structure.md").write_text(f"# Structure of {run.name}\n\nRattlers: fewer than {rattler} contacts "
                                      "(contacts = overlapping pairs). g_rms_diff_to_last: rms difference of g(r) "
                                      "to the last frame. q6: Steinhardt's bond order over 12 neighbours (fcc "
                                      "0.575); crystal_fraction: particles with at least 7 of 12 crystal-like bonds "
                                      "(q6 bond product > 0.7).\n\n" + markdown(rows, STRUCTURE_COLUMNS)
                                      + f"\n<!-- provenance: {json.dumps(prov)} -->\n")
    write_csv(gr_table([step for step, _ in coords], [pc for _, pc in grs]), out / "gr.csv")
    zmax = max(len(co.distribution()[0]) for _, co in coords)
    write_csv([{"step": s, **{f"P(z={z})": float(f) for z, f in zip(*co.distribution())},
                **{f"P(z={z})": 0.0 for z in range(len(co.distribution()[0]), zmax)}} for s, co in coords],
              out / "coordination.csv")
    if picture:
        pair_correlations(grs, out, prov, stem=gr_stem(run.name))
    return markdown(rows, STRUCTURE_COLUMNS)


class _Curve:
    """g(r) as pair_correlations draws it (bin centres and values), read back from gr.csv."""

    def __init__(self, r: np.ndarray, g: np.ndarray) -> None:
        self.r, self.g = r, g


def draw_structure(structure: Path, name: str) -> list[Path]:
    """The g(r) picture of a run from its committed tables (gr.csv, structure.csv, and the
    provenance that structure.md records), as write_structure draws it from the dumps."""
    gr = read_csv(structure / "gr.csv")
    with open(structure / "structure.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))   # one column names the dump file
    md = (structure / "structure.md").read_text()
    marker = "<!-- provenance: "
    prov = json.loads(md[md.index(marker) + len(marker):md.rindex(" -->")]) if marker in md else {}
    curves = []
    for row in rows:
        step = int(float(row["step"]))
        r = gr["r_over_d"] if "r_over_d" in gr else gr[f"r_over_d_step{step}"]
        p_label = f"p = {float(row['log_p']):.3g}" if row.get("log_p") else f"step {step}"
        curves.append((f"{p_label} (step {step}, nu = {float(row['nu']):.3f})", _Curve(r, gr[f"g_step{step}"])))
    return pair_correlations(curves, structure, prov, stem=gr_stem(name))
