"""Stability regions along a speed axis, with boundaries refined to 1e-6 (Sec. 2.3.4).

The state at a speed W is the pair (number of diverging branches, number of
fluttering branches) of :func:`gyrorotor._spectrum.status`.  It is piecewise
constant in W; this module finds its pieces from a grid of speeds:

- Divergence boundaries are critical speeds (:func:`gyrorotor.modes.critical_speeds`,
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
- A flutter bubble that lies entirely between two stable grid points leaves
  both end states equal.  Two branches of opposite Krein signature must then
  have passed each other, so the sequence of signatures in frequency order
  differs between the ends.  Such cells are bisected (eigenvectors needed)
  until a speed inside the bubble is found or the cell is narrower than
  ``BUBBLE_TOL``.

The functions here are pure and picklable, so cells can be refined in
parallel by any ``concurrent.futures.Executor``.
"""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass

import numpy as np

from ._spectrum import REAL_TOL, Spectrum, Status, eigenvalues, half, solve, status
from .discretisation import Discretisation

__all__ = [
    "BUBBLE_TOL",
    "DELTA",
    "SLOPE",
    "TOL",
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
SLOPE = 3.0  # bound on |d omega / d W| of a fluttering pair


@dataclass(frozen=True)
class Transition:
    """A change of stability state at ``speed`` (``before`` -> ``after``)."""

    speed: float
    before: Status
    after: Status
    critical: bool  # True at a critical speed (exact), False at a coalescence (bisected)


@dataclass(frozen=True)
class Region:
    """A speed interval of constant stability state."""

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
    """A grid cell to refine: end speeds, their states, signatures and critical speeds."""

    start: float
    end: float
    before: Status
    after: Status
    critical: tuple[float, ...]
    suspect: bool  # Krein signature sequences differ between the (stable) ends
    fmax: float  # highest frequency whose signature is compared
    hidden: bool = False  # equal flutter states whose fluttering frequencies do not connect


def krein_sequence(model: Discretisation, spectrum, fmax: float) -> tuple[int, ...]:
    """Krein signatures of the stable branches below ``fmax``, in frequency order."""
    k = spectrum.krein
    w = spectrum.eigenvalues.imag
    keep = (k != 0) & (w <= fmax)
    return tuple(int(v) for v in k[keep][np.argsort(w[keep], kind="stable")])


def _state(model: Discretisation, speed: float, counter: list[int]) -> Status:
    counter[0] += 1
    return status(eigenvalues(model, speed))


def _bisect(model, x, y, sx, sy, counter) -> list[Transition]:
    if y - x <= TOL:
        return [Transition(0.5 * (x + y), sx, sy, False)]
    m = 0.5 * (x + y)
    sm = _state(model, m, counter)
    out = []
    if sm != sx:
        out += _bisect(model, x, m, sx, sm, counter)
    if sm != sy:
        out += _bisect(model, m, y, sm, sy, counter)
    return out


def _bubble(model, x, y, qx, qy, fmax, counter, depth=0) -> list[Transition]:
    """Search a stable cell whose signature sequences ``qx``, ``qy`` differ."""
    if y - x <= BUBBLE_TOL:
        return []
    m = 0.5 * (x + y)
    counter[0] += 1
    spec = solve(model, m)
    if not spec.status.stable:
        stable = Status(0, 0)
        return _bisect(model, x, m, stable, spec.status, counter) + _bisect(
            model, m, y, spec.status, stable, counter
        )
    qm = krein_sequence(model, spec, fmax)
    out = []
    if qm != qx:
        out += _bubble(model, x, m, qx, qm, fmax, counter, depth + 1)
    if qm != qy:
        out += _bubble(model, m, y, qm, qy, fmax, counter, depth + 1)
    return out


def flutter_frequencies(rep: np.ndarray) -> np.ndarray:
    """Sorted frequencies of the fluttering ones among branch representatives ``rep``."""
    tol = REAL_TOL * max(1.0, float(np.max(np.abs(rep))))
    return np.sort(rep.imag[(np.abs(rep.real) > tol) & (rep.imag > tol)])


def _connected(fa: np.ndarray, fb: np.ndarray, width: float) -> bool:
    return fa.size == fb.size and bool(np.all(np.abs(fa - fb) <= SLOPE * width))


def _hidden(model, x, y, sx, fx, fy, counter) -> list[Transition]:
    """Search an unstable cell whose fluttering frequencies jump for a hidden change."""
    if y - x <= BUBBLE_TOL:
        return []
    m = 0.5 * (x + y)
    counter[0] += 1
    lam = eigenvalues(model, m)
    sm = status(lam)
    if sm != sx:
        return _bisect(model, x, m, sx, sm, counter) + _bisect(model, m, y, sm, sx, counter)
    fm = flutter_frequencies(lam[half(lam)])
    out = []
    if not _connected(fx, fm, m - x):
        out += _hidden(model, x, m, sx, fx, fm, counter)
    if not _connected(fm, fy, y - m):
        out += _hidden(model, m, y, sx, fm, fy, counter)
    return out


def refine_cell(
    model: Discretisation, cell: Cell, sequences: tuple[tuple[int, ...], tuple[int, ...]]
) -> tuple[list[Transition], int]:
    """All state changes inside ``cell`` and the number of eigen-solves used."""
    counter = [0]
    # breakpoints: the critical speeds, with the states just either side
    points = [(cell.start, cell.before)]
    crit_events = []
    for c in cell.critical:
        lo, hi = c - DELTA, c + DELTA
        if lo <= points[-1][0] or hi >= cell.end:
            continue  # too close to a neighbour: leave it to bisection
        s_lo, s_hi = _state(model, lo, counter), _state(model, hi, counter)
        points.append((lo, s_lo))
        crit_events.append((c, s_lo, s_hi))
        points.append((hi, s_hi))
    points.append((cell.end, cell.after))
    out: list[Transition] = []
    for c, s_lo, s_hi in crit_events:
        if s_lo != s_hi:
            out.append(Transition(float(c), s_lo, s_hi, True))
    ends = {cell.start: sequences[0], cell.end: sequences[1]}

    def seq(x: float) -> tuple[int, ...]:
        if x not in ends:
            counter[0] += 1
            ends[x] = krein_sequence(model, solve(model, x), cell.fmax)
        return ends[x]

    for (x, sx), (y, sy) in zip(points[0::2], points[1::2], strict=True):
        if sx != sy:
            out += _bisect(model, x, y, sx, sy, counter)
        elif sx.stable and (cell.suspect or cell.critical) and seq(x) != seq(y):
            out += _bubble(model, x, y, seq(x), seq(y), cell.fmax, counter)
        elif cell.hidden and not cell.critical:
            lx, ly = eigenvalues(model, x), eigenvalues(model, y)
            fx, fy = flutter_frequencies(lx[half(lx)]), flutter_frequencies(ly[half(ly)])
            counter[0] += 2
            out += _hidden(model, x, y, sx, fx, fy, counter)
    out.sort(key=lambda t: t.speed)
    return out, counter[0]


def pieces(
    start: float, end: float, first: Status, transitions: list[Transition]
) -> tuple[Region, ...]:
    """Regions of constant state between ``start`` and ``end``."""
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
    """Merged speed intervals where ``kind`` ("divergence" or "flutter") occurs."""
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
    """
    tasks = []
    for k in range(grid.size - 1):
        a, b = float(grid[k]), float(grid[k + 1])
        inside = tuple(float(c) for c in critical if a < c < b)
        sa, sb = spectra[k].status, spectra[k + 1].status
        fmax = _cut(spectra[k], spectra[k + 1], count)
        seqs = (
            krein_sequence(model, spectra[k], fmax),
            krein_sequence(model, spectra[k + 1], fmax),
        )
        suspect = sa == sb and sa.stable and not inside and seqs[0] != seqs[1]
        hidden = False
        if sa == sb and sa.flutter > 0 and not inside:
            fa = flutter_frequencies(spectra[k].eigenvalues)
            fb = flutter_frequencies(spectra[k + 1].eigenvalues)
            hidden = not _connected(fa, fb, b - a)
        if sa != sb or inside or suspect or hidden:
            tasks.append((Cell(a, b, sa, sb, inside, suspect, fmax, hidden), seqs))
    if executor is None:
        results = [refine_cell(model, cell, seqs) for cell, seqs in tasks]
    else:
        futures = [executor.submit(refine_cell, model, cell, seqs) for cell, seqs in tasks]
        results = [f.result() for f in futures]
    found = [t for trans, _ in results for t in trans]
    return found, sum(c for _, c in results)
