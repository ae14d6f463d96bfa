"""The recursive search of one refinement cell (private engine of ``analysis.regions``).

:class:`_Refiner` finds every change of stability state inside a cell, as
the module docstring of :mod:`gyrorotor.analysis.regions` describes: bisection
and regula falsi on full solves, partial solves of one pair where the ends
allow (:mod:`gyrorotor.analysis._pairs`), and the Krein-signature search for
hidden bubbles.  It caches every solve and counts it against the work budget
it is given.  The tolerances live here and are re-exported by ``regions``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gyrorotor.analysis._pairs import PairSearch, coalescing_pair
from gyrorotor.analysis._spectrum import (
    REAL_TOL,
    Status,
    eigenvalues,
    half,
    solve,
    status,
)
from gyrorotor.model.discretisation import Discretisation

__all__ = [
    "BUBBLE_TOL", "DELTA", "SLOPE", "TOL", "WIDE", "Transition", "flutter_frequencies",
]

TOL = 1e-7  # bisection width of a coalescence (boundary error <= TOL / 2)
DELTA = 1e-8  # offset from a critical speed at which the state is evaluated
BUBBLE_TOL = 1e-3  # narrowest cell searched for a hidden flutter bubble
SLOPE = 3.0  # bound on |d omega / d W| of a fluttering pair (plus a sqrt term)
WIDE = 0.05  # bisection halves wider than this are searched for hidden bubbles too


@dataclass(frozen=True)
class Transition:
    """A change of stability state at ``speed`` (``before`` -> ``after``).

    Attributes
    ----------
    speed : float
        Speed of the change.
    before, after : Status
        States below and above ``speed``.
    critical : bool
        True at a critical speed (exact), False at a coalescence (bisected).

    Examples
    --------
    >>> from gyrorotor.analysis._spectrum import Status
    >>> Transition(1.86, Status(0, 0), Status(1, 0), True).after.stable
    False
    """

    speed: float
    before: Status
    after: Status
    critical: bool  # True at a critical speed (exact), False at a coalescence (bisected)


def _ordered(spectrum, fmax: float) -> tuple[tuple[int, ...], np.ndarray]:
    """Krein signatures of the stable branches below ``fmax`` and all stable frequencies.

    Both in frequency order; the signatures are those of the first frequencies.
    """
    k = spectrum.krein
    w = spectrum.eigenvalues.imag
    stable = k != 0
    order = np.argsort(w[stable], kind="stable")
    w, k = w[stable][order], k[stable][order]
    return tuple(int(v) for v in k[w <= fmax]), w


def flutter_frequencies(rep: np.ndarray) -> np.ndarray:
    """Sorted frequencies of the fluttering ones among branch representatives ``rep``.

    Parameters
    ----------
    rep : ndarray of complex
        Branch representatives (``Im >= 0``).

    Returns
    -------
    ndarray

    Examples
    --------
    >>> import numpy as np
    >>> flutter_frequencies(np.array([0.1 + 2j, 3j, 0.5]))
    array([2.])
    """
    tol = REAL_TOL * max(1.0, float(np.max(np.abs(rep))))
    return np.sort(rep.imag[(np.abs(rep.real) > tol) & (rep.imag > tol)])


def _width(x: float) -> float:
    """Bracket width at which a coalescence counts as located: ``TOL``, or 8 ulp at large speeds."""
    return max(TOL, 8.0 * float(np.spacing(abs(x))))


def _connected(fa: np.ndarray, fb: np.ndarray, width: float) -> bool:
    """Can the fluttering frequencies ``fa`` continue to ``fb`` over ``width``?

    Allows ``SLOPE (width + sqrt(width))``: a bounded slope, plus the square-root
    growth of the frequency next to a coalescence on the real axis.
    """
    bound = SLOPE * (width + np.sqrt(width))
    return fa.size == fb.size and bool(np.all(np.abs(fa - fb) <= bound))


class _Exhausted(Exception):
    """A cell used up its budget of eigen-solves."""


def _swapped_pair(sx: tuple[int, ...], sy: tuple[int, ...]) -> int | None:
    """How the signature sequences ``sx`` and ``sy`` differ, when simply.

    ``k >= 0``: ``sy`` is ``sx`` with the opposite signatures k, k+1 swapped (two
    branches cross).  ``-1 - k``: one sequence is the other with one more branch
    at the top, number k (it crosses the frequency cut ``fmax``).  Else None.
    """
    if sx == sy:
        return None
    short, long_ = sorted((sx, sy), key=len)
    if len(long_) == len(short) + 1 and long_[: len(short)] == short:
        return -1 - len(short)
    if len(sx) != len(sy):
        return None
    k = next(i for i, (a, b) in enumerate(zip(sx, sy, strict=True)) if a != b)
    if k + 1 >= len(sx) or sx[k] == sx[k + 1]:
        return None
    swapped = sx[:k] + (sx[k + 1], sx[k]) + sx[k + 2 :]
    return k if swapped == sy else None


class _Refiner:
    """Recursive search of one cell; caches solves, counts them."""

    def __init__(
        self, model: Discretisation, fmax: float, cell: tuple[float, float],
        budget: tuple[int, int],
    ) -> None:
        self.model, self.fmax, self.cell = model, fmax, cell
        self.budget, self.per_event = budget  # regions.BUDGET, regions.PER_EVENT
        self.solves = 0
        self.partial = 0  # partial solves (two eigenvalues near a shift), in the budget too
        self.events = 0  # boundaries and crossings found; each raises the budget
        self._reps: dict[float, np.ndarray] = {}  # branch representatives where known
        self._freqs: dict[float, np.ndarray] = {}
        self._states: dict[float, Status] = {}
        self._seqs: dict[float, tuple[int, ...]] = {}
        self._flutter: dict[float, np.ndarray] = {}
        self._lam: dict[float, np.ndarray] = {}

    def _eigenvalues(self, x: float) -> np.ndarray:
        # one eigenvalue solve per speed, shared by state() and flutter()
        if x not in self._lam:
            self._count()
            self._lam[x] = eigenvalues(self.model, x)
        return self._lam[x]

    def _count(self) -> None:
        self.solves += 1
        if self.solves + self.partial > self.budget + self.per_event * self.events:
            raise _Exhausted()

    def _count_partial(self) -> None:
        self.partial += 1
        if self.solves + self.partial > self.budget + self.per_event * self.events:
            raise _Exhausted()

    def found(self, speed: float, before: Status, after: Status, critical: bool) -> Transition:
        # a change located only to the float spacing (speeds beyond ~1e8, where the state
        # flickers with round-off) is not resolved, so it does not raise the budget
        if critical or _width(speed) <= TOL:
            self.events += 1
        return Transition(speed, before, after, critical)

    def state(self, x: float) -> Status:
        if x not in self._states:
            self._states[x] = status(self._eigenvalues(x))
        return self._states[x]

    def seq(self, x: float) -> tuple[int, ...]:
        if x not in self._seqs:
            self._count()
            spec = solve(self.model, x)
            self._states.setdefault(x, spec.status)
            # spec.eigenvalues are the representatives lam[half(lam)]
            self._flutter.setdefault(x, flutter_frequencies(spec.eigenvalues))
            self._reps.setdefault(x, spec.eigenvalues)
            self._seqs[x], self._freqs[x] = _ordered(spec, self.fmax)
        return self._seqs[x]

    def gap(self, x: float, k: int) -> float | None:
        """Signed gap at ``x`` of the event ``k`` of :func:`_swapped_pair`.

        ``w(+) - w(-)`` of the opposite-signature pair at order k, k+1, or
        ``w_k - fmax`` of the branch crossing the frequency cut (k < 0).
        """
        seq, w = self.seq(x), self._freqs.get(x)
        if w is None:
            return None
        if k < 0:
            top = -1 - k
            return float(w[top] - self.fmax) if top < w.size else None
        if k + 1 >= len(seq) or seq[k] == seq[k + 1]:
            return None
        return float(seq[k] * (w[k] - w[k + 1]))

    def flutter(self, x: float) -> np.ndarray:
        if x not in self._flutter:
            lam = self._eigenvalues(x)
            self._flutter[x] = flutter_frequencies(lam[half(lam)])
        return self._flutter[x]

    def piece(self, x: float, y: float, sx: Status, sy: Status, deep: bool = True) -> list:
        """All changes in ``[x, y]``; equal end states are searched when ``deep``."""
        if sx != sy:
            return self.bisect(x, y, sx, sy)
        if not deep or y - x <= BUBBLE_TOL:
            return []
        if self.seq(x) != self.seq(y):
            return self.crossing(x, y, sx)
        if sx.flutter and not _connected(self.flutter(x), self.flutter(y), y - x):
            return self.bubble(x, y, sx)
        return []

    def bisect(self, x: float, y: float, sx: Status, sy: Status) -> list:
        if y - x <= _width(y):
            return [self.found(0.5 * (x + y), sx, sy, False)]
        if sx.divergence == sy.divergence and abs(sx.flutter - sy.flutter) == 1:
            return self.coalescence(x, y, sx, sy)
        m = 0.5 * (x + y)
        sm = self.state(m)
        # a half whose ends agree may still hide a bubble when it is wide
        return self.piece(x, m, sx, sm, m - x > WIDE) + self.piece(m, y, sm, sy, y - m > WIDE)

    def discriminant(self, x: float, target: float) -> float | None:
        """``Re((lambda_a - lambda_b)^2)`` of the branch pair nearest ``target`` in frequency.

        For two stable branches ``j w_a, j w_b`` it is ``-(w_a - w_b)^2``; for the
        flutter pair ``+-s + j w`` they turn into, ``4 s^2``.  Near a coalescence
        it is linear in the speed, so regula falsi on it converges fast.
        """
        lam = self._eigenvalues(x)
        rep = lam[half(lam)]
        tol = REAL_TOL * max(1.0, float(np.max(np.abs(lam))))
        rep = rep[rep.imag > tol]
        if rep.size < 2:
            return None
        r = rep[np.argsort(rep.imag, kind="stable")]
        mids = 0.5 * (r[:-1].imag + r[1:].imag)
        i = int(np.argmin(np.abs(mids - target)))
        return float(((r[i] - r[i + 1]) ** 2).real)

    def coalescence(self, x: float, y: float, sx: Status, sy: Status) -> list:
        """One flutter onset or end in ``[x, y]``: Illinois regula falsi on the discriminant.

        Every trial speed is classified by its stability state, so the bracket
        ``[x, y]`` (states ``sx != sy``) is exact whatever the discriminant
        does; the discriminant only chooses where to cut.  Discarded parts wider
        than ``WIDE`` are searched for hidden bubbles like bisection halves; a
        third state inside falls back to the general search.  When the ends'
        spectra show a single coalescing pair, :meth:`paired` locates it
        with partial solves instead.
        """
        bracket = self.paired(x, y, sx, sy)
        if bracket is not None:
            return [self.found(0.5 * (bracket[0] + bracket[1]), sx, sy, False)]
        lam = self._eigenvalues(y if sy.flutter > sx.flutter else x)
        rep = lam[half(lam)]
        tol = REAL_TOL * max(1.0, float(np.max(np.abs(lam))))
        flut = rep[(rep.real > tol) & (rep.imag > tol)]
        target = float(flut[np.argmin(flut.real)].imag) if flut.size else 0.0
        fx, fy = self.discriminant(x, target), self.discriminant(y, target)
        out: list = []
        side = 0
        while y - x > _width(y):
            usable = fx is not None and fy is not None and fx * fy < 0
            m = y - fy * (y - x) / (fy - fx) if usable else 0.5 * (x + y)
            m = min(max(m, x + 0.5 * _width(y)), y - 0.5 * _width(y))
            sm = self.state(m)
            if sm != sx and sm != sy:
                return out + self.piece(x, m, sx, sm, m - x > WIDE) + self.piece(
                    m, y, sm, sy, y - m > WIDE
                )
            fm = self.discriminant(m, target)
            if sm == sx:
                if m - x > WIDE:
                    out += self.piece(x, m, sx, sx, True)
                x, fx = m, fm
                if side == -1 and fy is not None:
                    fy *= 0.5  # Illinois: the end kept twice is down-weighted
                side = -1
            else:
                if y - m > WIDE:
                    out += self.piece(m, y, sy, sy, True)
                y, fy = m, fm
                if side == 1 and fx is not None:
                    fx *= 0.5
                side = 1
        return out + [self.found(0.5 * (x + y), sx, sy, False)]

    def paired(self, x: float, y: float, sx: Status, sy: Status) -> tuple[float, float] | None:
        """The coalescence bracket by partial solves of one pair, or None (see ``_pairs``).

        Applies between a stable end without flutter and an end with one
        fluttering pair, both with known signature sequences, when the
        sequences differ by exactly the coalescing pair.
        """
        z, u = (y, x) if sy.flutter > sx.flutter else (x, y)
        su = sx if u == x else sy
        reps = self._reps.get(z)
        if reps is None or su.flutter != 0 or u not in self._freqs:
            return None
        if x not in self._seqs or y not in self._seqs:
            return None
        tol = REAL_TOL * max(1.0, float(np.max(np.abs(reps))))
        flut = reps[(reps.real > tol) & (reps.imag > tol)]
        if flut.size != 1:
            return None
        target = float(flut[0].imag)
        pair = coalescing_pair(self._seqs[u], self._freqs[u], self._seqs[z], target)
        if pair is None:
            return None
        mean, disc = pair
        fz = 4.0 * float(flut[0].real) ** 2
        search = PairSearch(self.model, (u, z), (mean, target), self._count_partial)
        fx, fy = (disc, fz) if u == x else (fz, disc)
        return search.coalescence(x, y, fx, fy, _width)

    def crossing(self, x: float, y: float, s: Status) -> list:
        """Equal end states ``s``, different signature sequences: where the branches pass.

        When the sequences differ by one swapped opposite-signature pair, Illinois
        regula falsi on its signed gap (:meth:`gap`) picks each trial speed,
        kept ``0.45 BUBBLE_TOL`` inside the bracket so that a converged estimate
        closes the bracket from the other side; otherwise the bracket is halved.
        A trial speed with another state lies in a flutter bubble, whose ends are
        then bisected; one whose sequence equals neither end splits the search.
        """
        k = _swapped_pair(self.seq(x), self.seq(y))
        fx = self.gap(x, k) if k is not None else None
        fy = self.gap(y, k) if k is not None else None
        if k is not None and k >= 0 and fx is not None and fy is not None and s.flutter == 0:
            means = tuple(0.5 * float(self._freqs[v][k] + self._freqs[v][k + 1]) for v in (x, y))
            search = PairSearch(self.model, (x, y), means, self._count_partial)
            found = search.crossing(x, y, fx, fy, BUBBLE_TOL)
            if found is not None and found[0] == "crossing":
                self.events += 1  # a located crossing without coalescence
                return []
            if found is not None:
                m = found[1]
                self.seq(m)  # one full solve: the state and sequence inside the bubble
                sm = self.state(m)
                if sm == Status(s.divergence, s.flutter + 1):
                    return self.bisect(x, m, s, sm) + self.bisect(m, y, sm, s)
        side, margin = 0, 0.45 * BUBBLE_TOL
        while y - x > BUBBLE_TOL:
            usable = fx is not None and fy is not None and fx * fy < 0
            m = y - fy * (y - x) / (fy - fx) if usable else 0.5 * (x + y)
            m = min(max(m, x + margin), y - margin)
            qm = self.seq(m)  # one solve with vectors: state, sequence and gap
            sm = self.state(m)
            if sm != s:
                return self.bisect(x, m, s, sm) + self.bisect(m, y, sm, s)
            left, right = qm != self.seq(x), qm != self.seq(y)
            if left and right:  # another pair, or several crossings: search both parts
                return self.crossing(x, m, s) + self.crossing(m, y, s)
            fm = self.gap(m, k) if k is not None else None
            if right:
                x, fx = m, fm
                if side == -1 and fy is not None:
                    fy *= 0.5  # Illinois: the end kept twice is down-weighted
                side = -1
            else:
                y, fy = m, fm
                if side == 1 and fx is not None:
                    fx *= 0.5
                side = 1
        self.events += 1  # a located crossing without coalescence
        return []

    def bubble(self, x: float, y: float, s: Status) -> list:
        """Halve ``[x, y]`` (equal flutter states ``s``) towards where the frequencies jump."""
        if y - x <= BUBBLE_TOL:
            return []
        m = 0.5 * (x + y)
        sm = self.state(m)
        if sm != s:
            return self.bisect(x, m, s, sm) + self.bisect(m, y, sm, s)
        out = []
        for a, b in ((x, m), (m, y)):
            if not _connected(self.flutter(a), self.flutter(b), b - a):
                out += self.bubble(a, b, s)
        return out
