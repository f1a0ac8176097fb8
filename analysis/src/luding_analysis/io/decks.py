"""The decks' knobs as data: one schema per deck (inputs/in.compress, inputs/in.plates), the one
place the knob vocabulary lives.

A knob is a `variable NAME index VALUE` of a deck (set with `-var NAME VALUE`).  Its schema
entry says its type and default, the token that names it in a run id of inputs/reproduce.py,
the name the deck's provenance.json stores it under, and what it means.  From the schemas come
the catalogue's defaults (`COMPRESS.defaults`), the run ids and their parser, the provenance
aliases (luding_analysis.io.provenance) and the knob tables of the documentation
(luding_analysis.presentation.knobs, `luding-analysis knobs --write`); a test holds each schema to
its deck's index lines, so that a knob added to a deck and not here fails it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path, PurePath
from typing import Mapping, Union

from luding_analysis.errors import AnalysisError

Value = Union[float, int, str]

#: A number as f"{v:g}" writes it (what a run id holds).
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?"
#: A list of numbers in a run id: the values joined by '-' (stargets "20 500" -> 20-500).
_NUMBER_LIST = r"[\d.e+-]+"


class KnobError(AnalysisError):
    """A knob that a deck does not have, or a value of the wrong type for it."""


def fmt(v: Value) -> str:
    """A knob's value as the decks and the run ids write it: floats in %g, integers whole
    (%g would write seed 1234567 as 1.23457e+06)."""
    return v if isinstance(v, str) else str(v) if isinstance(v, int) else f"{v:g}"


def id_part(v: Value) -> str:
    """A knob's value as it appears in a run id: lists (stargets) joined by '-'."""
    return fmt(v).replace(" ", "-")


@dataclass(frozen=True)
class Knob:
    """One knob of a deck.

    token: its prefix in a run id (None: never in an id); provenance: its key in the deck's
    provenance.json params (None: not written there); run: one of a run's knobs in the catalogue
    (its Spec and key; False for what the catalogue never varies); deck: a variable of the deck
    (False for the catalogue's own, startnu); head: always in the id (the others only when they
    differ from the default); joins: the knob whose id part this one extends without '_'
    (gru after unload: un0.5at0.2).  A default such as '${gr}' is another knob's value."""

    name: str
    type: type
    default: Value
    token: str | None = None
    provenance: str | None = None
    doc: str = ""
    choices: tuple[str, ...] = ()
    run: bool = True
    deck: bool = True
    head: bool = False
    joins: str | None = None

    def coerce(self, value: object) -> Value:
        """`value` as this knob's type; a KnobError naming the knob and the value otherwise
        (a float knob takes an int, nothing takes a bool, a str knob with choices only those)."""
        ok = (not isinstance(value, bool)) and (
            isinstance(value, (int, float)) if self.type is float else isinstance(value, self.type))
        if not ok:
            raise KnobError(f"knob {self.name!r} = {value!r}: not a {self.type.__name__}")
        if self.choices and value not in self.choices:
            raise KnobError(f"knob {self.name!r} = {value!r}: not one of {', '.join(self.choices)}")
        return self.type(value)

    def pattern(self) -> str:
        """What this knob's value looks like in a run id."""
        if self.type is int:
            return r"\d+"
        if self.type is float:
            return _NUMBER
        return "|".join(map(re.escape, self.choices)) if self.choices else _NUMBER_LIST


@dataclass(frozen=True)
class Schema:
    """The knobs of one deck: `deck` and the files it includes (whose index variables are its
    knobs too), in the order of the run id (head, then the suffixes), then the deck's others."""

    deck: str
    includes: tuple[str, ...]
    knobs: tuple[Knob, ...]

    @cached_property
    def by_name(self) -> dict[str, Knob]:
        return {k.name: k for k in self.knobs}

    def knob(self, name: str) -> Knob:
        try:
            return self.by_name[name]
        except KeyError:
            raise KnobError(f"{self.deck} has no knob {name!r}") from None

    @cached_property
    def defaults(self) -> dict[str, Value]:
        """A run's knobs and their defaults (the catalogue's DEFAULTS)."""
        return {k.name: k.default for k in self.knobs if k.run}

    @cached_property
    def provenance_names(self) -> dict[str, str]:
        """Knob -> its key in provenance.json's params, for every knob the deck writes there."""
        return {k.name: k.provenance for k in self.knobs if k.provenance}

    @cached_property
    def aliases(self) -> dict[str, str]:
        """Knob -> provenance name where the two differ (gr -> g_r): how provenance is read."""
        return {n: p for n, p in self.provenance_names.items() if n != p}

    # ------------------------------------------------------------ run ids

    def _parts(self, k: Mapping[str, Value]) -> list[str]:
        parts: list[str] = []
        for knob in self.knobs:
            if knob.token is None or not (knob.head or k[knob.name] != knob.default):
                continue
            part = f"{knob.token}{id_part(k[knob.name])}"
            if knob.joins is None:
                parts.append(part)
            elif k[knob.joins] != self.by_name[knob.joins].default:
                parts[-1] += part    # the knob it joins comes just before it and was written
        return parts

    def run_id(self, knobs: Mapping[str, Value], np: int = 1) -> str:
        """The run id of a full set of run knobs on `np` ranks: the head knobs always, the others
        where they differ from the default, in the schema's order, then _np<ranks> above 1."""
        return "_".join(self._parts(knobs) + ([f"np{np}"] if np > 1 else []))

    @cached_property
    def _id_regexes(self) -> tuple[re.Pattern, re.Pattern]:
        """(the head, one suffix part): built once per schema, not per id."""
        head = [k for k in self.knobs if k.head]
        head_re = re.compile("_".join(f"{re.escape(k.token)}(?P<{k.name}>{k.pattern()})" for k in head)
                             + r"(?P<_rest>(?:_.*)?)")
        joined = {k.joins: k for k in self.knobs if k.joins}
        alts = []
        for k in self.knobs:
            if k.token is None or k.head or k.joins:
                continue
            alt = f"{re.escape(k.token)}(?P<{k.name}>{k.pattern()})"
            if k.name in joined:
                j = joined[k.name]
                alt += f"(?:{re.escape(j.token)}(?P<{j.name}>{j.pattern()}))?"
            alts.append(alt)
        alts.append(r"np(?P<_np>\d+)")
        return head_re, re.compile("|".join(f"(?:{a})" for a in alts))

    def parse_id(self, rid: str) -> tuple[dict[str, Value], int] | None:
        """(the knobs a run id names, its ranks), or None for a string that is no run id of this
        schema, including one that is not written as run_id would write it (never raises)."""
        head_re, part_re = self._id_regexes
        m = head_re.fullmatch(rid)
        if not m:
            return None
        got = {n: v for n, v in m.groupdict().items() if n != "_rest"}
        np_ = 1
        for part in m["_rest"].split("_")[1:]:
            mm = part_re.fullmatch(part)
            if not mm:
                return None
            for name, v in mm.groupdict().items():
                if v is None:
                    continue
                if name == "_np":
                    np_ = int(v)
                elif name in got:
                    return None    # a knob named twice
                else:
                    got[name] = v
        try:
            knobs = {n: self._from_id(n, v) for n, v in got.items()}
        except ValueError:
            return None
        if self.run_id({**self.defaults, **knobs}, np_) != rid:
            return None
        return knobs, np_

    def _from_id(self, name: str, text: str) -> Value:
        knob = self.by_name[name]
        if knob.type is str and not knob.choices:
            return text.replace("-", " ")
        return knob.type(text)


def deck_numbers(path: Path) -> dict[str, float]:
    """The `variable NAME equal|index NUMBER` lines of a deck file with a plain number (Table 2's
    a0, rho, k2, gn, ... of inputs/table2.in), so that what is computed from them follows the deck."""
    line = re.compile(rf"^\s*variable\s+(\w+)\s+(?:equal|index)\s+({_NUMBER})\s*(?:#.*)?$", re.M)
    return {name: float(v) for name, v in line.findall(Path(path).read_text())}


def schema_for(deck: str) -> Schema | None:
    """The schema of the deck a provenance file names (by file name: inputs/in.plates), or None."""
    name = PurePath(deck).name
    return next((s for s in SCHEMAS if PurePath(s.deck).name == name), None)


# shorthands for the tables below
K = Knob
F, I, S = float, int, str
_RUN_ONLY = dict(deck=False)        # the catalogue's own knob: not a variable of the deck
_DECK_ONLY = dict(run=False)        # a deck variable the catalogue never varies

COMPRESS = Schema("inputs/in.compress", (
    "inputs/table2.in", "inputs/radii.in", "inputs/contact_luding.in", "inputs/contact_granular.in",
    "inputs/drive_grow.in", "inputs/drive_box.in", "inputs/drive_stress.in", "inputs/tension.in"), (
    # the head of a run id, always written
    K("mu", F, 1.0, "mu", "mu", "Coulomb friction μ = μ_s = μ_d", head=True),
    K("mur", F, 0.1, "mur", "mu_r", "rolling = torsion coefficient μ_r = μ_o", head=True),
    K("gr", F, 0.2, "gr", "g_r", "growth rate g_r (da/dt = g_r a)", head=True),
    K("N", I, 12, "N", "N", "particles per lattice side: N³ spheres", head=True),
    K("seed", I, 4711, "s", "seed", "random seed of the initial velocities", head=True),
    # then, where they differ from the default, in this order
    K("dtF", F, 0.0, "dtF", "dtF", "> 0: Δt = t_c/dtF as the particles grow (fix dt/contact); 0: fixed Δt"),
    K("unload", F, 0.0, "un", "unload", "unload down to this ν (0: no unloading)"),
    K("gru", F, 0.0, "at", "g_r_unload", "unloading rate (0: g_r; the provenance holds the rate used)",
      joins="unload"),
    K("numax", F, 0.75, "numax", "numax", "growth stops at this volume fraction"),
    K("dt", F, 2e-6, "dt", "dt", "time step (the fixed one; the start value with dtF > 0)"),
    K("gb", F, 2e-5, "gb", "gamma_b", "background viscosity (force), Table 2"),
    K("gbr", F, 1e-5, "gbr", "gamma_br", "background viscous torque (× a²), Table 2; 0: none"),
    K("spring", S, "after", "spring", "spring_update",
      "friction springs advance after the force (Luding 2008) or before (no lag)", ("after", "before")),
    K("coulomb", S, "repulsive", "coulomb", "coulomb",
      "Coulomb limit from f_n + k_c δ (repulsive) or from max(0, f_n) (net)", ("repulsive", "net")),
    K("lever", F, 1.0, "lever", "lever", "rolling/torsion lever arm in units of a'_ij (0.5: a/2)"),
    K("tdis", F, 0.1, "tdis", "disorder_time", "length of the disordering stage (time units)"),
    K("model", S, "luding", "model", "model", "contact model: inputs/contact_${model}.in",
      ("luding", "granular")),
    K("drive", S, "grow", "drive", "drive", "compression: grow the particles, shrink the box, or a pressure servo",
      ("grow", "box", "stress")),
    K("gas", S, "make", "gas", "gas", "make the disordered gas; save: also write restart.gas; start: begin "
      "from -var gasfile", ("make", "save", "start")),
    K("startnu", F, 0.0, "startnu", None, "catalogue only: a paired run starts at this ν from the dense "
      "reference's restart (it picks gasfile)", **_RUN_ONLY),
    K("kc", F, 100.0, "kc", "kc", "adhesion stiffness k_c (Table 2: 100)"),
    K("stargets", S, "20 50 100 200 500 1000 2000 1000 500 200 100 50 20", "stargets", "stress_targets",
      "drive stress: target pressures, in order (in a run id joined by '-')"),
    K("tension", F, 0.0, "tension", "tension_rate", "> 0: then uniaxial tension along z at this true strain rate"),
    K("tlateral", S, "stress", "tlateral", "tension_lateral", "tension: lateral sides at zero stress or fixed",
      ("stress", "fixed")),
    K("dist", S, "mono", "dist", "dist", "radii at the start: mono (Table 2), uniform or lognormal",
      ("mono", "uniform", "lognormal")),
    K("width", F, 1.0, "width", "width", "uniform: a_max/a_min; lognormal: standard deviation of ln a"),
    K("k1", F, 20.0, "k1", "k1", "loading stiffness k₁ (Table 2: 20; k₁ = k₂ = 100: no plasticity)"),
    K("phif", F, 0.05, "phif", "phi_f", "plasticity depth φ_f (Table 2: 0.05)"),
    K("rolling", S, "on", "rolling", "rolling", "rolling resistance; off: its block kept with μ_r = 1e-12 "
      "(the gas's blocks, so a paired run can start from it; the kernel still runs)", ("on", "off")),
    K("torsion", S, "on", "torsion", "torsion", "torsion resistance; off: its block kept with μ_o = 1e-12 "
      "(as rolling)", ("on", "off")),
    # the deck's other knobs: never in a run id
    K("stopnu", F, 1.0, None, "stop_nu", "end the run when loading reaches this ν (1: never; --check)", **_DECK_ONLY),
    K("sgain", F, 1.0, None, "stress_gain", "drive stress: servo gain (1/time)", **_DECK_ONLY),
    K("shold", F, 0.02, None, "stress_hold", "drive stress: time between hold checks", **_DECK_ONLY),
    K("sptol", F, 0.01, None, "stress_ptol", "drive stress: held when |p/p_t − 1| is below this, ...", **_DECK_ONLY),
    K("sekep", F, 0.01, None, "stress_ekep", "... E_k/E_p below this ...", **_DECK_ONLY),
    K("snutol", F, 1e-4, None, "stress_nutol", "... and |ν/ν_previous − 1| below this over one check", **_DECK_ONLY),
    K("smaxhold", I, 200, None, "stress_maxhold", "drive stress: checks per target before giving up", **_DECK_ONLY),
    K("stressfile", S, "stress_points.csv", None, None, "drive stress: where the held states go", **_DECK_ONLY),
    K("srate", F, "${gr}", None, "stress_rate", "drive stress: the servo's largest strain rate", **_DECK_ONLY),
    K("tprerate", F, "${gr}", None, "tension_pre_rate", "tension: the unloading servo's largest strain rate",
      **_DECK_ONLY),
    K("tpre", F, 1.0, None, "tension_pre", "tension: first unload to this pressure", **_DECK_ONLY),
    K("tgain", F, 0.05, None, "tension_gain", "tension: lateral servo gain (1/(time pressure))", **_DECK_ONLY),
    K("tmax", F, 0.1, None, "tension_max", "tension: stop at this strain ...", **_DECK_ONLY),
    K("tchunk", F, 0.002, None, "tension_chunk", "... or this strain past the peak once σ_zz < peak/5",
      **_DECK_ONLY),
    K("out", S, "out", None, None, "output folder", **_DECK_ONLY),
    K("vdis", F, 0.1, None, "disorder_vrms", "disordering: rms velocity per component", **_DECK_ONLY),
    K("dnu", F, 0.0005, None, "dnu", "thermo output every dnu of volume fraction ...", **_DECK_ONLY),
    K("dtout", F, 0.02, None, "dtout", "... and at least every dtout time units", **_DECK_ONLY),
    K("dumpnu", S, "0.5 0.6 0.7", None, "dump_nu", "dumps on loading at these ν (and always at numax)",
      **_DECK_ONLY),
    K("skin", F, 2e-4, None, "skin", "neighbour skin", **_DECK_ONLY),
    K("stop", S, "none", None, None, "disorder: end after the disordering stage", ("none", "disorder"),
      **_DECK_ONLY),
    K("gasfile", S, "none", None, "gasfile", "with gas start: the restart.gas to begin from", **_DECK_ONLY),
    K("rsteps", I, 200000, None, None, "a restart file every rsteps steps of growth (0: none)", **_DECK_ONLY),
    K("resume", S, "none", None, None, "restart file to continue from", **_DECK_ONLY),
    K("rstage", S, "none", None, None, "its stage: load or unload (none: a fresh run)", ("none", "load", "unload"),
      **_DECK_ONLY),
    K("cmd", S, "direct lmp run, see equivalent_command", None, None,
      "the wrapper's exact command line (provenance's command)", **_DECK_ONLY),
))

# inputs/plates.py's runs set these as strings; no run ids (its runs are named by hand)
PLATES = Schema("inputs/in.plates", ("inputs/table2.in", "inputs/plates_row.in"), tuple(
    K(*args) for args in (
        ("N", I, 1000, None, "N", "spheres"),
        ("nu0", F, 0.25, None, "nu0", "volume fraction of the random loose start"),
        ("test", S, "compact", None, "test", "die compaction or tensile test", ("compact", "tension")),
        ("lateral", S, "periodic", None, "lateral", "laterally periodic or between side walls",
         ("periodic", "walls")),
        ("sides", S, "pair", None, "sides", "side walls: the particles' own law (pair) or the normal law alone",
         ("pair", "smooth")),
        ("mu", F, 1.0, None, "mu", "Coulomb friction μ = μ_s = μ_d"),
        ("mur", F, 0.1, None, "mu_r", "rolling = torsion coefficient"),
        ("lever", F, 1.0, None, None, "rolling/torsion lever arm in units of a'_ij"),
        ("spring", S, "before", None, "spring_update", "friction springs advance before the force or after",
         ("before", "after")),
        ("coulomb", S, "repulsive", None, "coulomb", "Coulomb limit from f_n + k_c δ or net", ("repulsive", "net")),
        ("dt", F, 8e-6, None, "dt", "time step (make run's method)"),
        ("rate", F, 0.5, None, "rate", "piston speed on loading, H0 per time unit"),
        ("urate", F, 0.02, None, "urate", "piston speed on unloading, H0 per time unit"),
        ("ptarget", F, 1000.0, None, "ptarget", "consolidation stress of the piston"),
        ("hold", F, 0.05, None, "hold", "time held at ptarget"),
        ("unloadto", F, 10.0, None, "unloadto", "unload the piston to this stress"),
        ("pullrate", F, 0.2, None, "pullrate", "tension: plate speed, H_c per time unit"),
        ("pullmax", F, 0.1, None, "pullmax", "tension: largest strain"),
        ("dout", F, 0.01, None, None, "a row of plates.csv every dout time units"),
        ("tmax", F, 20.0, None, None, "give up (an error) after this much time in one phase"),
        ("seed", I, 4711, None, "seed", "placement seed"),
        ("gb", F, 2e-5, None, "gamma_b", "background viscosity (force), Table 2"),
        ("gbr", F, 1e-5, None, "gamma_br", "background viscous torque (× a²), Table 2"),
        ("skin", F, 2e-4, None, None, "neighbour skin"),
        ("out", S, "out", None, None, "output folder"),
        ("kc", F, 100.0, None, "kc", "adhesion stiffness k_c (Table 2: 100)"),
        ("rolling", S, "on", None, "rolling", "rolling resistance; off: its block left out", ("on", "off")),
        ("torsion", S, "on", None, "torsion", "torsion resistance; off: its block left out", ("on", "off")),
        ("k1", F, 20.0, None, "k1", "loading stiffness k₁ (Table 2: 20)"),
        ("phif", F, 0.05, None, "phi_f", "plasticity depth φ_f (Table 2: 0.05)"),
    )))

SCHEMAS: tuple[Schema, ...] = (COMPRESS, PLATES)
