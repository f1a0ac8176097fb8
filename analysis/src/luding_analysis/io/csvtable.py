"""Numeric CSV files (a run's curves, the peers' curves, study tables): one writer, one reader."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from luding_analysis.errors import AnalysisError


def write_csv(rows: Sequence[dict[str, Any]], path: Path) -> Path:
    cols: dict[str, None] = {}
    for r in rows:
        cols.update(dict.fromkeys(r))
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(cols))
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if v is None else repr(float(v)) if isinstance(v, (float, np.floating)) else v)
                        for k, v in r.items()})
    return path


def read_csv(path: Path) -> dict[str, np.ndarray]:
    """Columns of a numeric CSV file written by write_csv (e_p_loading.csv, p_nu.csv, peers' curves)."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise AnalysisError(f"{path} is empty")
    data = np.array([[float(v) if v else math.nan for v in r] for r in rows[1:]], dtype=float).reshape(-1, len(rows[0]))
    return {name: data[:, j] for j, name in enumerate(rows[0])}
