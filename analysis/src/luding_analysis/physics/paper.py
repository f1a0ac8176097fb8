"""Numbers of the paper (Luding, isotropic compression) that results are compared with."""

from __future__ import annotations

#: Fit windows of the paper's two Bauer branches, in paper pressure units.
PAPER_WINDOWS: tuple[tuple[float, float], tuple[float, float]] = ((20.0, 200.0), (500.0, 2000.0))

#: Two-branch Bauer parameters of the paper (g_r = 0.02, mu = 0.01, mu_r = 0.1), low then high branch.
PAPER_BAUER: dict[str, tuple[float, float]] = {
    "e0": (0.605, 0.505),
    "hs": (1620.0, 4750.0),
    "ns": (0.766, 0.823),
}

#: Pressures at which e is always reported beside fitted parameters.
FIXED_PRESSURES: tuple[float, ...] = (20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 1500.0)

#: Quasi-static criterion of the paper's Fig. 2: keep states with E_k/E_p below this.
EKEP_MAX: float = 0.1
