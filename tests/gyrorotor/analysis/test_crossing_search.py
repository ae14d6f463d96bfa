"""Crossings of opposite-signature branches localised by regula falsi; work budget (issue 14)."""

import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from gyrorotor import ASYMMETRIC, SYMMETRIC, critical_speeds
from gyrorotor.analysis import regions as rg
from gyrorotor.analysis._spectrum import solve
from gyrorotor.analysis.stability import stability_regions
from gyrorotor.model.accuracy import ConvergenceWarning
from gyrorotor.model.galerkin import galerkin


@pytest.mark.parametrize(
    "sx, sy, expected",
    [
        ((1, -1, 1), (-1, 1, 1), 0),  # branches 0 and 1 cross
        ((1, 1, -1), (1, -1, 1), 1),
        ((1, -1, 1), (1, -1, 1, 1), -4),  # branch 3 enters below the frequency cut
        ((1, -1, 1, -1), (1, -1, 1), -4),  # ... or leaves
        ((1, 1), (1, 1), None),
        ((1, -1, 1), (-1, 1, -1), None),  # several events: no single pair
        ((1, 1, -1), (-1, 1, 1), None),
        ((1,), (1, -1, 1), None),
    ],
)
def test_swapped_pair(sx, sy, expected):
    assert rg._swapped_pair(sx, sy) == expected


def _cells(model, grid, count=20):
    crit = critical_speeds(model, max_speed=float(grid[-1]) + 1.0, tol=None)
    spectra = [solve(model, float(w)) for w in grid]
    for k in range(grid.size - 1):
        a, b = spectra[k], spectra[k + 1]
        fmax = rg._cut(a, b, count)
        (qa, wa), (qb, wb) = rg._ordered(a, fmax), rg._ordered(b, fmax)
        inside = any(grid[k] < c < grid[k + 1] for c in crit)
        if qa != qb and a.status == b.status and not inside:
            cell = rg.Cell(float(grid[k]), float(grid[k + 1]), a.status, b.status, (), True, fmax)
            yield cell, (qa, qb), (wa, wb)


def test_a_crossing_without_coalescence_costs_a_few_solves():
    # the symmetric rotor's forward and backward branches (opposite signatures) cross
    # without coalescing: halving to BUBBLE_TOL cost about 28 solves per crossing
    model = galerkin(SYMMETRIC, n=8)
    single = 0
    for cell, seqs, freqs in _cells(model, np.arange(0.0, 200.0 + 1e-9, 10.0)):
        found, solves, exhausted, events = rg.refine_cell(model, cell, seqs, freqs)
        assert found == [] and not exhausted and events >= 1
        assert solves <= 5 * events
        if rg._swapped_pair(*seqs) is not None:
            single += 1
            assert solves <= 5
        # the same answer without the end frequencies (first step a bisection)
        assert rg.refine_cell(model, cell, seqs)[0] == []
    assert single >= 3


def test_branch_leaving_the_frequency_cut_costs_a_few_solves():
    model = galerkin(ASYMMETRIC, n=8)
    cut = [c for c in _cells(model, np.arange(750.0, 800.0 + 1e-9, 10.0))
           if (rg._swapped_pair(*c[1]) or 0) < 0]
    assert cut
    for cell, seqs, freqs in cut:
        found, solves, _, _ = rg.refine_cell(model, cell, seqs, freqs)
        assert found == [] and solves <= 5


def test_crossing_that_coalesces_is_still_found():
    # a swapped pair that collides (Krein collision): the bubble between 20 and 30
    model = galerkin(ASYMMETRIC, n=8)
    cell, seqs, freqs = next(_cells(model, np.array([20.0, 30.0])))
    found, solves, _, events = rg.refine_cell(model, cell, seqs, freqs)
    assert [t.after.flutter for t in found] == [1, 0] and events == 2
    for t, inside in zip(found, (True, False), strict=True):
        lam = model.eigenvalues(t.speed + 1e-6)
        assert (lam.real.max() > 1e-6) == inside


@pytest.fixture
def small_budget(monkeypatch):
    monkeypatch.setattr(rg, "BUDGET", 40)
    monkeypatch.setattr(rg, "PER_EVENT", 10)


@pytest.mark.parametrize("per_cell, events, refined", [(30, 0, 2), (30, 3, 14), (5, 0, 9)])
def test_search_wide_budget_is_linear_in_the_events(monkeypatch, per_cell, events, refined):
    # every cell "costs" per_cell solves and "finds" events: cells are refined while the
    # solves so far stay within BUDGET + PER_EVENT * events so far
    monkeypatch.setattr(rg, "BUDGET", 40)
    monkeypatch.setattr(rg, "PER_EVENT", 10)
    calls = []

    def fake(model, cell, seqs, freqs=None):
        calls.append(cell.start)
        return [], per_cell, False, events

    monkeypatch.setattr(rg, "refine_cell", fake)
    model = galerkin(SYMMETRIC, n=4)
    grid = np.arange(0.0, 15.0, 1.0)
    spectra = [solve(model, float(w)) for w in grid]
    crit = grid[:-1] + 0.5  # a critical speed in every cell: all 14 are refined
    if refined < 14:
        with pytest.warns(ConvergenceWarning, match=rf"incomplete in {14 - refined} speed"):
            _, solves = rg.find_transitions(model, grid, spectra, crit, 4)
    else:
        _, solves = rg.find_transitions(model, grid, spectra, crit, 4)
    assert len(calls) == refined and solves == per_cell * refined
    calls.clear()
    with ThreadPoolExecutor(2) as ex, warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        _, pooled = rg.find_transitions(model, grid, spectra, crit, 4, ex)
    assert pooled == solves  # the same cells are kept (the others are discarded)


def test_small_budget_gives_the_same_partial_result_serial_and_pooled(monkeypatch):
    monkeypatch.setattr(rg, "BUDGET", 40)
    monkeypatch.setattr(rg, "PER_EVENT", 10)
    model = galerkin(ASYMMETRIC, n=8)
    grid = np.arange(0.0, 300.0 + 1e-9, 10.0)
    with pytest.warns(ConvergenceWarning, match=r"incomplete in \d+ speed cell.*PER_EVENT=10"):
        serial = stability_regions(model, grid, tol=None)
    with ThreadPoolExecutor(2) as ex, warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        pooled = stability_regions(model, grid, tol=None, executor=ex)
    assert pooled.regions == serial.regions and pooled.solves == serial.solves
    monkeypatch.undo()
    assert serial.solves < stability_regions(model, grid, tol=None).solves
