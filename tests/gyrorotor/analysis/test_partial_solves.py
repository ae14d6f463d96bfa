"""Partial solves (a few eigenvalues near a shift) and the refinements built on them (issue 14)."""

import pickle

import numpy as np
import pytest

from gyrorotor import ASYMMETRIC, SYMMETRIC
from gyrorotor.analysis import _local, _pairs, _sweepdetail, _tracking
from gyrorotor.analysis import regions as rg
from gyrorotor.analysis._spectrum import half, krein, link, solve
from gyrorotor.analysis.sweep import sweep
from gyrorotor.model.galerkin import galerkin


@pytest.fixture(scope="module")
def model():
    return galerkin(ASYMMETRIC, n=12)


def _by_frequency(v):
    return v[np.lexsort((v.real, v.imag))]


def _nearest(lam, shift, k):
    return lam[np.argsort(np.abs(lam - shift))[:k]]


@pytest.mark.parametrize("speed", [0.0, 5.0, 26.4, 41.0, 55.0])
@pytest.mark.parametrize("k", [1, 2])
def test_cluster_gives_the_eigenvalues_nearest_the_shift(model, speed, k):
    lam = model.eigenvalues(speed)
    w = np.sort(lam.imag[lam.imag > 0])
    shift = 1j * (float(w[4]) if k == 1 else 0.5 * float(w[4] + w[5])) + 0.01
    c = _local.cluster(model, speed, shift, k)
    assert c is not None
    ref = _by_frequency(_nearest(lam, shift, k))
    scale = 1.0 + np.abs(ref)
    assert np.max(np.abs(_by_frequency(c.values) - ref) / scale) < 1e-10
    # a warm start from the basis converges in fewer steps to the same values
    warm = _local.cluster(model, speed, shift, k, start=c.basis)
    assert warm.steps <= c.steps
    assert np.max(np.abs(_by_frequency(warm.values) - ref) / scale) < 1e-10


def test_cluster_vectors_give_the_krein_signatures(model):
    spec = solve(model, 8.0)
    j = int(np.argsort(spec.eigenvalues.imag)[6])
    c = _local.cluster(model, 8.0, spec.eigenvalues[j] + 1e-3, 1)
    assert abs(c.values[0] - spec.eigenvalues[j]) < 1e-10 * abs(spec.eigenvalues[j])
    q = c.vectors / np.sqrt(np.real(c.vectors.conj().T @ model.M @ c.vectors)).diagonal()
    assert c.krein(model)[0] == krein(model, 8.0, c.values, q)[0] == spec.krein[j]


def test_discriminant_through_a_coalescence_matches_the_full_spectrum():
    # F3 of the asymmetric rotor starts at W = 26.384358 (n = 25), near omega = 11.03
    m = galerkin(ASYMMETRIC, n=25)
    for W in (26.0, 26.38, 26.3843, 26.384358, 26.38436, 26.5):
        lam = m.eigenvalues(W)
        rep = lam[half(lam)]
        rep = rep[rep.imag > 1e-9]
        r = rep[np.argsort(rep.imag)]
        i = int(np.argmin(np.abs(0.5 * (r[:-1].imag + r[1:].imag) - 11.0265)))
        full = float(((r[i] - r[i + 1]) ** 2).real)
        c = _local.cluster(m, W, 11.0265j, 2)
        assert abs(c.discriminant - full) < 1e-10
        assert (c.discriminant > 0) == (r[i].real > 1e-8 or r[i + 1].real > 1e-8)


@pytest.mark.parametrize(
    "seq_stable, w, seq_flutter, target, expected",
    [
        ((1, 1, -1, 1), np.array([1.0, 2.0, 2.2, 3.0]), (1, 1), 2.1, (2.1, -0.04)),
        ((1, 1, -1, 1), np.array([1.0, 2.0, 2.2, 3.0]), (1, 1, 1), 2.1, None),  # mismatch
        ((1, 1, 1), np.array([1.0, 2.0, 2.2]), (1,), 2.1, None),  # equal signatures
        ((1,), np.array([1.0, 4.0, 4.5]), (1,), 4.25, (4.25, -0.25)),  # above the cut
        ((1, -1), np.array([1.0]), (), 1.0, None),
    ],
)
def test_coalescing_pair(seq_stable, w, seq_flutter, target, expected):
    got = _pairs.coalescing_pair(seq_stable, w, seq_flutter, target)
    if expected is None:
        assert got is None
    else:
        assert got == pytest.approx(expected)


def test_counted_results_pickle_with_their_partial_count():
    r = rg._Counted(([], 3, False, 1), 7)
    back = pickle.loads(pickle.dumps(r))
    assert tuple(back) == ([], 3, False, 1) and back.partial == 7
    found, solves = rg._Counted(([], 5), 2)
    assert solves == 5


@pytest.fixture(scope="module")
def both_paths():
    """A sweep with partial solves and the same sweep with every partial solve refused."""
    grid = np.arange(0.0, 60.0 + 1e-9, 0.5)
    m = galerkin(ASYMMETRIC, n=12)
    fast = sweep(m, grid, tol=None)
    with pytest.MonkeyPatch.context() as mp:
        for module in (_pairs, _sweepdetail):  # the tracking solves through _pairs
            mp.setattr(module, "cluster", lambda *args, **kwargs: None)
        slow = sweep(m, grid, tol=None)
    return fast, slow


def test_partial_solves_give_the_intervals_of_full_solves(both_paths):
    fast, slow = both_paths
    assert fast.partial_solves > 0 and slow.partial_solves > 0  # refused ones count too
    assert fast.solves < slow.solves
    for a, b in ((fast.flutter, slow.flutter), (fast.divergence, slow.divergence)):
        assert len(a) == len(b) and np.allclose(a, b, atol=1e-6, rtol=0)


def test_partial_solves_give_the_veerings_and_labels_of_full_solves(both_paths):
    fast, slow = both_paths
    assert fast.labels == slow.labels
    assert [(v.lower, v.upper) for v in fast.veering] == [(v.lower, v.upper) for v in slow.veering]
    assert np.allclose([v.speed for v in fast.veering], [v.speed for v in slow.veering], atol=1e-5)
    assert np.allclose([v.gap for v in fast.veering], [v.gap for v in slow.veering], rtol=1e-9)
    assert np.array_equal(fast.krein, slow.krein)


def test_closest_gap_tells_a_veering_from_a_crossing():
    # asymmetric: branches 2B/3F veer near W = 17.456 with gap 0.0407 (n = 25 sweep)
    m = galerkin(ASYMMETRIC, n=25)
    a, b = solve(m, 17.0), solve(m, 17.5)
    wa = np.sort(a.eigenvalues.imag)
    wb = np.sort(b.eigenvalues.imag)
    pair_a = wa[(wa > 18.8) & (wa < 19.9)]
    pair_b = wb[(wb > 19.2) & (wb < 19.5)]
    counter = [0, 0]
    g2 = _tracking._closest_gap2(m, a, b, pair_a, pair_b[::-1], counter)
    assert np.sqrt(g2) == pytest.approx(0.0407, abs=2e-4) and counter[1] <= _tracking._GAP_STEPS
    # symmetric: the two planes are decoupled, so equal-signature branches truly cross
    s = galerkin(SYMMETRIC, n=8)
    a, b = solve(s, 13.0), solve(s, 14.0)
    rows = np.argsort(np.abs(a.eigenvalues))[:12]
    cols, _ = link(s, a, b, rows)
    swaps = _tracking._swaps(a, b, rows, cols)
    assert len(swaps) >= 1
    i, j = swaps[0]
    wa, wb = a.eigenvalues[rows[[i, j]]].imag, b.eigenvalues[cols[[i, j]]].imag
    g2 = _tracking._closest_gap2(s, a, b, wa, wb, [0, 0])
    assert g2 < _tracking.CROSSING_GAP2 * (1 + wa.mean() ** 2)
    assert np.array_equal(_tracking._unswap(s, a, b, rows, cols, [0, 0]), cols)
