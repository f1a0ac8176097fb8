"""Whether a report made again (a Markdown table, a csv) says what the committed one says: the
text around the numbers exactly, each number to a tolerance that follows from its own stated
error, else from the digits it is printed with.  Fits and bootstraps end in round-off that differs
between CPUs and BLAS kernels, so a byte comparison fails on another machine although nothing that
the numbers claim has changed; a number moved by a tenth of its own error has.

The rules, one number at a time:
- `v ± e` (or `v±e`): v and e each within ERROR_FRACTION of the committed e (or one unit of their
  committed last printed digit, if that is larger);
- a csv column `q mean` beside `q sem`: the mean and the sem each within ERROR_FRACTION of the
  committed sem;
- any other number with a decimal point or an exponent: one unit of the committed number's last
  printed digit (a round-off that crosses a rounding edge moves the last digit by one);
- a whole number (a count, a seed, a step): exactly.
The line naming the commit a report was made at is left out (`at commit <hash>`)."""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass
from pathlib import Path

#: how far a number may move, as a fraction of its own stated error
ERROR_FRACTION = 0.1

COMMIT = re.compile(r"at commit [0-9a-f]{7,40}")
# a number standing alone (not part of a name such as mu0.01_s4711 or k_2); − is the minus sign
NUMBER = re.compile(r"(?<![\w.])[-+−]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w])")
PLUS_MINUS = re.compile(r"\s*±\s*")


@dataclass(frozen=True)
class Number:
    text: str

    @property
    def value(self) -> float:
        return float(self.text.replace("−", "-"))

    @property
    def whole(self) -> bool:
        """A count, a seed, a step: compared exactly."""
        return not re.search(r"[.eE]", self.text)

    @property
    def unit(self) -> float:
        """One unit of the last printed digit."""
        mantissa, _, exponent = self.text.lower().partition("e")
        decimals = len(mantissa.partition(".")[2])
        return 10.0 ** (int(exponent or 0) - decimals)


def _split(line: str) -> tuple[list[str], list[Number]]:
    """A line's text between its numbers, and the numbers."""
    texts, numbers, at = [], [], 0
    for m in NUMBER.finditer(line):
        texts.append(line[at:m.start()])
        numbers.append(Number(m.group()))
        at = m.end()
    texts.append(line[at:])
    return texts, numbers


def _close(made: Number, committed: Number, error: float | None) -> bool:
    if made.whole and committed.whole and error is None:
        return made.text == committed.text
    tolerance = committed.unit * (1 + 1e-9)
    if error is not None:
        tolerance = max(tolerance, ERROR_FRACTION * abs(error))
    return abs(made.value - committed.value) <= tolerance


def line_differences(made: str, committed: str, errors: list[float | None] | None = None) -> str | None:
    """Why one line made again differs from the committed one, None if it does not.  `errors`: the
    stated error of each of the committed line's numbers where a neighbour (a csv's sem column)
    states it; otherwise the numbers' own `± e` pairs state theirs."""
    texts_m, nums_m = _split(COMMIT.sub("at commit X", made))
    texts_c, nums_c = _split(COMMIT.sub("at commit X", committed))
    if texts_m != texts_c or len(nums_m) != len(nums_c):
        return f"the text differs:\n    made:      {made}\n    committed: {committed}"
    stated = list(errors) if errors is not None else [None] * len(nums_c)
    for i in range(len(nums_c) - 1):   # v ± e: both to a fraction of e
        if stated[i] is None and PLUS_MINUS.fullmatch(texts_c[i + 1]):
            stated[i] = stated[i + 1] = nums_c[i + 1].value
    far = [f"{c.text} -> {m.text}" for m, c, e in zip(nums_m, nums_c, stated) if not _close(m, c, e)]
    return f"{', '.join(far)} in: {committed}" if far else None


def _csv_errors(header: list[str], row: list[str]) -> list[float | None]:
    """Per cell of a csv row, the error it is stated with: a `q mean` cell's is its `q sem`
    neighbour, a `q sem` cell's is itself."""
    column = {name: i for i, name in enumerate(header)}
    out: list[float | None] = []
    for i, name in enumerate(header):
        sem = column.get(name[:-len(" mean")] + " sem") if name.endswith(" mean") else \
            (i if name.endswith(" sem") else None)
        try:
            err = float(row[sem]) if sem is not None and sem < len(row) else math.nan
        except ValueError:
            err = math.nan
        out.append(err if math.isfinite(err) else None)
    return out


def report_differences(made: Path, committed: Path) -> list[str]:
    """The lines of a report made again that say something other than the committed report's
    (empty: the same), a csv's cells with their sem columns as the stated errors."""
    a, b = made.read_text().splitlines(), committed.read_text().splitlines()
    if len(a) != len(b):
        return [f"{made.name}: {len(a)} lines made, {len(b)} committed"]
    errors: list[list[float | None] | None] = [None] * len(b)
    if committed.suffix == ".csv":
        rows = list(csv.reader(io.StringIO(committed.read_text())))
        errors = [None] + [_csv_errors(rows[0], r) for r in rows[1:]]
        if len(rows) != len(b):   # a quoted newline: fall back to the numbers' own rules
            errors = [None] * len(b)
    out = []
    for k, (x, y, e) in enumerate(zip(a, b, errors), 1):
        if e is not None:   # a csv row: its numbers in the order of its cells
            e = _cell_errors_per_number(y, e)
        why = line_differences(x, y, e)
        if why:
            out.append(f"{made.name} line {k}: {why}")
    return out


def _cell_errors_per_number(line: str, cell_errors: list[float | None]) -> list[float | None] | None:
    """The stated error of each number of a csv line, from its cell's (a cell of several numbers,
    such as a quoted case name, states none); None where the cells do not account for the line's
    numbers."""
    out: list[float | None] = []
    for cell, err in zip(next(csv.reader([line])), cell_errors):
        n = len(NUMBER.findall(cell))
        out += [err if n == 1 else None] * n
    return out if len(out) == len(NUMBER.findall(line)) else None
