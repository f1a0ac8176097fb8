"""Bauer fits on synthetic data with known parameters."""

from __future__ import annotations

import numpy as np
import pytest

from luding_analysis.physics import bauer as B
from luding_analysis.errors import FitWindowError
from luding_analysis.physics.paper import PAPER_BAUER

LOW = tuple(v[0] for v in PAPER_BAUER.values())    # (0.605, 1620, 0.766)
HIGH = tuple(v[1] for v in PAPER_BAUER.values())   # (0.505, 4750, 0.823)
SIGMA = 1e-3


def law(p: np.ndarray, e0: float, hs: float, ns: float) -> np.ndarray:
    """Bauer's law written out here, independently of the module under test: the tests' truth."""
    return e0 * np.exp(-(np.asarray(p, dtype=float) / hs) ** ns)


def crossing() -> float:
    """Pressure where the paper's two branches meet (about 320): the planted crossover."""
    from scipy.optimize import brentq
    return brentq(lambda p: law(p, *LOW) - law(p, *HIGH), 250, 450)


def synthetic(seed: int = 1, n: int = 600, sigma: float = SIGMA, rho: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Two-branch Bauer curve on log-spaced pressures with Gaussian (optionally AR(1)) noise."""
    rng = np.random.default_rng(seed)
    p = np.geomspace(10, 3000, n)
    px = crossing()
    e = np.where(p <= px, law(p, *LOW), law(p, *HIGH))
    noise = rng.normal(0, sigma, n)
    if rho:
        for i in range(1, n):
            noise[i] = rho * noise[i - 1] + np.sqrt(1 - rho ** 2) * noise[i]
    return p, e + noise


def test_single_window_recovers_parameters() -> None:
    p, e = synthetic()
    fit = B.fit(p, e, (20, 200))
    assert fit.n == int(((p >= 20) & (p <= 200)).sum())
    for value, err, true in zip(fit.params, fit.stderr_naive, LOW):
        assert abs(value - true) < 3 * err
    # errors are tight enough to mean something
    assert fit.stderr_naive[0] < 2e-3 and fit.stderr_naive[2] < 0.02
    assert fit.rms == pytest.approx(SIGMA, rel=0.1)
    # e0 and n_s strongly anti-correlated, as in the peer code's fits
    assert fit.corr[0, 2] < -0.9


def test_two_windows_recover_both_branches_with_bootstrap() -> None:
    p, e = synthetic(seed=2)
    two = B.fit_two_windows(p, e, n_boot=100)
    for fit, true in ((two.low, LOW), (two.high, HIGH)):
        assert fit.stderr_boot is not None and len(fit.boot_params) >= 95
        for value, err, t in zip(fit.params, fit.stderr, true):
            assert abs(value - t) < 3 * err, (fit.window, value, t, err)
        # e at fixed pressures (extrapolated outside the window): the planted law within the
        # bootstrap's error of e
        truth = law(np.array(fit.pressures), *true)
        assert np.all(np.abs(fit.e_fixed - truth) < 3 * fit.e_fixed_err)
    exact = np.where(np.array(two.pressures) <= two.crossover, law(np.array(two.pressures), *LOW),
                     law(np.array(two.pressures), *HIGH))
    assert np.all(np.abs(two.e_fixed - exact) < 3 * two.e_fixed_err)
    assert np.all(two.e_fixed_err < 2e-3)


def test_block_bootstrap_widens_errors_for_correlated_noise() -> None:
    """AR(1) noise (tau_int = 4.5): naive errors are ~3x too small, block-bootstrap ones cover the truth."""
    z_boot, z_naive = [], []
    for seed in range(20, 26):
        p, e = synthetic(seed=seed, n=1500, rho=0.8)
        fit = B.bootstrap(B.fit(p, e, (20, 200)), p, e, n_boot=60)
        assert fit.tau_int > 3 and fit.n_eff < 100
        assert np.all(fit.stderr_boot > 2 * fit.stderr_naive)
        z_boot.append((fit.params - np.array(LOW)) / fit.stderr_boot)
        z_naive.append((fit.params - np.array(LOW)) / fit.stderr_naive)
    z_boot, z_naive = np.array(z_boot), np.array(z_naive)
    rms_boot, rms_naive = np.sqrt(np.mean(z_boot ** 2)), np.sqrt(np.mean(z_naive ** 2))
    # the block bootstrap still runs ~20 % small at n_eff ~ 70 (README): not exact, but not 3x off
    assert np.all(np.abs(z_boot) < 3.5)
    assert rms_boot < 1.8 and rms_naive > 2 * rms_boot


def test_crossover_search_finds_planted_crossover() -> None:
    p, e = synthetic(seed=4)
    two = B.search_crossover(p, e, (20, 2000), n_boot=40)
    px = crossing()
    lo, hi = two.crossover_err
    assert lo < px < hi
    assert abs(two.crossover / px - 1) < 0.05
    assert hi / lo < 1.15
    for fit, true in ((two.low, LOW), (two.high, HIGH)):
        for value, err, t in zip(fit.params, fit.stderr, true):
            assert abs(value - t) < 3 * err


def test_crossover_search_finds_a_jump() -> None:
    """A discontinuous crossover (jump in e at p = 700) is located to the nearest data points."""
    rng = np.random.default_rng(5)
    p = np.geomspace(20, 2000, 400)
    e = np.where(p <= 700, law(p, *LOW), law(p, *HIGH) - 0.02) + rng.normal(0, SIGMA, p.size)
    two = B.search_crossover(p, e, (20, 2000))
    assert abs(np.log(two.crossover / 700)) < 0.02
    lo, hi = two.crossover_interval
    step = (2000 / 20) ** (1 / 399)  # spacing of the data: the split is known to one interval
    assert lo / step <= 700 <= hi * step


def test_information_criteria_pick_the_true_model() -> None:
    p, e = synthetic(seed=6)
    two = B.search_crossover(p, e, (20, 2000))
    cmp_ = B.compare_models(p, e, two)
    assert cmp_.best("aic") == cmp_.best("bic") == "two-branch Bauer"
    assert cmp_.rows["single Bauer"]["delta_bic"] > 100
    # one pure Bauer branch: the single law wins over two branches by BIC, and over the power law
    rng = np.random.default_rng(7)
    e1 = law(p, *LOW) + rng.normal(0, SIGMA, p.size)
    cmp1 = B.compare_models(p, e1, B.fit_two_windows(p, e1))
    assert cmp1.best("bic") == "single Bauer"
    assert cmp1.rows["power law"]["delta_bic"] > 100
    # a pure power law: the power law wins
    e2 = B.power_law(p, 0.5, 0.08) + rng.normal(0, SIGMA, p.size)
    with pytest.raises(B.FitError):  # no finite Bauer optimum for a pure power law
        B.fit_two_windows(p, e2)
    cmp2 = B.compare_models(p, e2, None, window=(20, 2000))
    assert not cmp2.rows["two-branch Bauer"]["converged"]
    assert cmp2.best("bic") == "power law"
    pw = cmp2.power
    assert abs(pw.params[1] - 0.08) < 3 * pw.stderr[1]


def test_too_few_points() -> None:
    p, e = synthetic(n=40)
    with pytest.raises(FitWindowError, match=r"window p in \[20, 30\] has \d point\(s\).*need at least 8"):
        B.fit(p, e, (20, 30))
    with pytest.raises(FitWindowError, match="empty"):
        B.fit(p, e, (200, 20))


def test_ensemble_over_seeds() -> None:
    fits = [B.fit(*synthetic(seed=s, n=300), (20, 200)) for s in range(10, 16)]
    ens = B.ensemble(fits)
    assert ens["e0"]["n_runs"] == 6
    assert abs(ens["e0"]["mean"] - LOW[0]) < 3 * ens["e0"]["sem"]
    assert ens["e(100)"]["std"] < ens["e0"]["std"]


# ---- fits a run does not determine (make run's report shows them as such, never as numbers)


def test_a_full_window_is_determined() -> None:
    p, e = synthetic()
    two = B.fit_two_windows(p, e, n_boot=50)
    assert two.low.undetermined() is None and two.high.undetermined() is None
    assert two.low.as_dict()["determined"] is True


def test_a_window_the_quasi_static_data_barely_reach_is_not_determined() -> None:
    # quasi-static points only above p = 150: [20, 200] holds a short, nearly straight piece
    rng = np.random.default_rng(3)
    p = np.geomspace(150, 2000, 400)
    e = np.where(p <= 321.4, law(p, *LOW), law(p, *HIGH)) + rng.normal(0, 3e-3, len(p))
    two = B.fit_two_windows(p, e, n_boot=100)
    why = two.low.undetermined()
    assert why is not None and why.startswith("quasi-static only above p = 150: [20, 200] holds")
    assert "errors above 0.5 of the value" in why
    assert two.low.as_dict()["determined"] is False and two.low.as_dict()["undetermined_reason"] == why
    # too few points is reason enough by itself
    few = B.fit(p[:12], e[:12], (20, 200))
    assert "holds 12 points (need 20)" in few.undetermined()


def test_the_joined_low_branch_meets_the_high_one_and_recovers_a_law_through_that_point() -> None:
    p = np.geomspace(20, 200, 300)
    p_x = 316.2
    e = law(p, *LOW)
    j = B.fit_joined(p, e, (20, 200), p_x, float(law(np.array([p_x]), *LOW)[0]))
    assert j.predict([p_x])[0] == pytest.approx(law(np.array([p_x]), *LOW)[0], rel=1e-12)
    assert j.params == pytest.approx(LOW, rel=1e-6)   # two free parameters, e0 follows
    B.bootstrap(j, p, e + np.random.default_rng(1).normal(0, 1e-3, len(p)), 50)
    assert j.undetermined() is None and len(j.boot_params) >= 45


def test_the_paper_curve_switches_where_its_branches_meet() -> None:
    x = B.paper_crossing()
    assert x == pytest.approx(crossing(), rel=1e-9) and 321 < x < 322
    assert law(np.array([x]), *LOW)[0] == pytest.approx(law(np.array([x]), *HIGH)[0], rel=1e-9)
    assert B.paper_curve([200.0, 500.0]) == pytest.approx([law(np.array([200.0]), *LOW)[0],
                                                           law(np.array([500.0]), *HIGH)[0]], rel=1e-12)


def test_a_joined_branch_that_runs_away_is_a_fit_error_not_an_overflow(monkeypatch) -> None:
    """When the optimiser drives hs of a branch pinned at (p_x, e_x) to zero, e0 = e_x exp((p_x/hs)^ns)
    is beyond any float: the fit (and each bootstrap resample) fails as a FitError, which the run's
    fit reports as a problem, instead of an OverflowError that stopped a whole study's reduction."""
    p = np.geomspace(20, 200, 40)
    e = 0.6 - 0.05 * np.log(p / 20)
    monkeypatch.setattr(B, "_curve_fit", lambda *args, **kw: (np.array([np.log(1e-3), 0.5]), np.eye(2)))
    with pytest.raises(B.FitError, match="ran away"):
        B.fit_joined(p, e, (20, 200), 500.0, 0.4)


def test_a_free_branch_whose_hs_runs_away_is_a_fit_error(monkeypatch) -> None:
    """The crossover search fits many splits; one whose optimiser sends ln hs past 700 must fail that
    split as a FitError (it overflowed math.exp and stopped the reduction)."""
    p = np.geomspace(20, 200, 40)
    e = 0.6 - 0.05 * np.log(p / 20)
    monkeypatch.setattr(B, "_curve_fit", lambda *args, **kw: (np.array([0.6, 800.0, 0.3]), np.eye(3)))
    with pytest.raises(B.FitError, match="hs = exp"):
        B._bauer_raw(p, e)
