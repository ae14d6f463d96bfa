"""Branch tracking across a speed grid (private engine of :func:`gyrorotor.analysis.sweep.sweep`).

Spectra at the grid speeds are computed first (in parallel when an executor
is given); neighbouring spectra are then linked by :func:`gyrorotor.analysis._spectrum.link`.
An ambiguous link, or one where two stable branches of equal Krein signature
swap order (they veer, so they cannot cross), is resolved by linking through
the midpoint speed,
recursively, to ``MAX_DEPTH`` halvings (fewer where a branch is unstable: at a
coalescence the two eigenvectors become parallel and no step is small enough).
Such a swap is first settled without halving: partial solves of the pair
find its smallest gap (:func:`_closest_gap2`); a positive one is a veering
(the branches keep their frequency order), a closing one a true crossing
(the assignment by eigenvectors stands).  The link is then confident if the
other rows are (the swapping rows take no part); if a partial solve cannot
decide, the step is halved as before.
A branch that leaves a flutter region continues with the Krein signature it
had before entering it, which makes the assignment through the coalescence
independent of the grid.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Executor

import numpy as np

from gyrorotor._blas import pin_worker_blas
from gyrorotor.analysis._pairs import PairSearch
from gyrorotor.analysis._spectrum import REAL_TOL, Spectrum, confident_except, link, solve
from gyrorotor.model.discretisation import Discretisation

__all__ = ["MAX_DEPTH", "grid_spectra", "track"]

MAX_DEPTH = 6
_UNSTABLE_DEPTH = 2


def _solve_chunk(model: Discretisation, speeds: Sequence[float]) -> list[Spectrum]:
    pin_worker_blas()
    return [solve(model, float(w)) for w in speeds]


def grid_spectra(
    model: Discretisation,
    speeds: np.ndarray,
    executor: Executor | None,
    tick: Callable[[int], None],
    chunk: int = 16,
) -> list[Spectrum]:
    """Spectra (with vectors) at every speed, in order."""
    chunks = [speeds[i : i + chunk] for i in range(0, speeds.size, chunk)]
    out: list[Spectrum] = []
    if executor is None:
        for c in chunks:
            out += _solve_chunk(model, c)
            tick(len(c))
        return out
    futures = [executor.submit(_solve_chunk, model, c) for c in chunks]
    for c, f in zip(chunks, futures, strict=True):
        out += f.result()
        tick(len(c))
    return out


def _swaps(a: Spectrum, b: Spectrum, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Pairs ``(i, j)``, ``i < j``, of stable equal-signature branches that swap order."""
    ka, kb = a.krein[rows], b.krein[cols]
    wa, wb = a.eigenvalues[rows].imag, b.eigenvalues[cols].imag
    ok = (ka != 0) & (ka == kb)
    same = ok[:, None] & ok[None, :] & (ka[:, None] == ka[None, :])
    swap = np.sign(wa[:, None] - wa[None, :]) * np.sign(wb[:, None] - wb[None, :]) < 0
    return np.argwhere(np.triu(same & swap, 1))


def _veers_across(a: Spectrum, b: Spectrum, rows: np.ndarray, cols: np.ndarray) -> bool:
    """True if two stable branches of equal Krein signature swap frequency order.

    Such branches generically cannot cross (they veer), so the assignment must
    follow the continuous loci: see :func:`_unswap`, else the step is refined.
    """
    return _swaps(a, b, rows, cols).size > 0


#: squared gap below which (times ``1 + omega^2``) two equal-signature branches cross
CROSSING_GAP2 = 1e-9
_GAP_STEPS = 8  # partial solves allowed for one smallest gap


def _closest_gap2(
    model: Discretisation, a: Spectrum, b: Spectrum, wa: np.ndarray, wb: np.ndarray,
    counter: list[int], signature: int = 0,
) -> float | None:
    """Smallest squared gap of a swapping pair between ``a`` and ``b``, by partial solves.

    ``wa`` and ``wb`` are the pair's frequencies at the two ends.  The squared
    gap is quadratic in the speed through both a veering (``s^2 (W - W0)^2 +
    g^2``) and a true crossing (``g = 0``), so successive parabolic
    interpolation from the two ends converges in a few partial solves.  None
    when the partial solves do not find a stable pair (of Krein signature
    ``signature`` when it is given), when the search leaves the interval, or
    when it has not converged in ``_GAP_STEPS`` solves.
    """
    x0, x1 = a.speed, b.speed
    search = PairSearch(model, (x0, x1), (0.5 * float(wa.sum()), 0.5 * float(wb.sum())),
                        lambda: counter.__setitem__(1, counter[1] + 1))
    xs = [x0, x1]
    fs = [float(np.ptp(wa)) ** 2, float(np.ptp(wb)) ** 2]
    x = 0.5 * (x0 + x1)
    for _ in range(_GAP_STEPS):
        c = search.solve(x)
        # a stable pair: both on the imaginary axis (the gap may close at a true crossing)
        if c is None or np.any(np.abs(c.values.real) > REAL_TOL * np.abs(c.values)):
            return None
        if signature and np.any(c.krein(model) != signature):
            return None  # another branch came nearer the shift than the pair
        xs.append(x)
        fs.append(float(c.values[0].imag - c.values[1].imag) ** 2)
        best = np.argsort(fs)[:3]
        px, pf = np.asarray(xs)[best], np.asarray(fs)[best]
        curve, slope, _ = np.polyfit(px - px[0], pf, 2)
        if curve <= 0:
            return None
        nxt = px[0] - 0.5 * slope / curve
        if not x0 < nxt < x1:
            return None
        if abs(nxt - x) <= 1e-6 * (x1 - x0):
            return float(min(fs))
        x = nxt
    return None


def _unswap(
    model: Discretisation, a: Spectrum, b: Spectrum, rows: np.ndarray, cols: np.ndarray,
    counter: list[int],
) -> np.ndarray | None:
    """``cols`` with every veering pair put back in frequency order, or None if undecided.

    A pair whose squared gap has a positive minimum (:func:`_closest_gap2`) veers:
    its branches keep their frequency order.  One whose gap closes (below
    ``CROSSING_GAP2``, as for the decoupled planes of a symmetric rotor) truly
    crosses and keeps the assignment by eigenvectors.
    """
    out = cols.copy()
    for i, j in _swaps(a, b, rows, cols):
        wa = a.eigenvalues[rows[[i, j]]].imag
        if (wa[0] - wa[1]) * (b.eigenvalues[out[i]].imag - b.eigenvalues[out[j]].imag) >= 0:
            continue  # already in order after an earlier swap of the group
        wb = b.eigenvalues[out[[i, j]]].imag
        g2 = _closest_gap2(model, a, b, wa, wb, counter, int(a.krein[rows[i]]))
        if g2 is None:
            return None
        if g2 > CROSSING_GAP2 * (1.0 + float(np.mean(wa)) ** 2):
            out[i], out[j] = out[j], out[i]
    if np.unique(out).size != out.size:
        return None
    if _veers_across(a, b, rows, out) and not np.array_equal(out, cols):
        return None  # some pairs veer, others cross, in one step: let halving decide
    return out


def _memory(spectrum: Spectrum, cols: np.ndarray, memory: np.ndarray) -> np.ndarray:
    """Last stable Krein signature per branch; forgotten where a branch is real."""
    lam = spectrum.eigenvalues[cols]
    tol = REAL_TOL * max(1.0, float(np.max(np.abs(spectrum.eigenvalues))))
    k = spectrum.krein[cols]
    return np.where(k != 0, k, np.where(np.abs(lam.imag) <= tol, 0, memory))


def _fluttering(spectrum: Spectrum, cols: np.ndarray) -> np.ndarray:
    lam = spectrum.eigenvalues[cols]
    tol = REAL_TOL * max(1.0, float(np.max(np.abs(spectrum.eigenvalues))))
    return (np.abs(lam.real) > tol) & (lam.imag > tol)


def _link_refined(
    model: Discretisation,
    a: Spectrum,
    b: Spectrum,
    rows: np.ndarray,
    previous: tuple[float, np.ndarray] | None,
    memory: np.ndarray,
    depth: int,
    counter: list[int],
) -> tuple[np.ndarray, tuple[float, np.ndarray], np.ndarray]:
    """Columns of ``b`` continuing ``rows`` of ``a``, the new predictor point and memory."""
    prev_lam, ratio = None, 1.0
    if previous is not None and a.speed != previous[0]:
        prev_lam = previous[1]
        ratio = (b.speed - a.speed) / (a.speed - previous[0])
    expect = np.where(_fluttering(a, rows), memory, 0)
    cols, confident, cost = link(model, a, b, rows, prev_lam, ratio, expect, with_cost=True)
    swaps = _swaps(a, b, rows, cols)
    veers = swaps.size > 0
    if veers:
        fixed = _unswap(model, a, b, rows, cols, counter)
        if fixed is not None:
            # the swapping pairs are decided by their gaps; the rest must be unambiguous
            confident = confident_except(cost, fixed, np.unique(swaps))
            cols, veers = fixed, False
    confident = confident and not veers
    # a veering swap involves stable branches only: refine it fully even if others diverge
    stable = a.status.stable and b.status.stable
    limit = MAX_DEPTH if (stable or veers) else _UNSTABLE_DEPTH
    if confident or depth >= limit:
        return cols, (a.speed, a.eigenvalues[rows]), _memory(b, cols, memory)
    mid = solve(model, 0.5 * (a.speed + b.speed))
    counter[0] += 1
    mid_cols, pred, mem = _link_refined(model, a, mid, rows, previous, memory, depth + 1, counter)
    return _link_refined(model, mid, b, mid_cols, pred, mem, depth + 1, counter)


def track(
    model: Discretisation, spectra: list[Spectrum], count: int
) -> tuple[np.ndarray, int, int]:
    """Column indices ``(len(spectra), count)`` of the ``count`` lowest branches.

    The branches are those of lowest ``|lambda|`` at the first speed, ordered
    there by frequency.  Also returns the numbers of extra full eigen-solves
    and of partial solves.
    """
    first = spectra[0].eigenvalues
    rows = np.argsort(np.abs(first), kind="stable")[:count]
    rows = rows[np.lexsort((-first[rows].real, first[rows].imag))]
    out = np.empty((len(spectra), count), dtype=int)
    out[0] = rows
    counter = [0, 0]
    previous = None
    memory = _memory(spectra[0], rows, np.zeros(count, dtype=int))
    for k in range(1, len(spectra)):
        rows, previous, memory = _link_refined(
            model, spectra[k - 1], spectra[k], rows, previous, memory, 0, counter
        )
        out[k] = rows
    return out, counter[0], counter[1]
