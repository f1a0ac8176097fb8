"""The drum's surface angle (luding_analysis.studies.drum) on a planted bed: a tilted slab of points."""

from __future__ import annotations

import numpy as np
import pytest

from luding_analysis.studies.drum import steady_mean, surface_angle
from luding_analysis.errors import AnalysisError


@pytest.mark.parametrize("angle", [-35.0, 0.0, 12.0, 30.0])
def test_surface_angle_of_a_tilted_bed(angle: float) -> None:
    rng = np.random.default_rng(3)
    x = rng.uniform(5, 25, 20000)
    surface = 10 + np.tan(np.radians(angle)) * (x - 15)
    y = surface - rng.uniform(0, 4, x.size)            # a bed 4 deep under its surface
    flyers = rng.choice(x.size, 40, replace=False)     # grains thrown off the bed do not move it
    y[flyers] += 5
    measured, bins = surface_angle(x, y, centre=15, half_width=6)
    assert bins == 12
    # the 95th percentile sits 0.2 below the surface everywhere: the slope is the surface's
    assert measured == pytest.approx(angle, abs=0.3)


def test_too_few_particles_and_steady_mean() -> None:
    with pytest.raises(AnalysisError, match="fewer than 3 bins"):
        surface_angle(np.array([15.0]), np.array([1.0]), centre=15, half_width=6)
    mean, err = steady_mean(np.array([0.0, 0.0, 30.0, 32.0, 28.0, 30.0]))
    assert mean == pytest.approx(30.0) and err == pytest.approx(np.std([30, 32, 28], ddof=1) / np.sqrt(3))
