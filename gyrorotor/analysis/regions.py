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
from gyrorotor.analysis._refine import (  # the tolerances are re-exported
    BUBBLE_TOL,
    DELTA,
    SLOPE,
    TOL,
    WIDE,
    Transition,
    _connected,
    _Exhausted,
    _ordered,
    _Refiner,
    _swapped_pair,  # noqa: F401 (part of this module's interface to its tests)
    flutter_frequencies,
)
from gyrorotor.analysis._spectrum import Spectrum, Status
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

BUDGET = 500  # eigen-solves a search may use before it has found anything
PER_EVENT = 40  # further solves allowed per boundary or crossing found (one needs about 5-15)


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
        Full eigen-solves; the result's ``.partial`` attribute counts the
        partial solves (two eigenvalues near a shift).
    exhausted : bool
        True when the cell used up its budget (``BUDGET + PER_EVENT`` per
        event found) of full and partial solves; the transitions are then
        incomplete.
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
    r = _Refiner(model, cell.fmax, (cell.start, cell.end), (BUDGET, PER_EVENT))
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

    True when the end states differ by one diverging branch (no flutter), the
    critical speed lies more than ``DELTA`` inside, and the signature sequence
    of the stable end without its lowest branch (the one through zero
    frequency) is that of the diverging end.
    """
    b, a = cell.before, cell.after
    if len(cell.critical) != 1 or b.flutter or a.flutter or abs(b.divergence - a.divergence) != 1:
        return False  # (with flutter, the fluttering frequencies would need a check too)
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
    partial = sum(getattr(r, "partial", 0) for r in results)  # a stand-in may give a plain tuple
    return _Counted((found, sum(r[1] for r in results)), partial)


def _over_budget(results: list) -> bool:
    """Have the cells refined so far used more than ``BUDGET + PER_EVENT`` per event?"""
    solves = sum(r[1] + getattr(r, "partial", 0) for r in results)
    return solves > BUDGET + PER_EVENT * sum(r[3] for r in results)
