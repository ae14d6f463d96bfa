"""Stability regions along a speed axis, with boundaries refined to 1e-6 (Sec. 2.3.4).

The state at a speed W is the pair (number of diverging branches, number of
fluttering branches) of :func:`gyrorotor.analysis._spectrum.status`.  It is piecewise
constant in W; this module finds its pieces from a grid of speeds:

- Divergence boundaries are critical speeds (:func:`gyrorotor.analysis.modes.critical_speeds`,
  exact to round-off).  Each critical speed inside a grid cell is a breakpoint;
  the state is evaluated ``DELTA`` either side of it.
- Every other change of state (flutter onset and end, a direct transition
  between divergence and flutter) is a coalescence of two eigenvalues, located
  by bisection to ``TOL``.
- Two flutter regions of different branch pairs can both cover the ends of a
  cell and hide a stable gap between them.  The fluttering frequencies then
  jump by more than ``SLOPE`` times the cell width (branch slopes in the
  Campbell diagram stay below it), and the cell is bisected until the gap
  appears or the frequencies connect.
- A flutter bubble that lies entirely between two grid points (or between
  two bisection points more than ``WIDE`` apart) leaves both end states
  equal.  Two stable branches of opposite Krein signature must then have
  passed each other, so the sequence of signatures in frequency order
  differs between the ends.  When the two sequences differ by one swapped
  pair, the crossing of that pair is localised by Illinois regula falsi on
  the signed gap ``w(+) - w(-)`` of the two branches (linear through a
  crossing; a bisection step wherever the pair cannot be identified), until a
  speed inside the bubble is found or the bracket of the crossing is narrower
  than ``BUBBLE_TOL``.  Every trial speed is classified by its own state and
  signature sequence, so the gap only chooses where to cut.
- When the ends of a cell show a single event of one pair (the signature
  sequences differ by exactly that pair, and its frequencies at the ends are
  known), the coalescence or crossing is followed with *partial solves*: the
  two eigenvalues nearest a shift at the pair's mean frequency, by
  shift-invert subspace iteration on the ``n x n`` pencil
  (:mod:`gyrorotor.analysis._pairs`, :mod:`gyrorotor.analysis._local`), at
  about a tenth of a full solve each.  The trials are classified by the
  pair's discriminant; a bubble found this way is confirmed by one full solve
  inside it.  Anything else falls back to the full solves above.
- The work is budgeted: a cell may use ``BUDGET + PER_EVENT`` times the
  boundaries and crossings it has found so far (full and partial solves
  alike), and the cells of one search together the same (cells beyond it
  are not refined; a warning names them).
  The solve count thus grows at most linearly with what is found.

The functions here are pure and picklable, so cells can be refined in
parallel by any ``concurrent.futures.Executor``.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field

import numpy as np

from gyrorotor._blas import pin_worker_blas
from gyrorotor.analysis._pairs import PairSearch, coalescing_pair
from gyrorotor.analysis._spectrum import (
    REAL_TOL,
    Spectrum,
    Status,
    eigenvalues,
    half,
    solve,
    status,
)
from gyrorotor.model.accuracy import ConvergenceWarning
from gyrorotor.model.discretisation import Discretisation

__all__ = [
    "BUBBLE_TOL",
    "BUDGET",
    "DELTA",
    "PER_EVENT",
    "SLOPE",
    "TOL",
    "WIDE",
    "Cell",
    "Region",
    "Transition",
    "find_transitions",
    "flutter_frequencies",
    "intervals",
    "krein_sequence",
    "pieces",
    "refine_cell",
]

TOL = 1e-7  # bisection width of a coalescence (boundary error <= TOL / 2)
DELTA = 1e-8  # offset from a critical speed at which the state is evaluated
BUBBLE_TOL = 1e-3  # narrowest cell searched for a hidden flutter bubble
SLOPE = 3.0  # bound on |d omega / d W| of a fluttering pair (plus a sqrt term)
WIDE = 0.05  # bisection halves wider than this are searched for hidden bubbles too
BUDGET = 500  # eigen-solves a search may use before it has found anything
PER_EVENT = 40  # further solves allowed per boundary or crossing found (one needs about 5-15)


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


@dataclass(frozen=True)
class Region:
    """A speed interval of constant stability state.

    Attributes
    ----------
    start, end : float
        Speed interval.
    divergence, flutter : int
        Numbers of diverging and fluttering branches on it.

    Examples
    --------
    >>> Region(1.86, 2.25, 1, 0).stable
    False
    """

    start: float
    end: float
    divergence: int
    flutter: int

    @property
    def stable(self) -> bool:
        """True when no branch diverges or flutters."""
        return self.divergence == 0 and self.flutter == 0


@dataclass(frozen=True)
class Cell:
    """A grid cell to refine: end speeds, their states, signatures and critical speeds.

    Attributes
    ----------
    start, end : float
        End speeds.
    before, after : Status
        States at the ends.
    critical : tuple of float
        Critical speeds inside the cell.
    suspect : bool
        Krein signature sequences differ between the (equal-state) ends.
    fmax : float
        Highest frequency whose signature is compared.
    hidden : bool
        Equal flutter states whose fluttering frequencies do not connect.
    values : (ndarray, ndarray), optional
        The branch representatives at the two ends; with them (and the
        frequencies) a single coalescing pair is refined by partial solves.

    Examples
    --------
    >>> from gyrorotor.analysis._spectrum import Status
    >>> cell = Cell(1.5, 2.5, Status(0, 0), Status(0, 0), (1.86, 2.2538), False, 20.0)
    >>> cell.end - cell.start
    1.0
    """

    start: float
    end: float
    before: Status
    after: Status
    critical: tuple[float, ...]
    suspect: bool  # Krein signature sequences differ between the (equal-state) ends
    fmax: float  # highest frequency whose signature is compared
    hidden: bool = False  # equal flutter states whose fluttering frequencies do not connect
    values: tuple[np.ndarray, np.ndarray] | None = field(default=None, compare=False, repr=False)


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


def krein_sequence(model: Discretisation, spectrum, fmax: float) -> tuple[int, ...]:
    """Krein signatures of the stable branches below ``fmax``, in frequency order.

    Parameters
    ----------
    model : Discretisation
        Model the spectrum belongs to.
    spectrum : gyrorotor.analysis._spectrum.Spectrum
        Branch representatives at one speed.
    fmax : float
        Highest frequency compared.

    Returns
    -------
    tuple of int

    Examples
    --------
    >>> from gyrorotor import SYMMETRIC, galerkin
    >>> from gyrorotor.analysis._spectrum import solve
    >>> model = galerkin(SYMMETRIC, n=4)
    >>> krein_sequence(model, solve(model, 1.0), 20.0)
    (1, 1, 1, 1)
    """
    return _ordered(spectrum, fmax)[0]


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

    def __init__(self, model: Discretisation, fmax: float, cell: tuple[float, float]) -> None:
        self.model, self.fmax, self.cell = model, fmax, cell
        self.solves = 0
        self.partial = 0  # partial solves (two eigenvalues near a shift), in the budget too
        self.events = 0  # boundaries and crossings found; each raises the budget by PER_EVENT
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
        if self.solves + self.partial > BUDGET + PER_EVENT * self.events:
            raise _Exhausted()

    def _count_partial(self) -> None:
        self.partial += 1
        if self.solves + self.partial > BUDGET + PER_EVENT * self.events:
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


def refine_cell(
    model: Discretisation,
    cell: Cell,
    sequences: tuple[tuple[int, ...], tuple[int, ...]],
    frequencies: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[list[Transition], int, bool, int]:
    """All state changes inside ``cell`` and the number of eigen-solves used.

    Parameters
    ----------
    model : Discretisation
        Model to solve.
    cell : Cell
        Grid cell with its end states and critical speeds.
    sequences : (tuple of int, tuple of int)
        Krein signature sequences (:func:`krein_sequence`) at the two ends.
    frequencies : (ndarray, ndarray), optional
        The frequencies of the stable branches at the two ends, in frequency
        order (the first ones are those of ``sequences``); they let the first
        step of a crossing search be a regula falsi step.

    Returns
    -------
    transitions : list of Transition
    solves : int
    exhausted : bool
        True when the cell used up its budget (``BUDGET + PER_EVENT`` per
        event found) of eigen-solves; the transitions are then incomplete.
    events : int
        Boundaries and crossings found.

    Examples
    --------
    >>> from gyrorotor import ASYMMETRIC, critical_speeds, galerkin
    >>> from gyrorotor.analysis._spectrum import solve
    >>> model = galerkin(ASYMMETRIC, n=6)
    >>> a, b = solve(model, 1.5), solve(model, 2.5)
    >>> crit = tuple(critical_speeds(model, max_speed=3.0))
    >>> cell = Cell(1.5, 2.5, a.status, b.status, crit, False, 20.0)
    >>> [round(t.speed, 4) for t in refine_cell(model, cell, ((), ()))[0]]
    [1.86, 2.2537]
    """
    pin_worker_blas()
    r = _Refiner(model, cell.fmax, (cell.start, cell.end))
    r._states.update({cell.start: cell.before, cell.end: cell.after})
    r._seqs.update({cell.start: sequences[0], cell.end: sequences[1]})
    if frequencies is not None:
        r._freqs.update({cell.start: frequencies[0], cell.end: frequencies[1]})
    if cell.values is not None:
        r._reps.update({cell.start: cell.values[0], cell.end: cell.values[1]})
    out: list[Transition] = []
    if _lone_critical(cell, sequences):
        # the ends differ by one branch through zero at the critical speed: nothing else
        out.append(r.found(float(cell.critical[0]), cell.before, cell.after, True))
        return _Counted((out, 0, False, r.events), 0)
    try:
        # breakpoints: the critical speeds, with the states just either side
        points = [(cell.start, cell.before)]
        for c in cell.critical:
            lo, hi = c - DELTA, c + DELTA
            if lo <= points[-1][0] or hi >= cell.end:
                continue  # too close to a neighbour: leave it to bisection
            r.seq(lo), r.seq(hi)  # one solve each: state and signatures (piece needs both)
            s_lo, s_hi = r.state(lo), r.state(hi)
            if s_lo != s_hi:
                out.append(r.found(float(c), s_lo, s_hi, True))
            points += [(lo, s_lo), (hi, s_hi)]
        points.append((cell.end, cell.after))
        for (x, sx), (y, sy) in zip(points[0::2], points[1::2], strict=True):
            out += r.piece(x, y, sx, sy)
    except _Exhausted:
        out.sort(key=lambda t: t.speed)
        return _Counted((out, r.solves, True, r.events), r.partial)
    out.sort(key=lambda t: t.speed)
    return _Counted((out, r.solves, False, r.events), r.partial)


def _lone_critical(cell: Cell, sequences: tuple[tuple[int, ...], tuple[int, ...]]) -> bool:
    """Is the cell's only event the divergence boundary at its one critical speed?

    True when the end states differ by one diverging branch (same flutter), the
    critical speed lies more than ``DELTA`` inside, and the signature sequence
    of the stable end without its lowest branch (the one through zero
    frequency) is that of the diverging end.
    """
    b, a = cell.before, cell.after
    if len(cell.critical) != 1 or b.flutter != a.flutter or abs(b.divergence - a.divergence) != 1:
        return False
    c = cell.critical[0]
    if not cell.start < c - DELTA < c + DELTA < cell.end:
        return False
    stable, diverging = sequences if b.divergence < a.divergence else sequences[::-1]
    return len(stable) > 0 and stable[1:] == diverging


class _Counted(tuple):
    """A result tuple that also carries the number of partial solves (``.partial``)."""

    def __new__(cls, items: tuple, partial: int) -> _Counted:
        out = super().__new__(cls, items)
        out.partial = int(partial)
        return out

    def __reduce__(self):  # pickles through process pools with its count
        return (_Counted, (tuple(self), self.partial))


def pieces(
    start: float, end: float, first: Status, transitions: list[Transition]
) -> tuple[Region, ...]:
    """Regions of constant state between ``start`` and ``end``.

    Parameters
    ----------
    start, end : float
        Speed range.
    first : Status
        State at ``start``.
    transitions : list of Transition
        State changes inside the range (any order).

    Returns
    -------
    tuple of Region

    Examples
    --------
    >>> from gyrorotor.analysis._spectrum import Status
    >>> stable, diverging = Status(0, 0), Status(1, 0)
    >>> t = [Transition(1.86, stable, diverging, True), Transition(2.25, diverging, stable, True)]
    >>> [(r.start, r.end, r.divergence) for r in pieces(0.0, 3.0, stable, t)]
    [(0.0, 1.86, 0), (1.86, 2.25, 1), (2.25, 3.0, 0)]
    """
    out = []
    left, state = start, first
    for t in sorted(transitions, key=lambda t: t.speed):
        if t.after == state:
            continue
        if t.speed > left:
            out.append(Region(left, t.speed, state.divergence, state.flutter))
        left, state = t.speed, t.after
    if end > left or not out:
        out.append(Region(left, end, state.divergence, state.flutter))
    return tuple(out)


def intervals(regions: tuple[Region, ...], kind: str) -> tuple[tuple[float, float], ...]:
    """Merged speed intervals where ``kind`` ("divergence" or "flutter") occurs.

    Parameters
    ----------
    regions : tuple of Region
        Consecutive regions (:func:`pieces`).
    kind : {"divergence", "flutter"}
        Instability counted.

    Returns
    -------
    tuple of (float, float)

    Examples
    --------
    >>> r = (Region(0.0, 1.86, 0, 0), Region(1.86, 2.0, 1, 0), Region(2.0, 2.25, 2, 0))
    >>> intervals(r, "divergence")
    ((1.86, 2.25),)
    """
    if kind not in ("divergence", "flutter"):
        raise ValueError(f"kind={kind!r} is unknown; valid kinds: 'divergence', 'flutter'")
    out: list[list[float]] = []
    for r in regions:
        if getattr(r, kind) > 0:
            if out and out[-1][1] == r.start:
                out[-1][1] = r.end
            else:
                out.append([r.start, r.end])
    return tuple((float(a), float(b)) for a, b in out)


def _cut(sa: Spectrum, sb: Spectrum, count: int) -> float:
    """A frequency between the ``count`` lowest branches and the next ones at both ends."""
    a, b = np.sort(np.abs(sa.eigenvalues)), np.sort(np.abs(sb.eigenvalues))
    if count >= a.size:
        return float(max(a[-1], b[-1]) * 1.001)
    top, above = max(a[count - 1], b[count - 1]), min(a[count], b[count])
    return float(0.5 * (top + above)) if above > top else float(top * (1 + 1e-9))


def find_transitions(
    model: Discretisation,
    grid: np.ndarray,
    spectra: Sequence[Spectrum],
    critical: np.ndarray,
    count: int,
    executor: Executor | None = None,
) -> tuple[list[Transition], int]:
    """State changes between the grid speeds, refined cell by cell.

    A cell is refined when its end states differ, when it contains a critical
    speed, or when both ends are stable and the Krein signature sequences of
    the ``count`` lowest branches differ.  Returns the transitions and the
    number of eigen-solves.

    Parameters
    ----------
    model : Discretisation
        Model to solve.
    grid : ndarray
        Strictly increasing speeds.
    spectra : sequence of gyrorotor.analysis._spectrum.Spectrum
        Spectrum at each grid speed.
    critical : ndarray
        Critical speeds (:func:`gyrorotor.analysis.modes.critical_speeds`).
    count : int
        Lowest branches whose Krein signatures are compared.
    executor : concurrent.futures.Executor, optional
        Refines the cells in parallel; serial when None.

    Returns
    -------
    transitions : list of Transition
    solves : int
        Full eigen-solves; the result's ``.partial`` attribute counts the
        partial solves (two eigenvalues near a shift).

    Examples
    --------
    >>> import numpy as np
    >>> from gyrorotor import ASYMMETRIC, critical_speeds, galerkin
    >>> from gyrorotor.analysis._spectrum import solve
    >>> model = galerkin(ASYMMETRIC, n=6)
    >>> grid = np.array([1.5, 2.5])
    >>> found, _ = find_transitions(model, grid, [solve(model, w) for w in grid],
    ...                             critical_speeds(model, max_speed=3.0), 4)
    >>> [round(t.speed, 4) for t in found]  # Sec. 2.3.1: 1.86, 2.2538
    [1.86, 2.2537]
    """
    tasks = []
    for k in range(grid.size - 1):
        a, b = float(grid[k]), float(grid[k + 1])
        inside = tuple(float(c) for c in critical if a < c < b)
        sa, sb = spectra[k].status, spectra[k + 1].status
        fmax = _cut(spectra[k], spectra[k + 1], count)
        (qa, wa), (qb, wb) = _ordered(spectra[k], fmax), _ordered(spectra[k + 1], fmax)
        suspect = sa == sb and not inside and qa != qb
        hidden = False
        if sa == sb and sa.flutter > 0 and not inside:
            fa = flutter_frequencies(spectra[k].eigenvalues)
            fb = flutter_frequencies(spectra[k + 1].eigenvalues)
            hidden = not _connected(fa, fb, b - a)
        if sa != sb or inside or suspect or hidden:
            reps = (spectra[k].eigenvalues, spectra[k + 1].eigenvalues)
            cell = Cell(a, b, sa, sb, inside, suspect, fmax, hidden, reps)
            tasks.append((cell, (qa, qb), (wa, wb)))
    results = []
    if executor is None:  # stop as soon as the search-wide budget is used up
        for cell, seqs, freqs in tasks:
            if _over_budget(results):
                break
            results.append(refine_cell(model, cell, seqs, freqs))
    else:  # the same cells are kept as in a serial run (the rest is discarded)
        futures = [executor.submit(refine_cell, model, *task) for task in tasks]
        for f in futures:
            if _over_budget(results):
                f.cancel()
                continue
            results.append(f.result())
    found = [t for r in results for t in r[0]]
    exhausted = [task[0] for task, r in zip(tasks, results, strict=False) if r[2]]
    exhausted += [task[0] for task in tasks[len(results):]]
    if exhausted:
        where = ", ".join(f"[{c.start:.9g}, {c.end:.9g}]" for c in exhausted[:5])
        warnings.warn(
            f"stability regions are incomplete in {len(exhausted)} speed cell(s) ({where}): "
            f"the refinement used up its work budget (BUDGET={BUDGET} eigen-solves plus "
            f"PER_EVENT={PER_EVENT} per boundary found, per cell and in all), because the "
            "stability state or the Krein signatures change too often there (a dense, "
            "unconverged spectrum, or round-off far beyond the speeds the discretisation "
            "resolves); use a finer speed grid, a smaller speed range or a larger n",
            ConvergenceWarning,
            stacklevel=4,
        )
    partial = sum(getattr(r, "partial", 0) for r in results)
    return _Counted((found, sum(r[1] for r in results)), partial)


def _over_budget(results: list) -> bool:
    """Have the cells refined so far used more than ``BUDGET + PER_EVENT`` per event?"""
    solves = sum(r[1] + getattr(r, "partial", 0) for r in results)
    return solves > BUDGET + PER_EVENT * sum(r[3] for r in results)
