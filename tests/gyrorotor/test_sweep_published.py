"""Published stability regions and veering of the asymmetric system (Sec. 2.3, issue 7)."""

import numpy as np
import pytest

from gyrorotor import ASYMMETRIC
from gyrorotor.sweep import sweep


@pytest.fixture(scope="module")
def asym():
    # a coarse, non-uniform grid: the refinement, not the grid, sets the accuracy
    speeds = np.union1d(np.arange(0.0, 60.1, 2.0), [23.0, 25.0, 28.0])
    return sweep(ASYMMETRIC, speeds, n=25, branches=8)


def test_divergence_intervals(asym):
    # Sec. 2.3.1: critical speeds 1.86, 2.2538, 13.6598, 16.1033, 36.8036, 41.8150 bound the
    # divergence regions (printed to 4 decimals; the N = 25 model gives 2.2537, 13.6597, ...,
    # ERRATA.md), so the tolerance is 1e-3 as in the issue
    published = [(1.8600, 2.2538), (13.6598, 16.1033), (36.8036, 41.8150)]
    assert len(asym.divergence) == 3
    np.testing.assert_allclose(asym.divergence, published, atol=1e-3)
    # boundaries are exactly the critical speeds
    np.testing.assert_allclose(np.ravel(asym.divergence), asym.critical_speeds[:6], atol=1e-12)


def test_flutter_region_F7(asym):
    # Sec. 2.3.4 / Fig. 2.7: F7 from W = 55.6 to 56.7 (printed to 0.1, tolerance 0.05)
    f7 = [f for f in asym.flutter if 55 < f[0] < 57]
    assert len(f7) == 1
    np.testing.assert_allclose(f7[0], (55.6, 56.7), atol=0.05)


def test_flutter_regions_are_typical(asym):
    # Sec. 2.3.1: every flutter region of Fig. 2.2 is entered and left through a stable
    # region; no two branches diverge at once
    assert asym.unusual == ()
    for r in asym.regions:
        assert r.divergence <= 1 and r.flutter <= 1
        assert not (r.divergence and r.flutter)


def test_veering_V5_exchanges_shear_energy(asym):
    # Sec. 2.3.3, Fig. 2.6(e): near W = 25.6 the interacting branches have chi = 0.18 and
    # 0.53 at W = 23, exchange across the region, and have 0.17 and 0.54 at W = 28
    v5 = [v for v in asym.veering if abs(v.speed - 25.6) < 0.3]
    assert len(v5) == 1
    lo, hi = asym.branch(v5[0].lower), asym.branch(v5[0].upper)
    k23, k28 = np.searchsorted(asym.speeds, [23.0, 28.0])
    np.testing.assert_allclose(asym.chi[k23, [lo, hi]], [0.18, 0.53], atol=0.01)
    # labels follow the continuous loci, so the values are exchanged
    np.testing.assert_allclose(asym.chi[k28, [lo, hi]], [0.54, 0.17], atol=0.01)
    # orbit types exchange too (Fig. 2.6 b, d, f, h)
    assert asym.orbit[k23, lo] < -0.5 < 0.5 < asym.orbit[k23, hi]
    assert asym.orbit[k28, lo] > 0.5 > -0.5 > asym.orbit[k28, hi]
    assert 0 < v5[0].gap < 1.0


def test_labels_and_stationary_frequencies(asym):
    # ERRATA.md: asymmetric W = 0 frequencies 1.8485, 2.2315, 12.887, 14.744, 33.223, 36.4076
    assert asym.labels[:6] == ("1F", "1B", "2F", "2B", "3F", "3B")
    published = [1.8485, 2.2315, 12.887, 14.744, 33.223, 36.4076]
    np.testing.assert_allclose(asym.frequencies[0, :6], published, atol=6e-4)
    # forward branches fall, backward branches rise from W = 0
    w = asym.frequencies
    for j, lab in enumerate(asym.labels[:6]):
        assert (w[1, j] < w[0, j]) == lab.endswith("F")


def test_chi_stationary_second_pair(asym):
    # Sec. 2.3.2: chi = 0.194 (forward) and 0.254 (backward) for the second pair at W = 0
    np.testing.assert_allclose(asym.chi[0, [2, 3]], [0.194, 0.254], atol=5e-4)
