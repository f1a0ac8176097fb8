"""The end-of-run report: e(p) of one or more runs beside the paper's curve, both Bauer branches
beside the paper's parameters, and one figure (the runs, the paper's branches, a peer's curve)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from luding_analysis.io.decks import COMPRESS
from luding_analysis.physics import bauer as B
from luding_analysis.physics.curves import e_at_fixed, first_stable, is_quasistatic
from luding_analysis.physics.paper import EKEP_MAX, FIXED_PRESSURES, PAPER_BAUER, PAPER_WINDOWS
from luding_analysis.physics.runs import Run, RunFits

INTRO = (
    "Two readings of which normal force limits friction: 'coulomb repulsive' (the pair style's default, "
    "Luding 2008, as LIGGGHTS' luding model) takes f_N = max(0, f_n + k_c delta), so adhesion does not "
    "reduce friction; 'coulomb net' takes the net normal force f_N = max(0, f_n), so it does.\n"
    "The paper's numbers follow the net reading (its slow run within 1 % for p = 100-1500, "
    "results/README.md); the default reading lies above them at low pressure."
)

#: The Coulomb reading of LIGGGHTS' models (docs/liggghts.md): luding limits friction by the
#: repulsive part, hooke/hysteresis by mu |F_n| of the net force.
LIGGGHTS_READING = {"luding": "repulsive", "hysteresis": "net"}


def reading(run: Run) -> str:
    """The Coulomb reading a run used: 'repulsive', 'net', or 'not stated'."""
    params = run.prov.params
    if "coulomb" in params:
        return str(params["coulomb"])
    if params.get("code") == "LIGGGHTS":
        return LIGGGHTS_READING.get(str(params.get("model")), "not stated")
    if run.prov.deck.endswith("in.compress"):
        return "repulsive"   # the deck's only reading before the knob existed
    return "not stated"


def method(run: Run) -> str:
    """Particles, growth rate, time step and spring order of a run, from its provenance."""
    p = run.prov.params
    parts = []
    if "n_particles" in p:
        parts.append(f"N = {p['n_particles']}")
    if "g_r" in p:
        parts.append(f"g_r = {p['g_r']:g}")
    if p.get("dtF"):
        parts.append(f"dt = t_c/{p['dtF']:g}")
    elif "dt" in p:
        parts.append(f"dt = {p['dt']:g}")
    if "spring_update" in p:
        parts.append(f"springs {p['spring_update']}")
    log = run.log
    if log.loop_steps:
        parts.append(f"{log.loop_steps} steps, {log.loop_seconds:.0f} s on {log.procs} rank(s)")
    return ", ".join(parts)


@dataclass
class Peer:
    """A curve from another code, drawn for comparison (e.g. results/peers/curves_*.csv)."""

    label: str
    p: np.ndarray
    e: np.ndarray


def peer_from_csv(path: Path, label: str) -> Peer:
    """A peer's curve from a CSV with columns p and e (and Ek_Ep: then its quasi-static points only)."""
    from luding_analysis.io.csvtable import read_csv

    c = read_csv(path)
    keep = (c["p"] >= 1) & (is_quasistatic(c["Ek_Ep"]) if "Ek_Ep" in c else True)
    return Peer(label, c["p"][keep], c["e"][keep])


def _value(v: float, flag: bool = False) -> str:
    return "n/a" if not np.isfinite(v) else f"{'~' if flag else ''}{v:.4f}"


def _param(x: B.Fit | None, name: str) -> str:
    if x is None:
        return "failed"
    if x.undetermined():
        return "n.d."
    v, err = x.param(name)
    return f"{v:.4g} ± {err:.2g}"


def e_table(fits: Sequence[RunFits], tags: Sequence[str]) -> list[str]:
    """p, the paper's e, each run's e read off its data and its difference from the paper."""
    paper = B.paper_curve(FIXED_PRESSURES)
    head = f"  {'p':>6} {'paper':>8}" + "".join(f" {t:>12} {'diff':>7}" for t in tags)
    lines = [head]
    cols = [e_at_fixed(f.curve.p, f.curve.e) for f in fits]
    for i, pr in enumerate(FIXED_PRESSURES):
        row = f"  {pr:>6g} {paper[i]:>8.4f}"
        for e, wide in cols:
            d = f"{100 * (e[i] / paper[i] - 1):+6.1f}%" if np.isfinite(e[i]) else ""
            row += f" {_value(e[i], wide[i]):>12} {d:>7}"
        lines.append(row)
    lines.append(f"  paper: its low branch up to p = {B.paper_crossing():.4g} (where its branches meet), its high "
                 f"branch above; runs: read off the quasi-static loading data (E_k/E_p < {EKEP_MAX:g}, local line in "
                 "ln p within ±5 %; ~: ±15 %; n/a: no such points)")
    return lines


def fit_table(fits: Sequence[RunFits], tags: Sequence[str]) -> list[str]:
    """Both branches of every run beside the paper's parameters; undetermined fits named, not shown."""
    (a, b), (c, d) = PAPER_WINDOWS
    lines = [f"  two-branch Bauer fits, windows [{a:g}, {b:g}] and [{c:g}, {d:g}] (± block bootstrap; "
             "n.d.: not determined by this run, see below)"]
    for branch, k in (("low", 0), ("high", 1)):
        lines.append(f"  {branch + ' branch':<12} {'paper':>10}" + "".join(f" {t:>18}" for t in tags))
        for name in B.BAUER_NAMES:
            lines.append(f"  {name:<12} {PAPER_BAUER[name][k]:>10.4g}"
                         + "".join(f" {_param(getattr(f.windows, branch, None), name):>18}" for f in fits))
    notes = []
    for f, t in zip(fits, tags):
        for branch in ("low", "high"):
            x = getattr(f.windows, branch, None)
            why = x.undetermined() if x is not None else "the fit failed"
            if not why:
                if x.p_range and x.p_range[0] > 1.1 * x.window[0]:
                    notes.append(f"  {t} {branch}: fitted to quasi-static points above p = {x.p_range[0]:.3g} only")
                continue
            notes.append(f"  {t} {branch}: not determined by this run: {why}; e at the fixed pressures above "
                         "holds what the run measured")
            j = f.low_joined if branch == "low" else None
            if j is not None:
                offer = ("also not determined" if j.undetermined() else
                         ", ".join(f"{n} = {_param(j, n)}" for n in B.BAUER_NAMES) + f" (rms {j.rms:.2g})")
                notes.append(f"      offered instead, labelled: the low branch with e0 held so that it meets this "
                             f"run's high branch at p = {j.joined[0]:.4g}: {offer}")
    return lines + notes


def text(fits: Sequence[RunFits], peer: Peer | None = None, ladder: Path | None = None) -> str:
    """The report as printed by `luding-analysis report` and `make run`; ladder: the model ladder's
    verdicts.csv (a line per run it covers)."""
    tags = [f"{chr(65 + i)} {reading(f.run)}" for i, f in enumerate(fits)]
    lines = [INTRO, "", "runs:"]
    for f, t in zip(fits, tags):
        fs = first_stable(f.curve.nu, f.curve.p)
        loose = f"; first stable state nu = {fs[0]:.3f} at p = {fs[1]:.3g}" if fs else ""
        lines.append(f"  {t}: {f.run.name}: coulomb {reading(f.run)}; {method(f.run)}{loose}")
    if peer is not None:
        lines.append(f"  figure only: {peer.label}")
    for f, t in zip(fits, tags):
        line = ladder_line(f.run, ladder) if ladder else None
        if line:
            lines.append(f"  {t}: {line}")
    lines += ["", "e at fixed pressures against the paper's fitted curve (g_r = 0.02, mu = 0.01, mu_r = 0.1):"]
    lines += e_table(fits, tags)
    lines += [""] + fit_table(fits, tags)
    return "\n".join(lines)


def figure(fits: Sequence[RunFits], out: Path, provenance: dict[str, Any], peer: Peer | None = None,
           stem: str = "e_p_readings") -> list[Path]:
    """e(p) of every run (quasi-static points, determined fits as lines), the paper's branches, a peer."""
    from luding_analysis.presentation.figures import plt, save

    fig, ax = plt.subplots(figsize=(6.8, 4.8))
    if peer is not None:
        ax.plot(peer.p, peer.e, ".", ms=2, color="0.65", label=peer.label)
    for i, f in enumerate(fits):
        col = f"C{i}"
        ax.plot(f.curve.p, f.curve.e, ".", ms=2, color=col, label=f"{f.run.name} (coulomb {reading(f.run)})")
        for x in (f.windows.low, f.windows.high) if f.windows else ():
            if not x.undetermined():
                q = np.geomspace(*(x.p_range or x.window), 50)   # over the data it was fitted to
                ax.plot(q, x.predict(q), "-", color=col, lw=1.5)
    pp = np.geomspace(1, 2500, 200)
    for k, ls in ((0, "--"), (1, ":")):
        ax.plot(pp, B.bauer(pp, *B.paper_branch(k)), ls, color="k", lw=1,
                label=f"paper, {'low' if k == 0 else 'high'} branch (g_r = 0.02)")
    ax.set_xscale("log")
    ax.set_xlim(5, 2500)
    e_runs = np.concatenate([f.curve.e[f.curve.p >= 5] for f in fits])
    ax.set_ylim(0.9 * min(e_runs.min(), 0.3), 1.1 * max(e_runs.max(), 0.6))
    ax.set_xlabel("p [paper units]")
    ax.set_ylabel("e")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=6.5, frameon=False, markerscale=4)
    caption = (f"Pore number e against pressure p: quasi-static loading states (E_k/E_p < {EKEP_MAX:g}) of each run "
               "with its two-branch Bauer fits where the run determines them (lines), the paper's two branches "
               "(black) and, in grey, " + (peer.label if peer else "no peer") + ".")
    return save(fig, out, stem, caption, provenance)


# ------------------------------------------------------------------ the model ladder's verdicts

#: Table 2's values of the pieces the ladder leaves out (a run elsewhere is not covered)
LADDER_TABLE2 = {"kc": 100.0, "k1": 20.0, "phi_f": 0.05, "lever": 1.0, "dist": "mono", "rolling": "on",
                 "torsion": "on", "model": "luding"}
#: the scenes of in.compress the ladder ran: what a run's provenance holds for each, and what the
#: report's line says was compared
LADDER_SCENES = {"compression": ({"drive": "grow", "tension_rate": 0.0}, "e(p) over p = 50-2000"),
                 "tension": ({"drive": "stress", "tension_rate": 0.2, "stress_targets": "500",
                              "tension_lateral": "stress"}, "sigma_t after p_c = 500")}


def _same(a: Any, b: Any) -> bool:
    try:
        return abs(float(a) - float(b)) <= 1e-9 * max(1.0, abs(float(b)))
    except (TypeError, ValueError):
        return str(a) == str(b)


def ladder_scene(run: Run) -> str | None:
    """The scene of LADDER_SCENES a run of in.compress is (None: none the ladder ran)."""
    defaults = {k.provenance: k.default for k in COMPRESS.knobs if k.provenance}   # what a run left unwritten ran at
    params = run.prov.params
    for scene, (knobs, _) in LADDER_SCENES.items():
        if all(_same(params.get(k, defaults[k]), v) for k, v in knobs.items()):
            return scene
    return None


def ladder_rows(run: Run, verdicts: Path) -> list[dict[str, str]]:
    """The rows of the model ladder's verdicts file (results/ladder/verdicts.csv, written by
    studies.ladder) for a run of a scene the ladder ran (the compression, the tension after p_c = 500)
    at its μ, μ_r and reading, Table 2 otherwise; [] for any other run or without the file."""
    import csv

    params = run.prov.params
    if not run.prov.deck.endswith("in.compress") or not Path(verdicts).is_file():
        return []
    scene = ladder_scene(run)
    if scene is None or any(k in params and not _same(params[k], v) for k, v in LADDER_TABLE2.items()):
        return []
    with open(verdicts, newline="") as fh:
        rows = list(csv.DictReader(fh))
    return [r for r in rows if r.get("scene") == scene and _same(r["mu"], params.get("mu"))
            and _same(r["mu_r"], params.get("mu_r")) and r["coulomb"] == reading(run)]


def ladder_line(run: Run, verdicts: Path) -> str | None:
    """One line: the pieces the model ladder found not needed (each left out alone, or the rung's
    set together) at 1 % and at 3 % for this run's μ, μ_r and reading, with the table it comes
    from; None where the ladder does not cover the run."""
    rows = ladder_rows(run, verdicts)
    if not rows:
        return None
    r0 = rows[0]

    def name(r: dict[str, str]) -> str:
        return r["pieces"] if " and " not in r["pieces"] else f"({r['pieces']})"

    def pieces(column: str) -> str:
        return ", ".join(name(r) for r in rows if r[column] == "not needed") or "none"

    scene = r0.get("scene", "compression")
    table = Path(verdicts).parent / ("table.md" if scene == "compression" else f"{scene}.md")
    try:
        table = table.resolve().relative_to(Path.cwd().resolve())
    except ValueError:
        pass
    return (f"model ladder ({table}; mu = {r0['mu']}, mu_r = {r0['mu_r']}, coulomb {r0['coulomb']}, "
            f"g_r = {r0['g_r']}, N = {r0['N']}, {r0['seeds']} paired seeds, {LADDER_SCENES[scene][1]}): not needed at 1 %: "
            f"{pieces('verdict_1pct')}; at 3 %: {pieces('verdict_3pct')} (of those left out, each rung alone: "
            f"{', '.join(name(r) for r in rows)})")
