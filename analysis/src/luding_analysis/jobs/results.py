"""The layout of results/: a run folder kept in results/<run>/ with only what cannot be made again
(keep_run: the compressed thermo log, provenance.json, run.json naming the deck by its git blob, a
driver's CSV, the structure tables of dumps that are not kept), everything else made from those
(derive: the curves p_nu.csv and e_p_*.csv, fit/ and fit.txt, the g(r) picture; git-ignored, `make
results`), and results/table.md over every reduced run.  inputs/reproduce.py runs the simulations and
calls these; `luding-analysis reduce`, `derive` and `table` too."""

from __future__ import annotations

import gzip
import hashlib
import json
import math
import re
import shutil
import statistics
import threading
from pathlib import Path
from typing import Any

import numpy as np

from luding_analysis.errors import AnalysisError
from luding_analysis.io.decks import fmt
from luding_analysis.io.logs import ThermoLog, read_log
from luding_analysis.io.provenance import read_provenance
from luding_analysis.io.rundir import find_log
from luding_analysis.physics.bauer import paper_curve
from luding_analysis.physics.curves import e_at_fixed, ep_curve, first_stable, loading_states, phases
from luding_analysis.physics.paper import EKEP_MAX, FIXED_PRESSURES
from luding_analysis.physics.runs import FitSettings, load_run
from luding_analysis.presentation.run_products import draw_structure, write_fit, write_structure

P_NU_COLUMNS = ["Step", "Time", "nu", "e", "p", "pdk", "C", "Ek_Ep", "Ncontact", "Nslide", "phase"]
#: a driver's own output, copied as it is
DRIVER_FILES = ("stress_points.csv", "tension.csv", "tension_unload.csv")
#: what derive() writes into a result folder (all git-ignored: see results/.gitignore)
DERIVED = ("p_nu.csv", "e_p_loading.csv", "e_p_unloading.csv", "fit", "fit.txt", "structure/gr_*")
#: the fits of derive(): the fit command's defaults without the bootstrap of the crossover's
#: location (one search per resample, nine tenths of the time; no table of the record reads it)
DERIVE_FIT = FitSettings(crossover_boot=False)
# pyplot is not thread-safe and the runner reduces runs from several threads
_PLOT_LOCK = threading.Lock()


def git_blob(path: Path) -> str:
    """The git object id of a file's content (what `git hash-object` prints): `git show ID` gives
    the deck back from the history without a copy in every run."""
    data = path.read_bytes()
    return hashlib.sha1(b"blob %d\0" % len(data) + data).hexdigest()


def deck_record(run_dir: Path) -> dict[str, Any] | None:
    """{path, version, blob} of the deck a run read: the path and version its provenance names, the
    blob of the copy the wrapper keeps in the run folder (an edit of inputs/ cannot reach a running run)."""
    prov = read_provenance(run_dir / "provenance.json")
    copy = run_dir / Path(prov.deck).name if prov.deck else None
    if copy is None or not copy.is_file():
        return None
    return {"path": prov.deck, "version": prov.params.get("deck_version"), "blob": git_blob(copy)}


def keep_run(run_dir: Path, out: Path, info: dict[str, Any], structure: bool = True) -> Path:
    """run_dir -> out: what cannot be made again from out alone.  The structure tables are made here
    because the dumps stay in the run folder."""
    out.mkdir(parents=True, exist_ok=True)
    log_path = find_log(run_dir)   # log.lammps, or log.liggghts of a peer
    log = read_log(log_path)
    for name in ("provenance.json", *DRIVER_FILES):
        if (run_dir / name).is_file():
            shutil.copy(run_dir / name, out / name)
    (out / log_path.name).unlink(missing_ok=True)   # an older uncompressed copy
    with open(log_path, "rb") as src, gzip.GzipFile(out / f"{log_path.name}.gz", "wb", mtime=0) as dst:
        shutil.copyfileobj(src, dst)
    info = {**info, "steps": log.loop_steps, "loop_s": round(log.loop_seconds, 2)}
    info.setdefault("wall_s", log.wall_seconds)
    deck = deck_record(run_dir)
    if deck:
        info["deck"] = deck
    if structure and list(run_dir.glob("dump.load_*.lammpstrj")):
        try:
            write_structure(load_run(run_dir), out / "structure", picture=False)
            info["structure_rc"] = 0
        except AnalysisError as exc:
            (out / "structure").mkdir(exist_ok=True)
            (out / "structure" / "structure.md").write_text(f"luding-analysis: {exc}\n")
            info["structure_rc"] = 1
    (out / "run.json").write_text(json.dumps(info, indent=1) + "\n")
    return out


def write_curves(log: ThermoLog, out: Path) -> list[Path]:
    """out/p_nu.csv (every thermo line with its phase) and e_p_loading.csv, e_p_unloading.csv (the
    quasi-static states of each branch)."""
    rows = phases(log)
    n = len(rows["phase"])
    # a column the log has not (LIGGGHTS reports no sliding contacts) is written as nan
    cols = [rows[c] if c in rows else np.full(n, np.nan) for c in P_NU_COLUMNS]
    with open(out / "p_nu.csv", "w") as f:
        f.write(",".join(P_NU_COLUMNS) + "\n")
        for i in range(n):
            f.write(",".join(f"{c[i]:.10g}" for c in cols) + "\n")
    made = [out / "p_nu.csv"]
    for branch in ("loading", "unloading"):
        c = ep_curve(log, branch)
        if branch == "unloading" and not len(c):
            continue
        with open(out / f"e_p_{branch}.csv", "w") as f:
            f.write("Step,nu,p,e\n")
            for i in range(len(c)):
                f.write(f"{c.step[i]:.0f},{c.nu[i]:.10g},{c.p[i]:.10g},{c.e[i]:.10g}\n")
        made.append(out / f"e_p_{branch}.csv")
    return made


def derive(result: Path, fit: bool = True, settings: FitSettings = DERIVE_FIT) -> list[Path]:
    """Everything of result/ that its kept files make again: the curves, fit/ and fit.txt, the g(r)
    picture from the structure tables.  Idempotent; the same bytes each time but for the commit that
    fit/ names."""
    run = load_run(result)   # the log read once, for the curves and the fit
    made = write_curves(run.log, result)
    if fit:
        try:
            text = write_fit(run, settings, result / "fit")
        except (AnalysisError, ValueError) as exc:   # a run whose data determine no fit: say why, as the fit command
            text = f"luding-analysis: error: {exc}\n"
        (result / "fit.txt").write_text(text)
        made += [result / "fit", result / "fit.txt"]
    structure = result / "structure"
    if (structure / "gr.csv").is_file() and (structure / "structure.csv").is_file():
        with _PLOT_LOCK:
            pictures = draw_structure(structure, result.name)
        for f in pictures:
            if f.suffix == ".pdf":
                f.unlink()
            else:
                made.append(f)
    return made


def reduce_run(run_dir: Path, out: Path, info: dict[str, Any], fit: bool = True) -> Path:
    """run_dir -> out: keep_run, then derive."""
    keep_run(run_dir, out, {**info, "fit": fit})
    derive(out, fit)
    return out


def kept_runs(results: Path) -> list[Path]:
    """Every result folder under results/ that derive() can remake: a run.json beside a compressed log."""
    return sorted(rj.parent for rj in results.rglob("run.json")
                  if any(rj.parent.glob("log.*.gz")))


def wants_fit(result: Path) -> bool:
    """Whether the run was reduced with fits (run.json's `fit`; the older records say it by a fit_rc)."""
    info = json.loads((result / "run.json").read_text())
    return bool(info.get("fit", "fit_rc" in info))


def _derive_one(result: Path) -> tuple[Path, str]:
    import warnings

    try:
        with warnings.catch_warnings():
            # the fits' trial parameters overflow exp() on the way to a minimum: 659 runs' worth of
            # such lines buried what derive has to say (a failed run is reported below)
            warnings.simplefilter("ignore", RuntimeWarning)
            derive(result, wants_fit(result))
        return result, ""
    except (AnalysisError, OSError, ValueError) as exc:
        return result, str(exc)


def ensure_derived(results: list[Path], jobs: int = 2) -> None:
    """derive() the result folders that lack their curves (a fresh clone, before `make results`)."""
    todo = [r for r in results if not (r / "e_p_loading.csv").is_file()]
    if todo:
        print(f"deriving {len(todo)} result folders (make results does them all)", flush=True)
        for r, err in derive_all(todo, jobs):
            raise AnalysisError(f"derive {r}: {err}")


def derive_all(results: list[Path], jobs: int = 1) -> list[tuple[Path, str]]:
    """derive() each result folder, `jobs` processes at a time; the (folder, error) of each that failed."""
    from concurrent.futures import ProcessPoolExecutor

    if jobs <= 1:
        done = [_derive_one(r) for r in results]
    else:
        with ProcessPoolExecutor(jobs) as pool:
            done = list(pool.map(_derive_one, results, chunksize=4))
    return [(r, err) for r, err in done if err]


def e_fixed(result: Path) -> list[tuple[float, bool]]:
    """e at the fixed pressures read off the run's quasi-static loading states, and whether the wider
    window was needed."""
    c = loading_states(result)
    values, wide = e_at_fixed(c["p"], c["e"])
    return [(float(v), bool(w)) for v, w in zip(values, wide)]


def first_stable_text(result: Path) -> str:
    """'nu, p' of the run's loosest stable packing (curves.first_stable), for the table."""
    c = loading_states(result)
    fs = first_stable(c["nu"], c["p"])
    return f"{fs[0]:.4f}, {fs[1]:.3g}" if fs else ""


def _branches(result: Path) -> str:
    fj = result / "fit" / "fit.json"
    tw = (json.loads(fj.read_text()).get("two_windows") or {}) if fj.is_file() else {}
    par = []
    for br in ("low", "high"):
        b = tw.get(br) or {}
        pp = b.get("params") or {}
        par.append("n.d." if not b.get("determined", True) else
                   "/".join(f"{pp.get(n, float('nan')):.3g}" for n in ("e0", "hs", "ns")) if pp else "")
    return " ; ".join(par)


def _knobs(result: Path, info: dict[str, Any]) -> dict[str, Any]:
    """The deck knobs of a reduced run: run.json's key (inputs/reproduce.py), else its provenance
    through the one alias table."""
    if "key" in info:
        return info["key"]["knobs"]
    from luding_analysis.io.provenance import PARAM_ALIASES

    params = read_provenance(result / "provenance.json").params
    back = {v: k for k, v in PARAM_ALIASES.items()}
    knobs = {back.get(k, k): v for k, v in params.items()}
    return {"N": 0, "dtF": 0, **knobs}


def write_table(results: Path, out: Path | None = None) -> Path:
    """results/table.md: one row per reduced run (run.json, fit/fit.json), then e at the fixed
    pressures against the paper's curve per run and per random-seed ensemble."""
    rows, groups = [], {}
    for rj in sorted(results.glob("*/run.json")):
        info = json.loads(rj.read_text())
        k = _knobs(rj.parent, info)
        ef = e_fixed(rj.parent)
        rows.append([info["id"], fmt(k["mu"]), fmt(k["mur"]), fmt(k["gr"]), str(k["N"] ** 3), str(k["seed"]),
                     fmt(k["dtF"]) if k["dtF"] else "fixed", str(info.get("np", 1)), str(info.get("steps", "")),
                     f"{info.get('wall_s', 0) / 60:.1f}"]
                    + [("" if not math.isfinite(v) else f"{'~' if w else ''}{v:.4f}") for v, w in ef]
                    + [_branches(rj.parent), first_stable_text(rj.parent)])
        groups.setdefault(re.sub(r"_s\d+", "_s*", info["id"]), []).append([v for v, _ in ef])
    head = (["run", "mu", "mu_r", "g_r", "n", "seed", "dt", "ranks", "steps", "wall [min]"]
            + [f"e({p:g})" for p in FIXED_PRESSURES] + ["e0/hs/ns low ; high", "nu, p at first stable state"])
    text = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)] + ["| " + " | ".join(r) + " |" for r in rows]
    paper = [float(v) for v in paper_curve(FIXED_PRESSURES)]
    cmp_head = ["run", "seeds"] + [f"e({p:g}) [%]" for p in FIXED_PRESSURES]
    cmp = ["| " + " | ".join(cmp_head) + " |", "|" + "---|" * len(cmp_head),
           "| paper (fitted) | | " + " | ".join(f"{e:.4f}" for e in paper) + " |"]
    for gid, es in groups.items():
        cells = []
        for i, ep in enumerate(paper):
            vals = [x[i] for x in es if math.isfinite(x[i])]
            if not vals:
                cells.append("")
            elif len(vals) == 1:
                cells.append(f"{vals[0]:.4f} ({100 * (vals[0] / ep - 1):+.1f})")
            else:
                m, sd = statistics.mean(vals), statistics.stdev(vals)
                cells.append(f"{m:.4f}±{sd:.4f} ({100 * (m / ep - 1):+.1f}±{100 * sd / ep:.1f})")
        cmp.append(f"| {gid} | {len(es)} | " + " | ".join(cells) + " |")
    out = out or results / "table.md"
    out.write_text("# All committed results (written by `inputs/reproduce.py --table`)\n\n"
                   f"e(p): model-free, read off the quasi-static loading data (E_k/E_p < {EKEP_MAX:g}), local straight "
                   "line in ln p within ±5 % (~: within ±15 %, where the thermo output is sparse); empty where "
                   "the run has no such points. Wall time: all segments. Bauer parameters of the two windows "
                   "[20, 200] ; [500, 2000]: n.d. where the run does not determine them (fewer than 20 "
                   "quasi-static points in the window, or an error above half a parameter's value; "
                   "results/<run>/fit.txt gives the reason).\n\n"
                   + "\n".join(text) + "\n\n"
                   "## e(p) against the paper's fitted curve\n\n"
                   "The paper's two Bauer branches (g_r = 0.02, mu = 0.01, mu_r = 0.1; low below p = 321, where "
                   "they meet, high above); in brackets the difference in %. Seed ensembles: mean ± standard deviation over seeds.\n\n"
                   + "\n".join(cmp) + "\n")
    return out
