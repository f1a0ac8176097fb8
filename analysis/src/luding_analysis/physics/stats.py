"""Small statistics helpers: the mean over seeds with its standard error, the rule for a number its
data do not determine, autocorrelation, block bootstrap, information criteria."""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np


def seed_mean(values, axis: int | None = None, omit_nan: bool = False):
    """The mean over seeds (or any independent repetitions) and its standard error s/sqrt(n), s the
    sample standard deviation (ddof = 1): the one statistic every study's "mean ± standard error
    over the seeds" prints.

    One value: error nan; none: both nan.  axis None: the values flattened, two floats; an axis:
    the statistic along it, two arrays.  omit_nan: non-finite values are left out (each column
    counting its own finite values, the map's and the ensembles' way); otherwise a NaN makes the
    mean and the error NaN.
    """
    v = np.asarray(values, dtype=float)
    if axis is None:
        v = v.ravel()
        if omit_nan:
            v = v[np.isfinite(v)]
        n = len(v)
        if n == 0:
            return math.nan, math.nan
        return float(v.mean()), float(v.std(ddof=1) / math.sqrt(n)) if n > 1 else math.nan
    v = np.moveaxis(v, axis, 0)
    n = len(v)
    if n == 0:
        return np.full(v.shape[1:], np.nan), np.full(v.shape[1:], np.nan)
    if omit_nan:
        pairs = np.array([seed_mean(c, omit_nan=True) for c in v.reshape(n, -1).T]).reshape(-1, 2)
        return pairs[:, 0].reshape(v.shape[1:]), pairs[:, 1].reshape(v.shape[1:])
    mean = v.mean(axis=0)
    return mean, (v.std(axis=0, ddof=1) / np.sqrt(n) if n > 1 else np.full_like(mean, np.nan))


#: A number is determined by its data only where its error is at most this fraction of its value
#: (a fit's parameter, a mean over seeds): the one rule behind every table's and report's "n.d."
MAX_RELATIVE_ERROR = 0.5


def determined(value: float, error: float, max_rel_err: float = MAX_RELATIVE_ERROR) -> bool:
    """Whether `value ± error` says something: both finite and the error at most max_rel_err of
    the value."""
    return math.isfinite(value) and math.isfinite(error) and abs(error) <= max_rel_err * abs(value)


def loose_values(names: Sequence[str], values: Sequence[float], errors: Sequence[float],
                 max_rel_err: float = MAX_RELATIVE_ERROR, digits: bool = True) -> list[str]:
    """'name value (error e)' for every value that `determined` rejects: the reason a report gives;
    the names alone without `digits` (a committed table: the digits of an undetermined value are
    round-off, which differs between CPUs)."""
    return [f"{n} {v:.4g} (error {e:.2g})" if digits else n for n, v, e in zip(names, values, errors)
            if not determined(float(v), float(e), max_rel_err)]


def integrated_autocorr_time(x: np.ndarray) -> float:
    """tau_int = 1/2 + sum of the autocorrelation up to its first non-positive value (1/2 for white noise)."""
    x = np.asarray(x, dtype=float) - np.mean(x)
    n = len(x)
    var = float(np.dot(x, x)) / n if n else 0.0
    if n < 4 or var == 0.0:
        return 0.5
    f = np.fft.rfft(x, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n] / (var * n)
    tau = 0.5
    for lag in range(1, n // 2):
        if acf[lag] <= 0:
            break
        tau += float(acf[lag])
    return tau


def ar1_autocorr_time(x: np.ndarray) -> float:
    """tau_int of an AR(1) process with the lag-1 autocorrelation of `x`: (1 + rho) / (2 (1 - rho)).

    Less noisy than summing the empirical autocorrelation, which fit residuals cut short.
    """
    x = np.asarray(x, dtype=float) - np.mean(x)
    den = float(np.dot(x, x))
    if len(x) < 4 or den == 0.0:
        return 0.5
    rho = min(max(float(np.dot(x[1:], x[:-1])) / den, 0.0), 0.999)
    return (1 + rho) / (2 * (1 - rho))


def block_length(residuals: np.ndarray) -> int:
    """Block length for a moving-block bootstrap: at least n^(1/3) and 4 tau_int (AR(1) estimate), at most n/4.

    Long blocks keep the slow part of the noise, which drives parameter errors.
    """
    n = len(residuals)
    tau = max(integrated_autocorr_time(residuals), ar1_autocorr_time(residuals))
    length = max(math.ceil(n ** (1 / 3)), math.ceil(4 * tau))
    return int(max(1, min(length, n // 4 if n >= 8 else 1)))


def block_resample(residuals: np.ndarray, block: int, rng: np.random.Generator) -> np.ndarray:
    """One moving-block resample of `residuals` (same length, blocks keep serial correlation)."""
    n = len(residuals)
    nblocks = -(-n // block)
    starts = rng.integers(0, n - block + 1, size=nblocks)
    idx = (starts[:, None] + np.arange(block)[None, :]).ravel()[:n]
    return residuals[idx]


def information_criteria(ssr: float, n: int, k: int) -> dict[str, float]:
    """Gaussian-likelihood AIC, AICc and BIC of a least-squares fit with k parameters (sigma counted)."""
    if n <= 0 or ssr <= 0:
        return {"aic": math.nan, "aicc": math.nan, "bic": math.nan}
    k_eff = k + 1  # the noise variance is estimated too
    loglik_term = n * math.log(ssr / n)
    aic = loglik_term + 2 * k_eff
    aicc = aic + (2 * k_eff * (k_eff + 1) / (n - k_eff - 1) if n - k_eff - 1 > 0 else math.inf)
    bic = loglik_term + k_eff * math.log(n)
    return {"aic": aic, "aicc": aicc, "bic": bic}
