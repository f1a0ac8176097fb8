"""g(r) against closed forms; contacts, coordination and rattlers on constructed packings."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from luding_analysis.io.dumps import list_frames, load_frames
from luding_analysis.physics.structure import coordination, pair_correlation

from conftest import write_dump

# r_3(m): number of integer vectors with |v|^2 = m (OEIS A005875), the shell sizes of the sc lattice
R3 = {1: 6, 2: 12, 3: 8, 4: 6, 5: 24, 6: 24, 7: 0, 8: 12, 9: 30, 10: 24, 11: 24, 12: 8, 13: 24, 14: 48,
      15: 0, 16: 6, 17: 48, 18: 36, 19: 24, 20: 24, 21: 48, 22: 24, 23: 0, 24: 24, 25: 30}


def sc_lattice(n: int, a: float) -> np.ndarray:
    g = np.arange(n) * a
    return np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T


def test_simple_cubic_matches_shell_counts() -> None:
    n, a = 12, 0.002
    pos = sc_lattice(n, a) + 0.3 * a  # any offset: periodic
    box = np.full(3, n * a)
    pc = pair_correlation(pos, box, unit=a, r_max=4.99, n_bins=102)
    N = n ** 3
    shells = np.sqrt(np.array([m for m, z in R3.items() if z and np.sqrt(m) < 4.99]))
    # the test means something only if no shell sits on a bin edge (float32 distances)
    assert np.min(np.abs(shells[:, None] - pc.edges[None, :])) > 3e-3
    expected = np.zeros_like(pc.g)
    for m, z in R3.items():
        if np.sqrt(m) >= 4.99:
            continue
        i = np.searchsorted(pc.edges, np.sqrt(m)) - 1
        shell = 4 / 3 * np.pi * (pc.edges[i + 1] ** 3 - pc.edges[i] ** 3) * a ** 3
        expected[i] += z * box.prod() / ((N - 1) * shell)
    np.testing.assert_allclose(pc.g, expected, rtol=1e-9, atol=0)
    # running coordination number up to just past r = 1, sqrt 2, sqrt 3: 6, 18, 26
    rho = (N - 1) / box.prod() * a ** 3  # g is normalised by the N - 1 other particles
    for r, z in ((1.1, 6), (1.5, 18), (1.8, 26)):
        assert pc.coordination_integral(r, rho) == pytest.approx(z, rel=1e-9)


def test_ideal_gas_is_one() -> None:
    rng = np.random.default_rng(11)
    L, N = 1.0, 4000
    pos = rng.uniform(0, L, (N, 3))
    pc = pair_correlation(pos, np.full(3, L), unit=0.05, r_max=9.0, n_bins=30)
    # Poisson error of each bin: g = 1 +- 1/sqrt(expected count)
    expected = pc.counts / pc.g
    z = (pc.g - 1) * np.sqrt(expected)
    assert np.all(np.abs(z) < 4)
    assert abs(np.sum(pc.counts) / np.sum(expected) - 1) < 3 / np.sqrt(np.sum(expected))


def test_rmax_beyond_half_box() -> None:
    with pytest.raises(ValueError, match="half the box"):
        pair_correlation(np.zeros((2, 3)), np.full(3, 1.0), unit=0.1, r_max=6.0)


def test_coordination_and_rattlers() -> None:
    n, a = 8, 1.0
    pos = sc_lattice(n, a)
    box = np.full(3, n * a)
    # radii a/2 (1 + 1e-9): every lattice neighbour overlaps by 1e-9 a, across the periodic faces too
    radii = np.full(len(pos), 0.5 * a * (1 + 1e-9))
    c = coordination(pos, radii, box)
    assert c.n_contacts == 3 * n ** 3 and c.mean == 6.0 and c.rattler_fraction == 0.0
    # shrink every other particle of the first row so that particles 1, 3 lose contacts
    radii2 = radii.copy()
    small = [0, 2 * n * n, 4 * n * n]        # three isolated particles along x: no contacts
    radii2[small] = 0.3 * a
    c2 = coordination(pos, radii2, box)
    z, frac = c2.distribution()
    assert c2.per_particle[small].tolist() == [0, 0, 0]
    assert c2.n_contacts == 3 * n ** 3 - 18
    assert c2.rattler_fraction == pytest.approx(3 / n ** 3)
    # (1,0,0) and (3,0,0) touch two of the small ones: 4 contacts; 14 others lose one
    assert frac[0] == pytest.approx(3 / n ** 3) and frac[4] == pytest.approx(2 / n ** 3)
    assert frac[5] == pytest.approx(14 / n ** 3)
    assert c2.mean_without_rattlers == pytest.approx((6 * n ** 3 - 36) / (n ** 3 - 3))


def test_dump_roundtrip_through_mdanalysis(tmp_path: Path) -> None:
    n, a = 5, 0.004
    L = n * a
    pos = sc_lattice(n, a) + 0.1 * a
    rad = np.linspace(0.4, 0.5, n ** 3) * a
    write_dump(tmp_path / "dump.all.lammpstrj", [(100, pos, rad), (300, pos * 0.999, rad)], L)
    assert [s for s, _ in list_frames([tmp_path / "dump.all.lammpstrj"])] == [100, 300]
    frames = load_frames([tmp_path / "dump.all.lammpstrj"], steps=[300])
    assert len(frames) == 1 and frames[0].step == 300
    f = frames[0]
    assert f.positions.dtype == np.float64
    np.testing.assert_allclose(f.positions, pos * 0.999, rtol=0, atol=1e-15)  # sorted by id, not float32
    np.testing.assert_allclose(f.radii, rad, rtol=1e-15)
    np.testing.assert_allclose(f.box, [L, L, L])
    assert f.mean_diameter == pytest.approx(2 * rad.mean())


def test_gr_up_to_exactly_half_the_box() -> None:
    """The CLI asks for r_max = half the box when the box is small: that must work."""
    rng = np.random.default_rng(3)
    box = np.array([0.0127, 0.0127, 0.0127])  # float32(0.0127) < 0.0127
    positions = rng.uniform(0, 0.0127, size=(216, 3))
    pc = pair_correlation(positions, box, 2.5e-3, r_max=0.5 * 0.0127 / 2.5e-3)
    assert np.isfinite(pc.g).all()


# ------------------------------------------------------------- bond-orientational order

def _fcc(cells: int, spacing: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    base = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    grid = np.array([[i, j, k] for i in range(cells) for j in range(cells) for k in range(cells)])
    pos = ((grid[:, None, :] + base[None, :, :]).reshape(-1, 3)) * spacing
    return pos, np.full(3, cells * spacing)


def test_bond_order_of_fcc_and_of_an_ideal_gas():
    """q6 over 12 neighbours: 0.5745 on a perfect fcc crystal (every particle crystal-like), about
    0.29 on random points (none); invariant under a periodic shift of the whole packing."""
    from luding_analysis.physics.structure import bond_order
    pos, box = _fcc(5)
    order = bond_order(pos, box)
    assert order.mean_q6 == pytest.approx(0.5745, abs=5e-4)
    assert np.allclose(order.q6, order.q6[0]) and order.crystal_fraction == 1.0
    shifted = bond_order(pos + np.array([0.37, -1.2, 2.9]), box)
    assert shifted.mean_q6 == pytest.approx(order.mean_q6, abs=1e-6)
    rng = np.random.default_rng(7)
    gas = bond_order(rng.uniform(0, 6, (800, 3)), np.full(3, 6.0))
    assert 0.26 < gas.mean_q6 < 0.31 and gas.crystal_fraction < 0.01


def test_bond_order_tells_a_noisy_crystal_from_a_melt():
    """fcc with a 4 % jitter of the spacing stays crystal-like; with 30 % it does not."""
    from luding_analysis.physics.structure import bond_order
    pos, box = _fcc(5)
    rng = np.random.default_rng(3)
    assert bond_order(pos + rng.normal(0, 0.04, pos.shape), box).crystal_fraction > 0.95
    assert bond_order(pos + rng.normal(0, 0.3, pos.shape), box).crystal_fraction < 0.2
