"""The Janssen fit (luding_analysis.studies.janssen) on a silo whose stresses follow Janssen's law
exactly and whose side wall carries what the law says: lambda comes back, and the lambda the wall's
loads predict is the same; a wrong wall load breaks the agreement."""

from __future__ import annotations


import numpy as np
import pytest

from luding_analysis.errors import AnalysisError
from luding_analysis.studies.janssen import Profile, WallLoads, fit, janssen_law

R, FLOOR, H, RHO_B, K, MU = 12.0, 6.0, 21.75, 0.6, 0.4, 0.5   # the surface on a layer (0.5 apart from 6.25)
KAPPA = 2 * MU * K / R     # 1/30: 1 / Janssen's lambda of this wall


def janssen_silo(fill_height: float = H, mu: float = MU, kappa: float = KAPPA) -> Profile:
    heights = FLOOR + 0.25 + 0.5 * np.arange(int((fill_height + 6) / 0.5))
    surface = FLOOR + fill_height
    depth = surface - heights
    filled = depth >= 0
    density = np.where(filled, RHO_B, 0.0)
    szz = np.where(filled, janssen_law(depth, kappa, 0.0, RHO_B), 0.0)
    normal = 2 * np.pi * R * K * szz.sum() * 0.5          # sigma_rr at the wall = K sigma_zz
    weight = np.pi * R**2 * RHO_B * (fill_height + 0.5)
    side_z = -mu * normal
    return Profile(list(heights), list(density), list(szz), list(K * szz), R, FLOOR,
                   WallLoads(side_z, normal, -(weight + side_z), weight), 1)


def test_the_fit_gives_janssens_lambda_and_the_walls_agree():
    j = fit(janssen_silo())
    assert j.fill_height == pytest.approx(H)
    assert j.bulk_density == pytest.approx(RHO_B)
    assert j.kappa == pytest.approx(KAPPA, rel=1e-6)
    assert j.K_section == pytest.approx(K) and j.K_wall == pytest.approx(K)
    assert j.mu_w == pytest.approx(MU)
    assert j.kappa_predicted == pytest.approx(KAPPA, rel=1e-12)
    assert j.weight_balance == pytest.approx(1.0)
    assert j.deep_over_hydrostatic < 0.8                   # far below hydrostatic at 19 d of 30


@pytest.mark.filterwarnings("ignore:Covariance of the parameters")     # exact data: no residuals
def test_a_wall_carrying_less_predicts_a_longer_lambda_and_a_hydrostatic_silo_none():
    j = fit(janssen_silo(mu=MU / 2))
    assert j.kappa == pytest.approx(KAPPA, rel=1e-6)
    assert j.kappa_predicted == pytest.approx(KAPPA / 2, rel=1e-12)
    still = fit(janssen_silo(mu=0.0, kappa=0.0))
    assert abs(still.kappa) < 1e-9 and still.kappa_predicted == 0.0 and still.deep_over_hydrostatic == pytest.approx(1.0)


def test_a_round_trip_through_json_and_a_too_shallow_fill():
    p = janssen_silo()
    assert Profile.from_dict(p.as_dict()) == p
    with pytest.raises(AnalysisError, match="too shallow"):
        fit(janssen_silo(fill_height=5.25))
