"""Labels, orbit indices, veering and unusual-instability detection of the sweep."""

from __future__ import annotations

import numpy as np

from gyrorotor.analysis._local import cluster
from gyrorotor.analysis._spectrum import eigenvalues, half
from gyrorotor.analysis.modal import orbit_ratio
from gyrorotor.analysis.regions import Region, Transition
from gyrorotor.model.discretisation import Discretisation

__all__ = ["branch_labels", "orbit_index", "unusual_cases", "veering_regions"]


def orbit_index(rows: tuple[np.ndarray, np.ndarray], q: np.ndarray) -> np.ndarray:
    """Amplitude-weighted mean of :func:`gyrorotor.analysis.modal.orbit_ratio` along the span.

    ``rows`` are the u1 and u2 evaluation rows at the stations; ``q`` holds
    mode columns with ``Im(lambda) >= 0``.  +1 is a circular forward orbit
    everywhere, -1 circular backward.
    """
    u1, u2 = rows[0] @ q, rows[1] @ q
    power = np.abs(u1) ** 2 + np.abs(u2) ** 2
    total = power.sum(axis=0)
    r = orbit_ratio(u1, u2)
    return np.where(total > 0, (r * power).sum(axis=0) / np.where(total > 0, total, 1.0), 0.0)


def branch_labels(
    speeds: np.ndarray, lam: np.ndarray, orbit: np.ndarray, stable: np.ndarray
) -> tuple[str, ...]:
    """``"<pair><F|B>"`` per branch.

    The pair number is ``1 + rank // 2`` with ``rank`` the frequency rank at
    the first speed (the branches are ordered so already).  The letter is the
    orbit at the lowest positive speed where the branch is stable and not
    planar; if both branches of a pair get the same letter (or none), the one
    whose frequency falls faster with speed is F.
    """
    count = lam.shape[1]
    letters: list[str | None] = []
    for j in range(count):
        ok = np.flatnonzero((speeds > 0) & stable[:, j] & (np.abs(orbit[:, j]) > 1e-3))
        letters.append(None if ok.size == 0 else ("F" if orbit[ok[0], j] > 0 else "B"))
    slope = lam[min(1, len(speeds) - 1)].imag - lam[0].imag
    out = []
    for p in range(0, count, 2):
        pair = list(range(p, min(p + 2, count)))
        got = [letters[j] for j in pair]
        if len(pair) == 2 and (got[0] == got[1] or None in got):
            a, b = pair
            got = ["F", "B"] if slope[a] <= slope[b] else ["B", "F"]
        elif len(pair) == 1 and got[0] is None:
            got = ["F"]
        out += [f"{p // 2 + 1}{g}" for g in got]
    return tuple(out)


def _gap_at(model: Discretisation, speed: float, rank: int) -> float:
    lam = eigenvalues(model, speed)
    w = np.sort(lam[half(lam)].imag)
    return float(w[rank + 1] - w[rank])


XTOL = 1e-7  # speed tolerance of a veering minimum


def _parabolic_minimum(
    fun, xs: tuple[float, float, float], fs: tuple[float, float, float], xtol: float = XTOL
) -> tuple[float, float]:
    """Minimum of ``fun`` bracketed by ``xs`` (``fs[1] <= fs[0]``, ``fs[1] < fs[2]``).

    Successive parabolic interpolation with a golden-section safeguard (the
    idea of Brent's method), started from the grid values.  Applied to the
    squared gap of a veering pair, which is quadratic in the speed near its
    minimum (two linear loci with a constant coupling), the vertex is found
    in a few evaluations.  Returns the best evaluated point and its value.
    """
    a, b, c = xs
    fa, fb, fc = fs
    golden = 0.381966
    for _ in range(60):
        p = (b - a) * (fb - fc)
        q = (b - c) * (fb - fa)
        den = 2.0 * (p - q)
        u = b - ((b - a) * p - (b - c) * q) / den if den != 0 else np.nan
        if not (a < u < c) or abs(u - b) < 0.5 * xtol:
            if abs(u - b) < 0.5 * xtol and (c - a) < 1e3 * xtol:
                break
            if not (a < u < c):  # golden step into the larger part
                u = b + golden * ((c - b) if c - b > b - a else (a - b))
            else:  # a parabolic step below the tolerance: probe xtol away
                u = b + (0.5 * xtol if c - b > b - a else -0.5 * xtol)
        fu = fun(u)
        if fu < fb:
            if u < b:
                c, fc = b, fb
            else:
                a, fa = b, fb
            b, fb = u, fu
        else:
            if u < b:
                a, fa = u, fu
            else:
                c, fc = u, fu
        if c - a <= xtol or abs(u - b) <= xtol and fu >= fb and min(b - a, c - b) <= xtol:
            break
    return float(b), float(fb)


def veering_regions(
    model: Discretisation,
    speeds: np.ndarray,
    lam: np.ndarray,
    orbit: np.ndarray,
    krein: np.ndarray,
    labels: tuple[str, ...],
    window: int = 8,
) -> tuple[list[tuple[float, float, str, str]], int, int]:
    """Closest approaches of stable same-signature branches that exchange orbit type.

    A grid local minimum of the gap between two branches that are adjacent
    in frequency counts when the branches keep their order, have equal Krein
    signature, the gap doubles within ``window`` grid steps on both sides,
    and there the orbit indices are clear (``|index| > 0.5``) and opposite,
    with the signs exchanged between the two sides.  The minimum
    is then refined on the squared gap: by two local three-point fits on
    partial solves of the pair (:meth:`_LocalGap.minimum`), or by a bounded
    scalar search on the sorted full spectrum where those fail.  Returns
    ``(speed, gap, lower label, upper label)``, the number of full solves and
    that of partial ones.
    """
    S, B = lam.shape
    w = lam.imag
    stable = krein != 0
    out: list[tuple[float, float, str, str]] = []
    solves, partial = [0], [0]
    for k in range(1, S - 1):
        order = np.argsort(w[k])
        for lo, hi in zip(order[:-1], order[1:], strict=True):
            if not (stable[k - 1 : k + 2, lo].all() and stable[k - 1 : k + 2, hi].all()):
                continue
            if krein[k, lo] != krein[k, hi]:
                continue
            d = w[k - 1 : k + 2, hi] - w[k - 1 : k + 2, lo]
            if np.any(d <= 0) or not (d[1] <= d[0] and d[1] < d[2]):
                continue
            left = k
            while left > 0 and k - left < window and w[left, hi] - w[left, lo] < 2 * d[1]:
                left -= 1
            right = k
            while right < S - 1 and right - k < window and w[right, hi] - w[right, lo] < 2 * d[1]:
                right += 1
            if w[left, hi] - w[left, lo] < 2 * d[1] or w[right, hi] - w[right, lo] < 2 * d[1]:
                continue  # no clear closest approach within the window
            ol, orr = orbit[[left, right]][:, [lo, hi]]
            clear = np.all(np.abs(ol) > 0.5) and np.all(np.abs(orr) > 0.5)
            exchanged = ol[0] * ol[1] < 0 and orr[0] * ol[0] < 0 and orr[1] * ol[1] < 0
            if not (clear and exchanged):
                continue
            xs = (float(speeds[k - 1]), float(speeds[k]), float(speeds[k + 1]))
            fs = (float(d[0]) ** 2, float(d[1]) ** 2, float(d[2]) ** 2)
            mid = 0.5 * (w[k - 1 : k + 2, lo] + w[k - 1 : k + 2, hi])
            local = _LocalGap(model, xs, mid)
            try:
                local.check(xs[1], float(d[1]))
                x, f = local.minimum(xs, fs)
            except _NotLocal:
                # tracked branches are the lowest, so this is the rank in the full spectrum
                rank = int(np.sum(w[k] < w[k, lo]))

                def gap2(x: float, rank: int = rank) -> float:
                    solves[0] += 1
                    return _gap_at(model, x, rank) ** 2

                x, f = _parabolic_minimum(gap2, xs, fs)
            partial[0] += local.calls
            out.append((x, float(np.sqrt(f)), labels[lo], labels[hi]))
    return out, solves[0], partial[0]


class _NotLocal(Exception):
    """The partial solve did not find the veering pair: use the full spectrum."""


class _LocalGap:
    """Squared gap of a veering pair by partial solves (:mod:`gyrorotor.analysis._local`).

    The shift is the pair's mean frequency, interpolated (quadratically) from
    the three grid speeds ``xs``, where it is smooth.  The first call, at the
    middle grid speed, must reproduce the grid's gap ``gap``: otherwise the
    two eigenvalues nearest the shift are not the pair, and :class:`_NotLocal`
    sends the search to the full spectrum.  Each call starts from the basis
    of the previous one.
    """

    def __init__(self, model: Discretisation, xs: tuple[float, ...], mid: np.ndarray) -> None:
        self.model, self.calls, self.basis = model, 0, None
        self.fit = np.polyfit(np.asarray(xs) - xs[1], mid, 2)
        self.x0 = xs[1]

    def value(self, x: float) -> float:
        self.calls += 1
        shift = 1j * float(np.polyval(self.fit, x - self.x0))
        c = cluster(self.model, x, shift, 2, start=self.basis)
        if c is None or np.any(c.values.imag <= 0) or c.discriminant >= 0:
            raise _NotLocal()
        self.basis = c.basis
        # from the values, not the discriminant: for a pair this far apart the
        # latter cancels digits (it is (w1 + w2)^2 - 4 w1 w2)
        return float(c.values[0].imag - c.values[1].imag) ** 2

    def check(self, x: float, gap: float) -> None:
        """Raise :class:`_NotLocal` unless the gap at ``x`` is the grid's ``gap``."""
        if abs(np.sqrt(self.value(x)) - gap) > 1e-8 * (1.0 + gap):
            raise _NotLocal()

    def minimum(self, xs: tuple[float, ...], fs: tuple[float, ...]) -> tuple[float, float]:
        """Vertex of the squared gap: the grid parabola, then two local three-point fits.

        The squared gap of a veering pair is nearly a parabola around its
        minimum.  A fit through ``u - h, u, u + h`` moves ``u`` to its vertex:
        first with ``h = 1e-2`` (error about ``h^2`` times the relative cubic
        term), then with ``h = 3e-4``, where that error is below 1e-7 and the
        round-off of the gap (about 1e-11) moves the vertex by less than
        ``1e-11 / (c h)`` for a curvature ``c``.  Narrow bracketing (as in
        :func:`_parabolic_minimum`) would instead divide that round-off by
        ever smaller steps.  Returns the vertex and the fitted minimum.
        """
        (a, b, c), (fa, fb, fc) = xs, fs
        u = b + _vertex_step(b - a, c - b, fa, fb, fc)
        f_min = fb
        span = 0.25 * min(b - a, c - b)  # fine grids: steps that fit in the grid cells
        for h in (min(1e-2, span), min(3e-4, 0.03 * span)):
            for _ in range(4):
                if not a < u - h < u + h < c:
                    raise _NotLocal()
                f0, f1, f2 = self.value(u - h), self.value(u), self.value(u + h)
                den = f0 - 2.0 * f1 + f2
                if den <= 0:
                    raise _NotLocal()
                step = 0.5 * h * (f0 - f2) / den
                u, f_min = u + step, f1 - (f2 - f0) ** 2 / (8.0 * den)
                if abs(step) <= h:
                    break
            else:
                raise _NotLocal()
        return float(u), float(f_min)


def _vertex_step(left: float, right: float, fa: float, fb: float, fc: float) -> float:
    """Offset from the middle point of the vertex of the parabola through three points.

    The points are at ``-left``, 0 and ``right`` with values ``fa``, ``fb``, ``fc``;
    0 when the parabola does not open upwards.
    """
    curve, slope, _ = np.polyfit([-left, 0.0, right], [fa, fb, fc], 2)
    return float(-0.5 * slope / curve) if curve > 0 else 0.0


def unusual_cases(
    regions: tuple[Region, ...], transitions: list[Transition]
) -> list[tuple[str, float, float]]:
    """Several branches diverging at once; direct divergence <-> flutter transitions."""
    out: list[tuple[str, float, float]] = []
    for r in regions:
        if r.divergence >= 2:
            out.append(("multiple-divergence", r.start, r.end))
    for t in transitions:
        b, a = t.before, t.after
        if b.divergence > a.divergence and a.flutter > b.flutter:
            out.append(("divergence-to-flutter", t.speed, t.speed))
        if b.flutter > a.flutter and a.divergence > b.divergence:
            out.append(("flutter-to-divergence", t.speed, t.speed))
    return out
