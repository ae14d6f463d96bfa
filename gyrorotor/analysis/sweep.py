"""Speed sweeps: tracked Campbell diagrams, stability regions and veering (Sec. 2.3).

:func:`sweep` solves the eigenproblem of ``M q'' + W G q' + (K - W^2 C) q = 0``
on a grid of spin speeds and returns a :class:`SpeedSweep`:

- **Tracked branches.**  Eigenvalues are connected across speeds by
  eigenvector continuity (an M-weighted MAC and an optimal assignment,
  ``scipy.optimize.linear_sum_assignment``), with local step halving where
  the assignment is ambiguous; see :mod:`gyrorotor.analysis._spectrum`.  A branch is
  represented by its eigenvalue with ``Im >= 0`` (real and ``>= 0`` when it
  diverges).  Labels ``"1F"``, ``"1B"``, ``"2F"``, ... give the pair number
  (frequency rank at the first speed, two branches per pair) and the orbit
  (F forward, B backward) at the lowest positive speed where the branch is
  stable.  Symmetric systems keep their labels through every crossing; in
  veering regions the labels follow the continuous loci; through a flutter
  region each branch keeps its Krein signature.
- **Frames.**  ``frequencies`` are rotating-frame, ``omega = Im(lambda)``.
  ``inertial_frequencies`` are ``omega + W`` where the mode orbits forward
  and ``|omega - W|`` where it orbits backward (Chapter 4), NaN where the
  branch is unstable or its orbit is mixed (veering regions).  Forward
  branches meet ``omega_inertial = W`` at the critical speeds.
- **Stability.**  ``divergence`` and ``flutter`` are speed intervals with
  boundaries accurate to 1e-6 (:mod:`gyrorotor.analysis.regions`): critical speeds
  from :func:`gyrorotor.analysis.modes.critical_speeds` and bisected coalescences,
  plus flutter bubbles between grid points found from Krein signatures.
- **Veering.**  Closest approaches of two stable branches of equal Krein
  signature whose orbit types exchange, refined to 1e-6 in speed.
- **Cost.**  Besides the grid's full eigen-solves (with vectors), the
  refinements mostly use *partial solves* of the two eigenvalues of one
  branch pair nearest a shift (shift-invert subspace iteration on the
  ``n x n`` pencil, about a tenth of a full solve at n = 25), with full
  solves where those cannot decide; ``solves`` and ``partial_solves`` count
  them.

All quantities are nondimensional (Eq. 2.10); the plots convert to Hz and rpm
when ``params.scales`` is set.
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Literal

import numpy as np

from gyrorotor._blas import single_threaded_pool
from gyrorotor._checks import MAX_SPEED, check_count
from gyrorotor.analysis import regions as rg
from gyrorotor.analysis._sweepdetail import (
    branch_labels,
    orbit_index,
    unusual_cases,
    veering_regions,
)
from gyrorotor.analysis._tracking import grid_spectra, track
from gyrorotor.analysis.modal import inertial_frequency, shear_energy_ratio
from gyrorotor.analysis.modes import critical_speeds
from gyrorotor.model.accuracy import (
    TOL,
    ConvergenceWarning,
    advice,
    check_tol,
    eigen_error,
    knob,
    warn_unconverged,
)
from gyrorotor.model.build import as_model
from gyrorotor.model.discretisation import Discretisation, Method
from gyrorotor.model.galerkin import galerkin
from gyrorotor.model.params import BeamTipBody
from gyrorotor.model.units import speed_values, to_hz, to_rpm

__all__ = [
    "AUTO_N", "MIXED_ORBIT", "Frame", "SpeedSweep", "Unusual", "Veering", "check_speeds", "sweep",
]

Frame = Literal["rotating", "inertial"]

MIXED_ORBIT = 0.3  # |span-averaged orbit ratio| below this: mixed forward/backward orbits


@dataclass(frozen=True)
class Veering:
    """A veering region: closest approach of branches ``lower`` and ``upper``.

    Attributes
    ----------
    speed : float
        Speed of the minimum gap (to 1e-6).
    gap : float
        Minimum frequency gap ``omega_upper - omega_lower``.
    lower, upper : str
        Labels of the branches on the lower and the upper locus.

    Examples
    --------
    >>> Veering(speed=25.6, gap=0.2, lower="5F", upper="5B").upper
    '5B'
    """

    speed: float
    gap: float
    lower: str
    upper: str


@dataclass(frozen=True)
class Unusual:
    """An atypical instability (Sec. 2.3.4).

    ``kind`` is "multiple-divergence" (several branches diverge on
    ``[start, end]``), "divergence-to-flutter" or "flutter-to-divergence"
    (a direct transition with no stable gap, at ``start == end``).

    Attributes
    ----------
    kind : str
        One of the three kinds above.
    start, end : float
        Speed interval (equal for a direct transition).

    Examples
    --------
    >>> Unusual("divergence-to-flutter", 40.0, 40.0).kind
    'divergence-to-flutter'
    """

    kind: Literal["multiple-divergence", "divergence-to-flutter", "flutter-to-divergence"]
    start: float
    end: float


@dataclass(frozen=True, eq=False)
class SpeedSweep:
    """Tracked eigenvalue branches over spin speed; build with :func:`sweep`.

    Arrays have one row per speed and one column per tracked branch.

    Attributes
    ----------
    params : BeamTipBody
        The parameters (``params.scales`` gives the SI conversion).
    speeds : ndarray, shape (S,)
        Grid of nondimensional spin speeds W.
    eigenvalues : ndarray of complex, shape (S, B)
        Branch eigenvalues (``Im >= 0``; real ``>= 0`` when diverging).
    labels : tuple of str
        ``"1F"``, ``"1B"``, ... per branch (see the module docstring).
    chi : ndarray, shape (S, B)
        Shear strain energy ratio, Eq. 2.25 (Fig. 2.5).
    orbit : ndarray, shape (S, B)
        Span-averaged orbit ratio in [-1, 1]: +1 circular forward, -1 circular
        backward (:func:`gyrorotor.analysis.modal.orbit_ratio` weighted by amplitude).
    krein : ndarray of int, shape (S, B)
        Krein signature (+1, -1) of stable branches, 0 for unstable ones.
    critical_speeds : ndarray
        Critical speeds inside the grid range.
    regions : tuple of gyrorotor.analysis.regions.Region
        Pieces of constant stability state covering the grid range.
    veering : tuple of Veering
        Detected veering regions.
    unusual : tuple of Unusual
        Atypical instabilities.
    method : str
        Discretisation method.
    solves : int
        Number of full eigenvalue solutions used (grid, tracking and refinement).
    partial_solves : int
        Number of partial solves: the few eigenvalues nearest a shift, by
        shift-invert subspace iteration on the ``n x n`` pencil (about a tenth
        of a full solve each at n = 25); they refine the veering minima and the
        coalescences.
    error_estimate : float or None
        Relative error estimate of the tracked eigenvalues (at the first, the
        middle and the last speed) and of the critical speeds in range
        (:mod:`gyrorotor.model.accuracy`); None when not estimated.
    resolution : str
        The discretisation's resolution, e.g. ``"n=25"`` (the choice of
        ``n="auto"``).

    Examples
    --------
    >>> import numpy as np
    >>> from gyrorotor import ASYMMETRIC, sweep
    >>> s = sweep(ASYMMETRIC, np.arange(0.0, 3.01, 0.5), n=10, branches=4)
    >>> s.labels, s.frequencies.shape
    (('1F', '1B', '2F', '2B'), (7, 4))
    """

    params: BeamTipBody
    speeds: np.ndarray
    eigenvalues: np.ndarray
    labels: tuple[str, ...]
    chi: np.ndarray
    orbit: np.ndarray
    krein: np.ndarray
    critical_speeds: np.ndarray
    regions: tuple[rg.Region, ...]
    veering: tuple[Veering, ...]
    unusual: tuple[Unusual, ...]
    method: str
    solves: int
    error_estimate: float | None = None
    resolution: str = ""
    partial_solves: int = 0

    @property
    def frequencies(self) -> np.ndarray:
        """Rotating-frame frequencies ``Im(lambda)``, shape (S, B)."""
        return self.eigenvalues.imag

    @property
    def speeds_rpm(self) -> np.ndarray:
        """The speed grid in rev/min (needs ``params.scales``)."""
        return to_rpm(self.speeds, self.params)

    @property
    def critical_speeds_rpm(self) -> np.ndarray:
        """Critical speeds in rev/min (needs ``params.scales``)."""
        return to_rpm(self.critical_speeds, self.params)

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Rotating-frame frequencies in Hz, shape (S, B) (needs ``params.scales``)."""
        return to_hz(self.frequencies, self.params)

    @property
    def growth_rates(self) -> np.ndarray:
        """Real parts ``Re(lambda)``; positive where a branch is unstable."""
        return self.eigenvalues.real

    @property
    def stable(self) -> np.ndarray:
        """Boolean (S, B): the branch is on the imaginary axis."""
        return self.krein != 0

    @property
    def inertial_frequencies(self) -> np.ndarray:
        """Inertial-frame frequencies: ``omega + W`` (forward), ``|omega - W|`` (backward).

        The orbit type is the sign of :attr:`orbit`.  NaN where the branch is
        unstable or its orbit is mixed (``|orbit| < MIXED_ORBIT``, inside
        veering regions): there the mode has no single inertial frequency.
        At ``W = 0`` both rules give ``omega``.
        """
        w = self.frequencies
        W = self.speeds[:, None]
        out = inertial_frequency(w, W, self.orbit >= 0)
        clear = (np.abs(self.orbit) >= MIXED_ORBIT) | (W == 0)
        return np.where(self.stable & clear, out, np.nan)

    def frequencies_in(self, frame: Frame = "rotating") -> np.ndarray:
        """Frequencies in the ``"rotating"`` or ``"inertial"`` frame.

        Parameters
        ----------
        frame : {"rotating", "inertial"}
            Reference frame of the frequencies.
        """
        if frame == "rotating":
            return self.frequencies
        if frame == "inertial":
            return self.inertial_frequencies
        raise ValueError(f"frame={frame!r} is unknown; valid frames: 'rotating', 'inertial'")

    @property
    def divergence(self) -> tuple[tuple[float, float], ...]:
        """Speed intervals with at least one diverging branch."""
        return rg.intervals(self.regions, "divergence")

    @property
    def flutter(self) -> tuple[tuple[float, float], ...]:
        """Speed intervals with at least one fluttering branch."""
        return rg.intervals(self.regions, "flutter")

    def branch(self, label: str) -> int:
        """Column index of the branch called ``label``.

        Parameters
        ----------
        label : str
            Branch label such as ``"1F"``.
        """
        if label not in self.labels:
            raise ValueError(f"branch {label!r} is unknown; labels: {self.labels}")
        return self.labels.index(label)

    def plot(self, frame: Frame = "rotating", ax=None):
        """Campbell diagram (Fig. 2.2); see :func:`gyrorotor.analysis.plotting.campbell_plot`.

        Parameters
        ----------
        frame : {"rotating", "inertial"}
            Reference frame of the frequencies.
        ax : array of two Axes, optional
            Axes for the imaginary and real parts (default: a new figure).
        """
        from gyrorotor.analysis.plotting import campbell_plot

        return campbell_plot(self, frame=frame, ax=ax)

    def locus_plot(self, labels: Sequence[str] | None = None, ax=None):
        """Eigenvalue loci in the complex plane (Fig. 2.12b); see
        :func:`gyrorotor.analysis.plotting.locus_plot`.

        Parameters
        ----------
        labels : sequence of str, optional
            Branches to draw (default: all tracked).
        ax : Axes, optional
            Axes to draw on (default: a new figure).
        """
        from gyrorotor.analysis.plotting import locus_plot

        return locus_plot(self, labels=labels, ax=ax)

    def chi_plot(self, labels: Sequence[str] | None = None, ax=None):
        """Shear strain energy ratio versus speed (Fig. 2.5); see
        :func:`gyrorotor.analysis.plotting.chi_plot`.

        Parameters
        ----------
        labels : sequence of str, optional
            Branches to draw (default: all tracked).
        ax : Axes, optional
            Axes to draw on (default: a new figure).
        """
        from gyrorotor.analysis.plotting import chi_plot

        return chi_plot(self, labels=labels, ax=ax)


def check_speeds(speeds: object, name: str = "speeds") -> np.ndarray:
    """Return ``speeds`` as a float array: 1-D, >= 2 finite, strictly increasing values.

    Parameters
    ----------
    speeds : array_like
        Speeds to check.
    name : str
        Parameter name used in the error message.

    Returns
    -------
    ndarray

    Examples
    --------
    >>> check_speeds([0, 1.5]).tolist()
    [0.0, 1.5]
    >>> check_speeds([0.0, 1.0, 1.0])
    Traceback (most recent call last):
    ...
    ValueError: speeds must be strictly increasing: speeds[2]=1.0 follows speeds[1]=1.0
    """
    try:
        arr = np.asarray(speeds, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be a sequence of real numbers, got {speeds!r}") from exc
    if arr.ndim != 1 or arr.size < 2:
        raise ValueError(f"{name} must be 1-D with at least 2 values, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr[~np.isfinite(arr)][:3]}")
    big = np.flatnonzero(np.abs(arr) > MAX_SPEED)
    if big.size:
        k = int(big[0])
        raise ValueError(
            f"{name}[{k}]={float(arr[k])!r} is invalid: |speed| must be <= {MAX_SPEED:g} "
            "(W^2 times the matrix entries would come near double-precision overflow)"
        )
    step = np.diff(arr)
    if np.any(step <= 0):
        k = int(np.flatnonzero(step <= 0)[0]) + 1
        raise ValueError(
            f"{name} must be strictly increasing: {name}[{k}]={float(arr[k])!r} follows "
            f"{name}[{k - 1}]={float(arr[k - 1])!r}"
        )
    return arr


class _Progress:
    def __init__(self, total: int, progress: bool | None, desc: str) -> None:
        show = sys.stderr.isatty() if progress is None else bool(progress)
        self.bar = None
        if show:
            from tqdm.auto import tqdm

            self.bar = tqdm(total=total, desc=desc, unit="speed", leave=False)

    def __call__(self, k: int) -> None:
        if self.bar is not None:
            self.bar.update(k)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


@single_threaded_pool
def sweep(
    system: BeamTipBody | Discretisation,
    speeds: Sequence[float] | np.ndarray,
    n: int | Literal["auto"] = 25,
    method: Method = "galerkin",
    elements: int = 60,
    branches: int | None = None,
    executor: Executor | None = None,
    progress: bool | None = None,
    tol: float | None = TOL,
) -> SpeedSweep:
    """Track the eigenvalues over ``speeds`` and find the stability regions.

    Parameters
    ----------
    system : BeamTipBody or Discretisation
        Parameters (discretised with ``method``) or a ready model.
    speeds : array_like or Quantity
        Nondimensional spin speeds, strictly increasing (>= 2 values), or a
        rate quantity (``rpm(np.arange(0, 60000, 500))``) for parameters with
        scales.  The stability boundaries do not depend on the grid (refined to 1e-6).
    n : int or "auto"
        Galerkin basis functions per field (``method="galerkin"``).
        ``"auto"``: the smallest n of :data:`AUTO_N` whose tracked eigenvalues
        (at the first, middle and last speed) and critical speeds meet ``tol``.
    method : {"galerkin", "fem"}
        Discretisation used when ``system`` is a BeamTipBody.
    elements : int
        Finite elements (``method="fem"``).
    branches : int, optional
        Number of tracked branches: the lowest ``branches`` at the first speed
        (1 <= branches <= ndof; default ``min(20, ndof)``).  Stability regions
        use all eigenvalues.
    executor : concurrent.futures.Executor, optional
        Solves the grid and refines the cells in parallel (a process pool, or
        ``dask.distributed.Client.get_executor()``).  Serial when None; the
        result is the same either way.
    progress : bool, optional
        tqdm progress bar; by default only when stderr is a terminal.
    tol : float or None
        Relative tolerance of the tracked eigenvalues and the critical speeds:
        the sweep carries ``error_estimate`` and a
        :class:`~gyrorotor.model.accuracy.ConvergenceWarning` names ``n`` (or
        ``elements``, or ``mu``) when it is exceeded.  None skips the estimate
        (not allowed with ``n="auto"``).

    Returns
    -------
    SpeedSweep

    Examples
    --------
    >>> import numpy as np
    >>> from gyrorotor import ASYMMETRIC
    >>> from gyrorotor.analysis.sweep import sweep
    >>> s = sweep(ASYMMETRIC, np.arange(0.0, 3.01, 0.5), n=10, branches=4)
    >>> s.labels
    ('1F', '1B', '2F', '2B')
    >>> [(round(a, 4), round(b, 4)) for a, b in s.divergence]  # Sec. 2.3.1: 1.86, 2.2538
    [(1.86, 2.2537)]
    """
    grid = check_speeds(speed_values(speeds, system))  # floats, or rpm(...) via params.scales
    tol = check_tol(tol)
    if isinstance(n, str):
        model = _auto_model(system, grid, n, method, branches, tol)
    else:
        model = as_model(system, method=method, n=n, elements=elements)
    count = min(20, model.ndof) if branches is None else check_count("branches", branches)
    if count > model.ndof:
        raise ValueError(f"branches={branches!r} is invalid: must be <= ndof = {model.ndof}")
    if progress is not None and not isinstance(progress, bool):
        raise TypeError(f"progress must be True, False or None, got {progress!r}")
    if executor is not None and not isinstance(executor, Executor):
        raise TypeError(
            f"executor must be a concurrent.futures.Executor, got {type(executor).__name__}"
        )
    bar = _Progress(grid.size, progress, "sweep")
    try:
        spectra = grid_spectra(model, grid, executor, bar)
    finally:
        bar.close()
    cols, extra, track_partial = track(model, spectra, count)
    S = grid.size
    lam = np.empty((S, count), dtype=complex)
    chi = np.empty((S, count))
    orbit = np.empty((S, count))
    krein = np.empty((S, count), dtype=int)
    stations = np.linspace(0.0, 1.0, 41)
    rows = (model.field_rows("u1", stations), model.field_rows("u2", stations))
    for k, spec in enumerate(spectra):
        q = spec.vectors[:, cols[k]]
        lam[k] = spec.eigenvalues[cols[k]]
        chi[k] = shear_energy_ratio(model, q)
        orbit[k] = orbit_index(rows, q)
        krein[k] = spec.krein[cols[k]]
    crit = critical_speeds(model, max_speed=float(grid[-1]), tol=tol)  # warns if unresolved
    crit_error = float(crit.error_estimate)
    crit = crit.view(np.ndarray)
    crit = crit[(crit > grid[0]) & (crit < grid[-1])]
    transitions = rg.find_transitions(model, grid, spectra, crit, count, executor)
    found, refine_solves = transitions
    first = spectra[0].status
    regions = rg.pieces(float(grid[0]), float(grid[-1]), first, found)
    labels = branch_labels(grid, lam, orbit, krein != 0)
    # columns in label order: pair number, then F before B
    order = sorted(range(count), key=lambda j: (int(labels[j][:-1]), labels[j][-1] != "F"))
    lam, chi, orbit, krein = (a[:, order] for a in (lam, chi, orbit, krein))
    labels = tuple(labels[j] for j in order)
    veer, veer_solves, veer_partial = veering_regions(model, grid, lam, orbit, krein, labels)
    estimate = None
    if tol is not None:
        estimate = max(eigen_error(model, _sample(grid), count), crit_error)
        warn_unconverged(
            estimate, tol, f"sweep on [{grid[0]:g}, {grid[-1]:g}], {count} branches",
            advice(model, estimate), stacklevel=4,
        )
    return SpeedSweep(
        params=model.params,
        speeds=grid,
        eigenvalues=lam,
        labels=labels,
        chi=chi,
        orbit=orbit,
        krein=krein,
        critical_speeds=crit,
        regions=regions,
        veering=tuple(Veering(*v) for v in veer),
        unusual=tuple(Unusual(*u) for u in unusual_cases(regions, found)),
        method=model.method,
        solves=S + extra + refine_solves + veer_solves,
        partial_solves=track_partial + transitions.partial + veer_partial,
        error_estimate=estimate,
        resolution=knob(model),
    )


#: Candidate basis sizes of ``sweep(..., n="auto")``.
AUTO_N: tuple[int, ...] = (6, 8, 10, 12, 15, 18, 22, 25, 30, 35, 40, 50)


def _sample(grid: np.ndarray) -> list[float]:
    """First, middle and last speed of the grid (where the estimates are taken)."""
    return sorted({float(grid[0]), float(grid[grid.size // 2]), float(grid[-1])})


def _auto_model(
    system: object, grid: np.ndarray, n: str, method: str, branches: int | None,
    tol: float | None,
) -> Discretisation:
    """The smallest Galerkin model of :data:`AUTO_N` that meets ``tol`` (else the largest)."""
    if n != "auto":
        raise ValueError(f"n={n!r} is invalid: must be a positive integer or 'auto'")
    if method != "galerkin":
        raise ValueError(f"n='auto' needs method='galerkin', got method={method!r}")
    if not isinstance(system, BeamTipBody):
        raise TypeError(f"n='auto' needs a BeamTipBody, got {type(system).__name__}")
    if tol is None:
        raise ValueError("n='auto' needs a tolerance: tol must not be None")
    model = None
    for size in AUTO_N:
        model = galerkin(system, n=size)
        count = min(20, model.ndof) if branches is None else check_count("branches", branches)
        if count > model.ndof:
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            crit = critical_speeds(model, max_speed=float(grid[-1]), tol=tol)
        if crit.error_estimate <= tol and eigen_error(model, _sample(grid), count) <= tol:
            return model
    return model
