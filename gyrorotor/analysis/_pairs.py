"""Coalescences and crossings of one branch pair by partial solves (private, for ``regions``).

A refinement cell of :mod:`gyrorotor.analysis.regions` usually holds one event
of one pair of branches: two stable branches of opposite Krein signature that
coalesce into flutter (or the reverse), or that pass each other.  Given the
cell's ends, whose full spectra are known, the search here follows only that
pair, with :func:`gyrorotor.analysis._local.cluster` (the two eigenvalues
nearest a shift placed at the pair's mean frequency, interpolated between
the ends):

- a **coalescence** is located by Illinois regula falsi on the pair's
  discriminant ``Re((lambda_1 - lambda_2)^2)``, which is linear in the speed
  there; its sign classifies each trial speed (positive: the pair flutters);
- a **crossing** is located by regula falsi on the signed gap
  ``w(+) - w(-)`` of the pair, until a trial speed finds the pair fluttering
  (a bubble) or the bracket is narrower than the caller's tolerance.

The search applies only when the ends agree with a single event of that pair:
the Krein signature sequences (of the stable branches below the frequency
cut, in frequency order) at the ends must differ by exactly the pair.  Any
other outcome (no such pair, a partial solve that does not converge or finds
other eigenvalues) returns None and the caller falls back to full solves.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gyrorotor.analysis._local import Cluster, cluster
from gyrorotor.model.discretisation import Discretisation

__all__ = ["PairSearch", "coalescing_pair"]


def coalescing_pair(
    seq_stable: tuple[int, ...], w_stable: np.ndarray, seq_flutter: tuple[int, ...], target: float
) -> tuple[float, float] | None:
    """Mean frequency and discriminant ``-(w_1 - w_2)^2`` of the pair that coalesces.

    ``seq_stable``/``w_stable`` are the signatures and the frequencies of the
    stable branches (frequency order) at the stable end, ``seq_flutter`` the
    signatures at the fluttering end.  The pair is the adjacent
    opposite-signature one whose mean is nearest ``target``; removing it from
    ``seq_stable`` must give ``seq_flutter`` (or, for a pair above the
    frequency cut, the sequences must be equal).  Else None.  The pair
    coalesces at the frequency ``target`` at the fluttering end.
    """
    if w_stable.size < 2:
        return None
    mids = 0.5 * (w_stable[:-1] + w_stable[1:])
    i = int(np.argmin(np.abs(mids - target)))
    n = len(seq_stable)
    if i + 1 < n:
        if seq_stable[i] == seq_stable[i + 1]:
            return None
        rest = seq_stable[:i] + seq_stable[i + 2 :]
    elif i >= n:
        rest = seq_stable  # the pair lies above the frequency cut
    else:
        return None  # the pair straddles the cut
    if rest != seq_flutter:
        return None
    return float(mids[i]), -float(w_stable[i + 1] - w_stable[i]) ** 2


class PairSearch:
    """Partial solves of one pair between two speeds, with warm starts.

    Parameters
    ----------
    model : Discretisation
        Model to solve.
    ends : (float, float)
        Speeds between which the pair's mean frequency is interpolated.
    means : (float, float)
        The pair's mean frequency at the two ends.
    count : callable
        Called once per partial solve (the caller's budget).
    """

    def __init__(
        self,
        model: Discretisation,
        ends: tuple[float, float],
        means: tuple[float, float],
        count: Callable[[], None],
    ) -> None:
        self.model, self.ends, self.means, self.count = model, ends, means, count
        self.basis: np.ndarray | None = None

    def solve(self, x: float) -> Cluster | None:
        """The two eigenvalues nearest the interpolated mean frequency at ``x``."""
        self.count()
        (a, b), (wa, wb) = self.ends, self.means
        t = 0.0 if b == a else (x - a) / (b - a)
        c = cluster(self.model, x, 1j * (wa + t * (wb - wa)), 2, start=self.basis)
        if c is None or np.any(c.values.imag <= 0.0):
            return None
        self.basis = c.basis
        return c

    def coalescence(
        self, x: float, y: float, fx: float, fy: float, width: Callable[[float], float]
    ) -> tuple[float, float] | None:
        """Bracket ``[x, y]`` of the pair's coalescence, narrower than ``width(y)``.

        ``fx`` and ``fy`` are the discriminants at the ends (opposite signs).
        """
        if not fx * fy < 0:
            return None

        def probe(m: float) -> float | None:
            c = self.solve(m)
            if c is None:
                return None
            disc = c.discriminant
            # two stable values well apart must be the opposite-signature pair (else another
            # branch came nearer the shift); close to the collision the signatures blur
            apart = -disc > (1e-3 * (1.0 + float(np.mean(np.abs(c.values))))) ** 2
            if apart and sorted(c.krein(self.model)) != [-1, 1]:
                return None
            return disc

        return _illinois(x, y, fx, fy, width, lambda y: 0.5 * width(y), probe)

    def crossing(
        self, x: float, y: float, gx: float, gy: float, tol: float
    ) -> tuple[str, float] | None:
        """Where the pair passes: ``("bubble", m)`` if it flutters there, else ``("crossing", m)``.

        ``gx``, ``gy`` are the signed gaps ``w(+) - w(-)`` at the ends (opposite
        signs).  Trial speeds stay ``0.45 tol`` inside the bracket, which
        shrinks below ``tol``.  None when a partial solve fails or finds
        another pair.
        """
        if not gx * gy < 0:
            return None
        inside: list[float] = []

        def probe(m: float) -> float | None:
            c = self.solve(m)
            if c is None:
                return None
            if c.discriminant > 0:
                inside.append(m)
                return None
            krein = c.krein(self.model)
            if krein[0] == krein[1] or 0 in krein:
                return None  # not the opposite-signature pair
            low = int(np.argmin(c.values.imag))
            return float(krein[low] * (c.values[low].imag - c.values[1 - low].imag))

        bracket = _illinois(x, y, gx, gy, lambda y: tol, lambda y: 0.45 * tol, probe)
        if inside:
            return "bubble", inside[0]
        return None if bracket is None else ("crossing", 0.5 * (bracket[0] + bracket[1]))


def _illinois(
    x: float,
    y: float,
    fx: float,
    fy: float,
    width: Callable[[float], float],
    margin: Callable[[float], float],
    probe: Callable[[float], float | None],
) -> tuple[float, float] | None:
    """Illinois regula falsi: a bracket ``[x, y]`` of a sign change narrower than ``width(y)``.

    ``probe(m)`` is the function's value at a trial speed (kept ``margin(y)``
    inside the bracket), or None to stop the search (then None is returned).
    The end kept twice in a row has its value halved (the Illinois rule).
    """
    side = 0
    while y - x > width(y):
        m = y - fy * (y - x) / (fy - fx)
        m = min(max(m, x + margin(y)), y - margin(y))
        fm = probe(m)
        if fm is None:
            return None
        if (fm > 0) == (fx > 0):
            x, fx = m, fm
            if side == -1:
                fy *= 0.5
            side = -1
        else:
            y, fy = m, fm
            if side == 1:
                fx *= 0.5
            side = 1
    return x, y
