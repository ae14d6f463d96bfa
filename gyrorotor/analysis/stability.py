"""Stability regions and parameter stability maps (Sec. 2.3.4, Figs. 2.10 and 2.11).

:func:`stability_regions` gives the divergence and flutter intervals of one
system over a speed range, with boundaries accurate to 1e-6 (critical speeds
from :func:`gyrorotor.analysis.modes.critical_speeds`, coalescences bisected, hidden
flutter bubbles found from Krein signatures; see :mod:`gyrorotor.analysis.regions`).
:func:`stability_map` repeats it while one parameter varies and returns a
:class:`StabilityMap` with the critical speed curves.
"""

from __future__ import annotations

import os
import sys
import warnings
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, replace
from typing import Literal, get_args

import numpy as np

from gyrorotor._blas import pin_worker_blas, single_threaded_pool
from gyrorotor._checks import check_count
from gyrorotor.analysis import regions as rg
from gyrorotor.analysis._sweepdetail import unusual_cases
from gyrorotor.analysis._tracking import grid_spectra
from gyrorotor.analysis.modes import critical_speeds
from gyrorotor.analysis.sweep import Unusual, check_speeds
from gyrorotor.model.accuracy import (
    TOL,
    ConvergenceWarning,
    check_tol,
    eigen_error,
    knob,
    warn_unconverged,
)
from gyrorotor.model.build import as_model, discretise
from gyrorotor.model.discretisation import Discretisation, Method
from gyrorotor.model.params import BeamTipBody, PhysicalityWarning
from gyrorotor.model.units import speed_values

__all__ = [
    "CHUNKS_PER_WORKER",
    "PARAMETERS",
    "Parameter",
    "StabilityMap",
    "StabilityRegions",
    "stability_map",
    "stability_regions",
    "value_blocks",
]

Parameter = Literal["alpha", "kappa", "mu", "eta", "d", "nu11", "nu22"]
PARAMETERS: tuple[str, ...] = get_args(Parameter)


@dataclass(frozen=True)
class StabilityRegions:
    """Stability of one system over a speed range; build with :func:`stability_regions`.

    Attributes
    ----------
    speeds : tuple of float
        ``(first, last)`` speed of the range.
    critical_speeds : ndarray
        Critical speeds inside the range.
    regions : tuple of gyrorotor.analysis.regions.Region
        Pieces of constant state (diverging and fluttering branch counts).
    unusual : tuple of Unusual
        Several branches diverging at once; direct divergence/flutter transitions.
    solves : int
        Full eigen-solves used.
    partial_solves : int
        Partial solves of the refinement (two eigenvalues near a shift; see
        :class:`gyrorotor.analysis.sweep.SpeedSweep`).
    error_estimate : float or None
        Relative error estimate of the eigenvalues (at the ends of the range)
        and of the critical speeds (:mod:`gyrorotor.model.accuracy`); None
        when not estimated.
    knob : str
        The resolution parameter, e.g. ``"n=25"``.

    Examples
    --------
    >>> from gyrorotor import ASYMMETRIC, stability_regions
    >>> r = stability_regions(ASYMMETRIC, [0.0, 1.5, 3.0], n=10)
    >>> [(round(a, 4), round(b, 4)) for a, b in r.divergence]  # Sec. 2.3.1: 1.86, 2.2538
    [(1.86, 2.2537)]
    """

    speeds: tuple[float, float]
    critical_speeds: np.ndarray
    regions: tuple[rg.Region, ...]
    unusual: tuple[Unusual, ...]
    solves: int
    error_estimate: float | None = None
    knob: str = ""
    partial_solves: int = 0

    @property
    def divergence(self) -> tuple[tuple[float, float], ...]:
        """Speed intervals with a diverging branch."""
        return rg.intervals(self.regions, "divergence")

    @property
    def flutter(self) -> tuple[tuple[float, float], ...]:
        """Speed intervals with a fluttering branch."""
        return rg.intervals(self.regions, "flutter")

    def plot(self, ax=None):
        """Intervals along the speed axis; see :func:`gyrorotor.analysis.plotting.regions_plot`.

        Parameters
        ----------
        ax : Axes, optional
            Axes to draw on (default: a new figure).
        """
        from gyrorotor.analysis.plotting import regions_plot

        return regions_plot(self, ax=ax)


def _regions(
    model: Discretisation,
    grid: np.ndarray,
    count: int,
    executor: Executor | None,
    tol: float | None = TOL,
) -> StabilityRegions:
    spectra = grid_spectra(model, grid, executor, lambda k: None)
    with warnings.catch_warnings(record=True) as caught:  # reported once, by the caller
        warnings.simplefilter("always", ConvergenceWarning)
        crit = critical_speeds(model, max_speed=float(grid[-1]), tol=tol)
    crit = crit[(crit > grid[0]) & (crit < grid[-1])]
    transitions = rg.find_transitions(model, grid, spectra, crit, count, executor)
    found, solves = transitions
    regions = rg.pieces(float(grid[0]), float(grid[-1]), spectra[0].status, found)
    estimate = None
    if tol is not None:
        sample = (float(grid[0]), float(grid[-1]))
        estimate = max(eigen_error(model, sample, count), float(crit.error_estimate))
        if caught and not np.isfinite(crit.error_estimate):
            estimate = float("inf")
    return StabilityRegions(
        speeds=(float(grid[0]), float(grid[-1])),
        critical_speeds=crit.view(np.ndarray),
        regions=regions,
        unusual=tuple(Unusual(*u) for u in unusual_cases(regions, found)),
        solves=grid.size + solves,
        partial_solves=transitions.partial,
        error_estimate=estimate,
        knob=knob(model),
    )


@single_threaded_pool
def stability_regions(
    system: BeamTipBody | Discretisation,
    speeds: Sequence[float] | np.ndarray,
    n: int = 25,
    method: Method = "galerkin",
    elements: int = 60,
    branches: int = 20,
    executor: Executor | None = None,
    tol: float | None = TOL,
) -> StabilityRegions:
    """Divergence and flutter intervals over ``speeds``, boundaries to 1e-6.

    Parameters
    ----------
    system : BeamTipBody or Discretisation
        Parameters (discretised with ``method``) or a ready model.
    speeds : array_like
        Strictly increasing grid of nondimensional speeds (or a rate quantity,
        ``rpm(...)``, for parameters with scales); the grid only
        seeds the search (a coarse grid finds what a fine one finds).
    n : int
        Galerkin basis functions per field.
    method : {"galerkin", "fem"}
        Discretisation used when ``system`` is a BeamTipBody.
    elements : int
        Finite elements (``method="fem"``).
    branches : int
        Lowest branches whose Krein signatures are compared to find flutter
        bubbles between grid points.
    executor : concurrent.futures.Executor, optional
        Parallel grid solves and cell refinement; serial when None.
    tol : float or None
        Relative tolerance of the eigenvalues and critical speeds
        (``error_estimate``; a :class:`~gyrorotor.model.accuracy.ConvergenceWarning`
        names ``n`` or ``elements`` beyond it).  None skips the estimate.

    Returns
    -------
    StabilityRegions

    Examples
    --------
    >>> from gyrorotor import ASYMMETRIC
    >>> from gyrorotor.analysis.stability import stability_regions
    >>> r = stability_regions(ASYMMETRIC, [30.0, 35.0, 40.0, 45.0])
    >>> [(round(a, 4), round(b, 4)) for a, b in r.divergence]  # Sec. 2.3.1
    [(36.8033, 41.8149)]
    """
    grid = check_speeds(speed_values(speeds, system))  # floats, or rpm(...) via scales
    model = as_model(system, method=method, n=n, elements=elements)
    count = min(check_count("branches", branches), model.ndof)
    if executor is not None and not isinstance(executor, Executor):
        raise TypeError(
            f"executor must be a concurrent.futures.Executor, got {type(executor).__name__}"
        )
    tol = check_tol(tol)
    out = _regions(model, grid, count, executor, tol)
    _warn(out.error_estimate, tol, f"stability regions on [{grid[0]:g}, {grid[-1]:g}]",
          out.knob)
    return out


def _warn(estimate: float | None, tol: float | None, what: str, knob_value: str) -> None:
    if estimate is not None:
        name = knob_value.split("=")[0]
        warn_unconverged(estimate, tol, what, f"increase {name} (now {knob_value})", 5)


@dataclass(frozen=True, eq=False)
class StabilityMap:
    """Stability regions while one parameter varies (Figs. 2.10, 2.11).

    Attributes
    ----------
    params : BeamTipBody
        The base parameters.
    parameter : str
        The varied parameter (one of :data:`PARAMETERS`).
    values : ndarray, shape (P,)
        Its values.
    speeds : ndarray
        The speed grid that seeded each search.
    results : tuple of StabilityRegions
        One per value.
    method : str
        Discretisation method.

    Examples
    --------
    >>> from gyrorotor import ASYMMETRIC, stability_map
    >>> m = stability_map(ASYMMETRIC, "alpha", [1.486, 2.0], [0.0, 1.0, 2.0, 3.0], n=10)
    >>> [round(d[0][1], 4) for d in m.divergence]  # upper end of the first divergence
    [2.2537, 2.5944]
    """

    params: BeamTipBody
    parameter: str
    values: np.ndarray
    speeds: np.ndarray
    results: tuple[StabilityRegions, ...]
    method: str

    @property
    def divergence(self) -> tuple[tuple[tuple[float, float], ...], ...]:
        """Divergence intervals for each value."""
        return tuple(r.divergence for r in self.results)

    @property
    def flutter(self) -> tuple[tuple[tuple[float, float], ...], ...]:
        """Flutter intervals for each value."""
        return tuple(r.flutter for r in self.results)

    @property
    def critical_speeds(self) -> np.ndarray:
        """Critical speed curves, shape (P, K), NaN-padded; column k is the k-th lowest."""
        width = max((r.critical_speeds.size for r in self.results), default=0)
        out = np.full((self.values.size, width), np.nan)
        for i, r in enumerate(self.results):
            out[i, : r.critical_speeds.size] = r.critical_speeds
        return out

    def plot(self, ax=None):
        """Critical speeds and instability markers (Fig. 2.10); see
        :func:`gyrorotor.analysis.plotting.stability_map_plot`.

        Parameters
        ----------
        ax : Axes, optional
            Axes to draw on (default: a new figure).
        """
        from gyrorotor.analysis.plotting import stability_map_plot

        return stability_map_plot(self, ax=ax)


def _one_value(
    params: BeamTipBody,
    parameter: str,
    value: float,
    grid: np.ndarray,
    method: str,
    n: int,
    elements: int,
    count: int,
    tol: float | None = TOL,
) -> StabilityRegions:
    pin_worker_blas()
    with warnings.catch_warnings():  # the caller validated (and warned about) every value
        warnings.simplefilter("ignore", PhysicalityWarning)
        varied = replace(params, **{parameter: value})
    try:
        model = discretise(varied, method=method, n=n, elements=elements)
        return _regions(model, grid, min(count, model.ndof), None, tol)
    except ValueError as exc:  # name the map value that failed
        raise ValueError(f"stability_map at {parameter}={value!r}: {exc}") from None


CHUNKS_PER_WORKER = 3  # contiguous blocks of map values per pool worker


def _values_block(
    params: BeamTipBody,
    parameter: str,
    values: tuple[float, ...],
    *args,
) -> list[StabilityRegions]:
    """One pool task: the regions of a contiguous block of map values, in order."""
    return [_one_value(params, parameter, v, *args) for v in values]


def _workers(executor: Executor) -> int:
    """Worker count of ``executor`` (its ``_max_workers``, else the CPU count)."""
    count = getattr(executor, "_max_workers", None)
    if not isinstance(count, int) or count < 1:
        count = os.cpu_count() or 1
    return count


def value_blocks(values: np.ndarray, workers: int) -> list[tuple[float, ...]]:
    """Split map ``values`` into contiguous blocks, ``CHUNKS_PER_WORKER`` per worker.

    One task per value pays the pool's per-task cost (pickling the
    parameters and the result, a round trip to the worker) once per value; a
    single block per worker leaves one worker idle while the other finishes
    a slow block.  A few contiguous blocks per worker balance the load and
    keep the values of a task next to each other.  The blocks differ in size
    by at most one value.

    Parameters
    ----------
    values : ndarray
        Map values, in order.
    workers : int
        Pool workers.

    Returns
    -------
    list of tuple of float
        The blocks, in order; concatenated they are ``values``.

    Examples
    --------
    >>> import numpy as np
    >>> value_blocks(np.arange(8.0), 2)
    [(0.0, 1.0), (2.0, 3.0), (4.0,), (5.0,), (6.0,), (7.0,)]
    """
    blocks = min(values.size, CHUNKS_PER_WORKER * max(1, int(workers)))
    return [tuple(float(v) for v in b) for b in np.array_split(values, blocks)]


@single_threaded_pool
def stability_map(
    system: BeamTipBody,
    parameter: Parameter,
    values: Sequence[float] | np.ndarray,
    speeds: Sequence[float] | np.ndarray,
    n: int = 25,
    method: Method = "galerkin",
    elements: int = 60,
    branches: int = 20,
    executor: Executor | None = None,
    progress: bool | None = None,
    tol: float | None = TOL,
) -> StabilityMap:
    """Critical speeds and divergence/flutter intervals versus one parameter.

    Parameters
    ----------
    system : BeamTipBody
        Base parameters (the others stay fixed).
    parameter : {"alpha", "kappa", "mu", "eta", "d", "nu11", "nu22"}
        The varied parameter.
    values : array_like
        Its values (each must give valid parameters).
    speeds : array_like
        Strictly increasing grid of nondimensional speeds seeding the search
        (or a rate quantity, ``rpm(...)``, for parameters with scales).
    n : int
        Galerkin basis functions per field.
    method : {"galerkin", "fem"}
        Discretisation.
    elements : int
        Finite elements (``method="fem"``).
    branches : int
        Branches compared for hidden flutter bubbles (see :func:`stability_regions`).
    executor : concurrent.futures.Executor, optional
        Runs the values in parallel, in contiguous blocks (:func:`value_blocks`,
        ``CHUNKS_PER_WORKER`` per worker); the result does not depend on it.
    progress : bool, optional
        tqdm progress bar over the values; by default only on a terminal.
    tol : float or None
        Relative tolerance of the eigenvalues and critical speeds
        (``error_estimate``; a :class:`~gyrorotor.model.accuracy.ConvergenceWarning`
        names ``n`` or ``elements`` beyond it, once for the worst value).  None skips the estimate.

    Returns
    -------
    StabilityMap

    Examples
    --------
    >>> from gyrorotor import ASYMMETRIC
    >>> from gyrorotor.analysis.stability import stability_map
    >>> m = stability_map(ASYMMETRIC, "alpha", [1.486, 2.0], [0.0, 1.0, 2.0, 3.0], n=10)
    >>> round(m.divergence[0][0][1], 4)  # Sec. 2.3.1: 2.2538
    2.2537
    """
    if not isinstance(system, BeamTipBody):
        raise TypeError(f"system must be a BeamTipBody, got {type(system).__name__}")
    if parameter not in PARAMETERS:
        raise ValueError(f"parameter={parameter!r} is unknown; valid parameters: {PARAMETERS}")
    vals = np.asarray(values, dtype=float)
    if vals.ndim != 1 or vals.size < 1:
        raise ValueError(f"values must be 1-D with at least one value, got shape {vals.shape}")
    grid = check_speeds(speed_values(speeds, system))  # floats, or rpm(...) via scales
    n = check_count("n", n)
    elements = check_count("elements", elements)
    count = check_count("branches", branches)
    if method not in ("galerkin", "fem"):
        raise ValueError(f"method={method!r} is unknown; valid methods: 'galerkin', 'fem'")
    if executor is not None and not isinstance(executor, Executor):
        raise TypeError(
            f"executor must be a concurrent.futures.Executor, got {type(executor).__name__}"
        )
    if progress is not None and not isinstance(progress, bool):
        raise TypeError(f"progress must be True, False or None, got {progress!r}")
    for v in vals:  # validate every value before any work
        replace(system, **{parameter: float(v)})
    show = sys.stderr.isatty() if progress is None else bool(progress)
    bar = None
    if show:
        from tqdm.auto import tqdm

        bar = tqdm(total=vals.size, desc=f"stability map ({parameter})", leave=False)
    tol = check_tol(tol)
    args = (grid, method, n, elements, count, tol)
    results = []
    try:
        if executor is None:
            for v in vals:
                results.append(_one_value(system, parameter, float(v), *args))
                if bar is not None:
                    bar.update(1)
        else:
            futures = [
                executor.submit(_values_block, system, parameter, block, *args)
                for block in value_blocks(vals, _workers(executor))
            ]
            for f in futures:
                block_results = f.result()
                results += block_results
                if bar is not None:
                    bar.update(len(block_results))
    finally:
        if bar is not None:
            bar.close()
    estimates = [r.error_estimate for r in results if r.error_estimate is not None]
    if estimates:
        worst = int(np.argmax(estimates))
        _warn(estimates[worst], tol,
              f"stability map, worst at {parameter}={float(vals[worst])!r}", results[worst].knob)
    return StabilityMap(system, parameter, vals, grid, tuple(results), method)
