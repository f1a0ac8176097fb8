"""Command line: luding-analysis {inspect,fit,structure,figures,compare,report,reduce,derive,table,packing,fields,knobs}."""

from __future__ import annotations

import argparse
import json
import sys
from collections import defaultdict
from pathlib import Path
from typing import Sequence

import numpy as np


from luding_analysis import __version__
from luding_analysis.errors import AnalysisError
from luding_analysis.io.logs import parse_aliases
from luding_analysis.physics.paper import EKEP_MAX, PAPER_WINDOWS
from luding_analysis.io.provenance import product_provenance
from luding_analysis.physics.runs import FitSettings, Run, RunFits, fit_run, load_run
from luding_analysis.presentation.run_products import json_default, settings_dict

EXIT_ERROR = 1  # data problems; argparse exits 2 on usage errors


def _common(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("file names (defaults: see analysis/README.md)")
    g.add_argument("--log", metavar="NAME", help="log file inside RUN_DIR (default: log.lammps, else the one *.log / log.*)")
    g.add_argument("--provenance", metavar="NAME", help="provenance JSON inside RUN_DIR (default: provenance.json)")
    g.add_argument("--dumps", metavar="GLOB", help="dump file pattern inside RUN_DIR (default: dump.*.lammpstrj, *.lammpstrj, dump.*)")
    g.add_argument("--alias", metavar="RAW=NAME", action="append", default=[],
                   help="rename a thermo column, e.g. --alias c_ek=Ek (repeatable; LIGGGHTS logs)")
    g.add_argument("--alias-file", metavar="JSON", help="JSON object of RAW: NAME column renames")


def _curve_opts(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("e(p) curve")
    g.add_argument("--branch", choices=("loading", "unloading", "all"), default="loading",
                   help="which lines to use (default: loading; from the 'grow' column, else from nu rising)")
    g.add_argument("--no-qs-filter", action="store_true", help=f"keep all states, not only E_k/E_p < {EKEP_MAX:g}")
    g.add_argument("--ekep-max", type=float, default=EKEP_MAX, help=f"quasi-static threshold on E_k/E_p (default {EKEP_MAX:g})")


def _fit_opts(p: argparse.ArgumentParser) -> None:
    _curve_opts(p)
    g = p.add_argument_group("fits")
    g.add_argument("--window", nargs=2, type=float, action="append", metavar=("LO", "HI"),
                   help="a fixed fit window in paper pressure units; give it twice (default: 20 200 and 500 2000)")
    g.add_argument("--search-range", nargs=2, type=float, default=(20.0, 2000.0), metavar=("LO", "HI"),
                   help="pressure range of the crossover search (default 20 2000)")
    g.add_argument("--no-search", action="store_true", help="skip the crossover search")
    g.add_argument("--bootstrap", type=int, default=200, metavar="N",
                   help="block-bootstrap resamples per fixed-window fit (0: naive errors only; default 200)")
    g.add_argument("--min-points", type=int, default=8, help="fewest points a fit window may hold (default 8)")
    g.add_argument("--seed", type=int, default=12345, help="random seed of the bootstrap")


def _aliases(args: argparse.Namespace) -> dict[str, str]:
    out: dict[str, str] = {}
    if getattr(args, "alias_file", None):
        path = Path(args.alias_file)
        try:
            data = json.loads(path.read_text())
        except FileNotFoundError:
            raise AnalysisError(f"alias file not found: {path}") from None
        except (OSError, json.JSONDecodeError) as exc:
            raise AnalysisError(f"cannot read alias file {path}: {exc}") from exc
        if not isinstance(data, dict):
            raise AnalysisError(f"alias file {path} must hold a JSON object RAW: NAME")
        out.update({str(k): str(v) for k, v in data.items()})
    try:
        out.update(parse_aliases(getattr(args, "alias", [])))
    except ValueError as exc:
        raise AnalysisError(str(exc)) from exc
    return out


def _load(args: argparse.Namespace, path: str) -> Run:
    return load_run(path, args.log, args.provenance, args.dumps, _aliases(args))


def _settings(args: argparse.Namespace) -> FitSettings:
    windows = args.window or list(PAPER_WINDOWS)
    if len(windows) != 2:
        raise AnalysisError(f"give --window exactly twice (low and high branch), not {len(windows)} time(s)")
    return FitSettings(windows=(tuple(windows[0]), tuple(windows[1])),  # type: ignore[arg-type]
                       search_range=tuple(args.search_range), auto_crossover=not args.no_search,  # type: ignore[arg-type]
                       n_boot=args.bootstrap, min_points=args.min_points, branch=args.branch,
                       quasistatic=not args.no_qs_filter, ekep_max=args.ekep_max, seed=args.seed)


def _out(args: argparse.Namespace, run_dir: str) -> Path:
    if args.out:
        return Path(args.out)
    p = Path(run_dir)
    return (p.parent if p.is_file() else p) / "analysis"


# ---------------------------------------------------------------------------------------------


def cmd_inspect(args: argparse.Namespace) -> int:
    run = _load(args, args.run_dir)
    log = run.log
    print(f"{log.path}: {log.program or 'unknown program'} {log.version}".rstrip())
    print(f"provenance: {run.files.provenance or 'none found'}; dumps: {len(run.files.dumps)} file(s)")
    for r in log.runs:
        state = "complete" if r.complete else "NOT complete (killed or errored)"
        steps = f"steps {r['Step'][0]}..{r['Step'][-1]}" if len(r) and "Step" in r else ""
        print(f"  run {r.index}: {len(r)} lines, {steps}, {state}; skipped {r.skipped_lines} odd line(s)")
        print(f"    columns: {' '.join(r.names)}")
        if r.renamed:
            print(f"    renamed: {', '.join(f'{a}->{b}' for a, b in r.renamed.items())}")
        if r.derived:
            print(f"    derived: {', '.join(r.derived)}")
    if log.truncated_last_line:
        print("  last line was cut off (no newline) and dropped")
    for lineno, text in log.warnings[:10]:
        print(f"  line {lineno}: {text}")
    if len(log.warnings) > 10:
        print(f"  ... and {len(log.warnings) - 10} more warnings")
    for lineno, text in log.errors:
        print(f"  line {lineno}: {text}")
    return 0


def cmd_fit(args: argparse.Namespace) -> int:
    from luding_analysis.presentation.run_products import write_fit

    print(write_fit(_load(args, args.run_dir), _settings(args), _out(args, args.run_dir)), end="")
    return 0


def cmd_structure(args: argparse.Namespace) -> int:
    from luding_analysis.presentation.run_products import write_structure

    out = _out(args, args.run_dir)
    run = _load(args, args.run_dir)
    print(write_structure(run, out, args.steps, args.count, args.rmax, args.bins, args.rattler))
    print(f"wrote structure.csv, structure.md, gr.csv, coordination.csv, gr_{run.name}.png/.pdf in {out}")
    return 0


def cmd_figures(args: argparse.Namespace) -> int:
    from luding_analysis.presentation import figures as F

    runs = [_load(args, d) for d in args.run_dirs]
    out = Path(args.out)
    settings = _settings(args)
    prov = product_provenance([(r.name, r.prov) for r in runs], {"settings": settings_dict(settings)})
    written = F.pressure_density(runs, out, prov)
    written += F.pore_number_sweep(runs, out, prov, settings.quasistatic, settings.ekep_max)
    skipped = []
    for run in runs:
        stem = "fig3_bauer" if len(runs) == 1 else f"fig3_bauer_{run.name}"
        try:
            fits = fit_run(run, settings)
        except AnalysisError as exc:  # one run without a fit must not cost the other figures
            skipped.append(f"{stem}: {exc}")
        else:
            written += F.bauer_branches(fits, out, product_provenance([(run.name, run.prov)],
                                                                      {"settings": settings_dict(settings)}), stem=stem)
        if run.files.dumps and not args.no_gr:
            from luding_analysis.physics.structure import StructureAnalysis

            grs = StructureAnalysis(run, args.gr_steps, args.gr_count, 5.0, 200, 2).run().grs
            written += F.pair_correlations(grs, out, product_provenance([(run.name, run.prov)]),
                                           stem="fig4_gr" if len(runs) == 1 else f"fig4_gr_{run.name}")
    print("wrote " + ", ".join(p.name for p in written) + f" in {out}")
    for note in skipped:
        print(f"luding-analysis: skipped {note}", file=sys.stderr)
    return 1 if skipped else 0


def cmd_compare(args: argparse.Namespace) -> int:
    from luding_analysis.presentation.tables import markdown, results_rows, with_errors, write_ensembles, write_paper_comparison, write_results

    runs = [_load(args, d) for d in args.run_dirs]
    settings = _settings(args)
    fits: list[RunFits] = [fit_run(r, settings) for r in runs]
    out = Path(args.out) if args.out else Path("comparison")
    prov = product_provenance([(r.name, r.prov) for r in runs], {"settings": settings_dict(settings)})
    written = write_results(fits, out, prov) + write_paper_comparison(fits, out, prov)
    groups: dict[str, list[RunFits]] = defaultdict(list)
    for f in fits:
        key = " ".join(f"{k}={v}" for k, v in f.run.prov.group_key()) or "(no parameters)"
        groups[key].append(f)
    written += write_ensembles(groups, out, prov)
    rows = [r for r in results_rows(fits) if r["fit"] in ("data (model-free)", "window low", "window high")]
    print(markdown(with_errors(rows), ["run", "label", "fit", "n", "e0", "hs", "ns", "e(20)", "e(100)",
                                       "e(500)", "e(1500)"]))
    for f in fits:
        if f.comparison:
            print(f"{f.run.name}: best by AIC {f.comparison.best('aic')}, by BIC {f.comparison.best('bic')}"
                  + (f"; crossover p = {f.search.crossover:.4g}" if f.search else ""))
    print("wrote " + ", ".join(str(p) for p in written))
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from luding_analysis.presentation import report as R

    runs = [_load(args, d) for d in args.run_dirs]
    settings = _settings(args)
    fits = [fit_run(r, settings) for r in runs]
    peer = R.peer_from_csv(Path(args.peer), args.peer_label) if args.peer else None
    ladder = Path(args.ladder) if args.ladder else _ladder_verdicts()
    text = R.text(fits, peer, ladder)
    print(text)
    if args.out:
        out = Path(args.out)
        prov = product_provenance([(r.name, r.prov) for r in runs],
                                  {"settings": settings_dict(settings), "peer": args.peer})
        written = R.figure(fits, out, prov, peer)
        (out / "report.txt").write_text(text + "\n")
        (out / "report.json").write_text(json.dumps({"provenance": prov, "runs": [f.as_dict() for f in fits]},
                                                    indent=1, default=json_default) + "\n")
        print(f"\nwrote {out / 'report.txt'}, {out / 'report.json'}, " + ", ".join(str(p) for p in written))
    return 0


def _ladder_verdicts() -> Path | None:
    """The model ladder's verdicts of the checkout (results/ladder/verdicts.csv), None outside one."""
    try:
        path = _repository(Path.cwd().resolve()) / "results" / "ladder" / "verdicts.csv"
    except AnalysisError:
        return None
    return path if path.is_file() else None


def cmd_reduce(args: argparse.Namespace) -> int:
    from luding_analysis.jobs.results import reduce_run

    run_dir = Path(args.run_dir)
    out = reduce_run(run_dir, Path(args.out), {"id": run_dir.resolve().name}, fit=not args.no_fit)
    print(f"reduced {run_dir} into {out}")
    return 0


def cmd_derive(args: argparse.Namespace) -> int:
    from luding_analysis.jobs.results import derive_all, kept_runs

    folders: list[Path] = []
    for name in args.results:
        d = Path(name)
        if not d.is_dir():
            raise AnalysisError(f"derive: {d} is not a folder")
        folders += [d] if (d / "run.json").is_file() else kept_runs(d)
    if not folders:
        raise AnalysisError(f"derive: no result folder (run.json beside a log.*.gz) in {' '.join(args.results)}")
    failed = derive_all(folders, args.jobs)
    for d, err in failed:
        print(f"luding-analysis: derive {d}: {err}", file=sys.stderr)
    print(f"derived {len(folders) - len(failed)} of {len(folders)} result folders")
    return EXIT_ERROR if failed else 0


def cmd_table(args: argparse.Namespace) -> int:
    from luding_analysis.jobs.results import write_table

    print(write_table(Path(args.results), Path(args.out) if args.out else None))
    return 0


def cmd_packing(args: argparse.Namespace) -> int:
    from luding_analysis.presentation import packing as P

    run = _load(args, args.run_dir)
    out = _out(args, args.run_dir)
    prov = product_provenance([(run.name, run.prov)], {"slab_diameters": args.slab, "count": args.count})
    written = P.figure(run, out, prov, args.count, args.slab)
    print("wrote " + ", ".join(str(p) for p in written))
    return 0


def cmd_fields(args: argparse.Namespace) -> int:
    from luding_analysis.io.csvtable import write_csv
    from luding_analysis.io.dumps import read_tables
    from luding_analysis.physics.axisymmetric import Rings, ring_fields, section_fields
    from luding_analysis.physics.coarse_grain import Grid, Kernel, coarse_grain, state_of_frame, time_average

    if args.plot and not (args.rings or args.section) and len(args.axes) == 3:
        raise AnalysisError("--plot draws lines over one axis or maps over two (or rings), not a grid along --axes xyz")
    frames = read_tables(args.atoms)
    contacts = {t.step: t for t in read_tables(args.contacts)} if args.contacts else {}
    box, periodic = frames[0].box, frames[0].periodic
    if args.rings:      # (r, z) about the vertical axis through (cx, cy), over the box's heights
        cx, cy, radius = args.rings
        rings = Rings.regular((cx, cy), radius, (box[2][0], box[2][1]), (args.cells, args.cells))
        coordinates = [dict(zip("rz", point)) for point in rings.points]
        grain = lambda state: ring_fields(rings, box, periodic, kernel, *state)  # noqa: E731
        components = "rtz"
    elif args.section:  # means over the section r < RADIUS about the vertical axis through (cx, cy), along z
        cx, cy, radius = args.section
        heights = box[2][0] + (np.arange(args.cells) + 0.5) * (box[2][1] - box[2][0]) / args.cells
        coordinates = [{"z": h} for h in heights]
        grain = lambda state: section_fields(heights, radius, (cx, cy), box, periodic, kernel, *state)  # noqa: E731
        components = "rtz"
    else:
        if not args.axes or set(args.axes) - set("xyz") or len(set(args.axes)) != len(args.axes):
            raise AnalysisError(f"--axes {args.axes}: give one to three of x, y and z, each once")
        grid = Grid.regular(box, periodic, {"xyz".index(a): args.cells for a in args.axes})
        coordinates = [{"xyz"[a]: point[n] for n, a in enumerate(grid.axes)} for point in grid.points]
        grain = lambda state: coarse_grain(grid, kernel, *state)  # noqa: E731
        components = "xyz"
    kernel = Kernel(args.kernel, args.width)
    fields = []
    for frame in frames:
        if not np.allclose(frame.box, box):
            raise AnalysisError(f"{args.atoms}: the box changes at step {frame.step}: one grid cannot average it")
        if args.contacts and frame.step not in contacts:
            raise AnalysisError(f"{args.contacts}: no contacts at step {frame.step} of {args.atoms}")
        fields.append(grain(state_of_frame(frame, contacts.get(frame.step), tuple(args.pair), tuple(args.force),
                                           args.material_density)))
    mean = time_average(fields)
    pairs = [(components[a] + components[b], a, b) for a, b in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))]
    coordinate_names = list(coordinates[0])
    rows = []
    for k, row in enumerate(coordinates):
        row["density"] = mean.density[k]
        row.update({f"v{c}": mean.velocity[k, n] for n, c in enumerate(components)})
        row.update({f"Pk_{name}": mean.kinetic[k, a, b] for name, a, b in pairs})
        row.update({f"Pc_{name}": mean.contact[k, a, b] for name, a, b in pairs})
        rows.append(row)
    out = write_csv(rows, Path(args.out))
    print(f"wrote {out}: {len(rows)} points, {len(frames)} frames averaged, {args.kernel} kernel of width {args.width:g}")
    if args.plot:
        from luding_analysis.io.provenance import product_provenance
        from luding_analysis.presentation.field_maps import draw

        inputs = {"atoms": str(args.atoms), "contacts": str(args.contacts or ""), "frames": len(frames)}
        for path in draw(rows, coordinate_names, components, Path(args.plot), product_provenance([], inputs)):
            print(f"wrote {path}")
    return 0


def _repository(start: Path) -> Path:
    """The checkout the docs are in: LUDING_ROOT, else the first folder up from `start` with inputs/in.compress."""
    import os

    if os.environ.get("LUDING_ROOT"):
        return Path(os.environ["LUDING_ROOT"])
    for d in (start, *start.parents):
        if (d / "inputs" / "in.compress").is_file():
            return d
    raise AnalysisError(f"no checkout (inputs/in.compress) above {start}: give --root")


def cmd_knobs(args: argparse.Namespace) -> int:
    from luding_analysis.presentation.knobs import SECTIONS, current, rewrite

    root = Path(args.root) if args.root else _repository(Path.cwd().resolve())
    if args.write:
        for path in rewrite(root):
            print(f"rewrote {path}")
        return 0
    def state(s) -> str:
        try:
            return "current" if current(root, s) == s.make() else "differs from the schema"
        except AnalysisError:
            return "missing"

    states = {s: state(s) for s in SECTIONS}
    if args.check:
        for s, st in states.items():
            if st != "current":
                print(f"{s.path}: section knobs:{s.name} {st} (luding-analysis knobs --write)")
        return EXIT_ERROR if set(states.values()) != {"current"} else 0
    for s, st in states.items():
        print(f"{s.path}, section knobs:{s.name} (there: {st}):\n\n{s.make()}\n")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="luding-analysis",
        description="Analyse isotropic-compression runs: e(p) curves, Bauer fits, structure, figures, tables. "
                    "A RUN_DIR holds log.lammps (or one *.log / log.*), provenance.json and dumps "
                    "(dump.*.lammpstrj); a log file may be given instead of the folder.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("inspect", help="list the runs, columns and oddities of a log",
                       description="List the runs, columns, warnings and oddities of a run's log.")
    p.add_argument("run_dir", metavar="RUN_DIR")
    _common(p)
    p.set_defaults(func=cmd_inspect)

    p = sub.add_parser("fit", help="Bauer fits of one run (two windows, crossover search, model comparison)",
                       description="Fit Bauer's law to the e(p) curve of one run: the paper's two windows, a "
                                   "crossover search, single-branch and power-law alternatives; writes fit.json, "
                                   "results.csv/.md and paper_comparison.csv/.md.")
    p.add_argument("run_dir", metavar="RUN_DIR")
    p.add_argument("--out", metavar="DIR", help="output folder (default RUN_DIR/analysis)")
    _common(p)
    _fit_opts(p)
    p.set_defaults(func=cmd_fit)

    p = sub.add_parser("structure", help="g(r), coordination numbers, rattlers and bond order q6 at dumps of one run",
                       description="Pair correlation g(r) (r in mean diameters), coordination-number distribution "
                                   "and rattler fraction at chosen dumps of one run.")
    p.add_argument("run_dir", metavar="RUN_DIR")
    p.add_argument("--steps", type=int, nargs="+", metavar="STEP", help="dump steps to analyse (default: spread over all)")
    p.add_argument("--count", type=int, default=6, help="how many dumps when --steps is not given (default 6)")
    p.add_argument("--rmax", type=float, default=5.0, help="largest r / mean diameter (default 5, at most half the box)")
    p.add_argument("--bins", type=int, default=200, help="g(r) bins (default 200)")
    p.add_argument("--rattler", type=int, default=2, help="rattlers have fewer contacts than this (default 2)")
    p.add_argument("--out", metavar="DIR", help="output folder (default RUN_DIR/analysis)")
    _common(p)
    p.set_defaults(func=cmd_structure)

    p = sub.add_parser("figures", help="the paper's Figs. 1-3 and g(r) for one or more runs",
                       description="Fig. 1 (p d/k against nu), Fig. 2 (e against p, all runs), Fig. 3 (two Bauer "
                                   "branches, per run) and g(r) at several pressures; PNG + PDF + caption file.")
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    p.add_argument("--out", metavar="DIR", required=True, help="output folder")
    p.add_argument("--no-gr", action="store_true", help="skip the g(r) figure")
    p.add_argument("--gr-steps", type=int, nargs="+", metavar="STEP", help="dump steps for g(r)")
    p.add_argument("--gr-count", type=int, default=5, help="how many dumps for g(r) (default 5)")
    _common(p)
    _fit_opts(p)
    p.set_defaults(func=cmd_figures)

    p = sub.add_parser("compare", help="results table of several runs, against the paper and over seeds",
                       description="Fit every run; write results.csv/.md (one row per run and fit), "
                                   "paper_comparison.csv/.md and, for runs equal but for their seed, ensembles.csv/.md.")
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    p.add_argument("--out", metavar="DIR", help="output folder (default ./comparison)")
    _common(p)
    _fit_opts(p)
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("report", help="e(p) of runs beside the paper, both Bauer branches, one figure",
                       description="The end-of-run report (make run's): e at fixed pressures of every run "
                                   "against the paper's curve, the two-branch Bauer fits beside the paper's "
                                   "parameters (a fit the run does not determine is named, not shown), and "
                                   "with --out the figure e_p_readings.png, report.txt and report.json.")
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    p.add_argument("--out", metavar="DIR", help="write the figure and the report here")
    p.add_argument("--peer", metavar="CSV", help="another code's curve for the figure (columns p, e[, Ek_Ep])")
    p.add_argument("--peer-label", default="peer", help="its legend label")
    p.add_argument("--ladder", metavar="CSV", help="the model ladder's verdicts (default: the checkout's "
                   "results/ladder/verdicts.csv): a line per run it covers")
    _common(p)
    _fit_opts(p)
    p.set_defaults(func=cmd_report)

    p = sub.add_parser("reduce", help="a run folder into the results layout (curves, fits, structure, run.json)",
                       description="Reduce a run folder into the layout of results/<run>/: p_nu.csv, "
                                   "e_p_loading.csv (and unloading), the thermo log, provenance and deck, fit/ "
                                   "and fit.txt, structure/ at the dumps, run.json.")
    p.add_argument("run_dir", metavar="RUN_DIR")
    p.add_argument("--out", metavar="DIR", required=True, help="the result folder, e.g. results/<run>")
    p.add_argument("--no-fit", action="store_true", help="curves only: no fit, no structure")
    p.set_defaults(func=cmd_reduce)

    p = sub.add_parser("derive", help="make a kept result folder's derived files again (make results)",
                       description="From what results/<run>/ keeps (the compressed log, provenance.json, run.json, "
                                   "the structure tables) make p_nu.csv, e_p_*.csv, fit/, fit.txt and the g(r) "
                                   "picture again. They are not committed.")
    p.add_argument("results", metavar="RESULT_DIR", nargs="+",
                   help="result folders, or a folder holding them (e.g. results: every run.json under it)")
    p.add_argument("--jobs", type=int, default=1, help="processes at a time (default 1)")
    p.set_defaults(func=cmd_derive)

    p = sub.add_parser("table", help="table.md over every reduced run of a results folder",
                       description="One row per reduced run (e at fixed pressures, both branches, first stable "
                                   "state), then e against the paper's curve per run and per random-seed ensemble.")
    p.add_argument("results", metavar="RESULTS_DIR")
    p.add_argument("--out", metavar="FILE", help="default RESULTS_DIR/table.md")
    p.set_defaults(func=cmd_table)

    p = sub.add_parser("packing", help="pictures of the packing at its loosest stable state and denser",
                       description="Slabs through the box at the loosest quasi-static loading dump, the densest "
                                   "and between, spheres coloured by contact number (packing.png/.pdf).")
    p.add_argument("run_dir", metavar="RUN_DIR")
    p.add_argument("--out", metavar="DIR", help="output folder (default RUN_DIR/analysis)")
    p.add_argument("--count", type=int, default=3, help="how many states (default 3)")
    p.add_argument("--slab", type=float, default=1.0, help="slab thickness in mean diameters (default 1)")
    _common(p)
    p.set_defaults(func=cmd_packing)

    p = sub.add_parser("fields", help="coarse-grained density, velocity and stress from dumps (time-averaged)",
                       description="Coarse-grained fields (luding_analysis.physics.coarse_grain) on a grid along "
                                   "AXES of the box, the other axes averaged, over every frame of a per-atom dump "
                                   "(id x y z vx vy vz, and mass or radius), with the contact stress from a local "
                                   "dump at the same steps (the two atoms' ids and the force on the first: compute "
                                   "property/local patom1 patom2 and compute pair/local p10 p11 p12, pair luding's "
                                   "whole contact force). Writes a CSV: the grid coordinates, density, velocity, and "
                                   "the kinetic (Pk_) and contact (Pc_) parts of the pressure tensor (compression positive).")
    p.add_argument("atoms", metavar="ATOMS_DUMP")
    p.add_argument("--contacts", metavar="LOCAL_DUMP", help="the contacts' local dump (default: no contact stress)")
    p.add_argument("--pair", nargs=2, metavar="COLUMN", default=["c_pp[1]", "c_pp[2]"],
                   help="the local dump's columns of the two atoms' ids (default c_pp[1] c_pp[2])")
    p.add_argument("--force", nargs=3, metavar="COLUMN", default=["c_pl[1]", "c_pl[2]", "c_pl[3]"],
                   help="its columns of the force on the first atom (default c_pl[1] c_pl[2] c_pl[3])")
    p.add_argument("--axes", default="z", help="the grid's axes, e.g. z, xz or xyz (default z)")
    about = p.add_mutually_exclusive_group()
    about.add_argument("--rings", nargs=3, type=float, metavar=("CX", "CY", "RADIUS"),
                       help="instead of --axes: rings (r, z) about the vertical axis through (CX, CY) out to RADIUS, over "
                            "the box's heights, azimuthal means in the components r, t (theta), z (a silo, a round die)")
    about.add_argument("--section", nargs=3, type=float, metavar=("CX", "CY", "RADIUS"),
                       help="instead of --axes: means over the section r < RADIUS about the vertical axis through "
                            "(CX, CY), along z, in the components r, t, z (a silo's slices: pi RADIUS^2 Pzz is the "
                            "force a slice transmits)")
    p.add_argument("--cells", type=int, default=40, help="grid cells along each axis (rings: along r and z; default 40)")
    p.add_argument("--kernel", choices=("gaussian", "lucy"), default="gaussian")
    p.add_argument("--width", type=float, required=True, help="kernel width (gaussian: its standard deviation)")
    p.add_argument("--material-density", type=float, help="for masses from the radius column (no mass column)")
    p.add_argument("--out", required=True, metavar="CSV")
    p.add_argument("--plot", metavar="PNG", help="also draw density, speed and pressure: lines over one coordinate, "
                                                   "maps over two (rings: r and z)")
    p.set_defaults(func=cmd_fields)

    p = sub.add_parser("knobs", help="the decks' knob tables (run ids, provenance names, defaults) for the docs",
                       description="Print the knob tables made from the decks' schemas (luding_analysis.io.decks): "
                                   "the run-id parts (results/README.md) and every knob of inputs/in.compress and "
                                   "inputs/in.plates (docs/scene.md); --write rewrites those sections in place "
                                   "between their marker comments, --check exits 1 where one differs.")
    p.add_argument("--write", action="store_true", help="rewrite the sections in the docs")
    p.add_argument("--check", action="store_true", help="only say which sections differ (exit 1 if any)")
    p.add_argument("--root", metavar="DIR", help="the checkout (default: LUDING_ROOT, else found from here up)")
    p.set_defaults(func=cmd_knobs)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except AnalysisError as exc:
        print(f"luding-analysis: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except ValueError as exc:  # bad numbers in options, r_max beyond half the box, ...
        print(f"luding-analysis: error: {exc}", file=sys.stderr)
        return EXIT_ERROR


if __name__ == "__main__":
    sys.exit(main())
