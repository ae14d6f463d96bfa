"""Branch switching at a period doubling onto the period-doubled (subharmonic) branch.

At the period-doubling point the primary orbit, written over two forcing
periods (``k = 2``, ``4H + 1`` samples, exact: ``lam2(s) = lam1(2 s)``), makes
the ``k = 2`` harmonic-balance Jacobian singular; its null vector ``v`` is the
critical Floquet eigenfunction, antiperiodic over one forcing period.  Every
orbit of the primary branch is T-periodic, so its distance from the point has
zero projection on ``v`` (the discrete product is exact); the constraint
``v . (lam - lam*) = eps`` with the parameter free therefore selects the
period-doubled branch only.  Continuation starts there, away from the
point, and stops when the orbit is T-periodic again (it rejoins the primary
branch) or leaves the range.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from membrane.periodic.harmonic import harmonic_system

__all__ = ["double"]


def double(samples: np.ndarray) -> np.ndarray:
    """Samples of ``lam(2 s)`` on ``2N - 1`` nodes: one orbit of period T over two periods.

    Parameters
    ----------
    samples : numpy.ndarray
        ``N = 2H + 1`` samples of a T-periodic orbit.

    Returns
    -------
    numpy.ndarray
        ``4H + 1`` samples over ``2T`` (exact: the degree is 2H).

    Examples
    --------
    >>> s = 2 * np.pi * np.arange(5) / 5
    >>> s2 = 2 * np.pi * np.arange(9) / 9
    >>> bool(np.allclose(double(np.cos(s)), np.cos(2 * s2)))
    True
    """
    n = samples.size
    c = np.fft.rfft(samples) / n
    n2 = 2 * n - 1
    s2 = 2 * np.pi * np.arange(n2) / n2
    k = np.arange(c.size)
    vals = np.real(np.exp(1j * 2 * np.outer(s2, k)) @ (c * np.where(k == 0, 1.0, 2.0)))
    return vals


def _antiperiodic_part(lam: np.ndarray) -> float:
    """Size of the odd harmonics (over 2T) of a period-2T orbit: 0 when it is T-periodic."""
    c = np.fft.rfft(lam) / lam.size
    return float(np.sum(2 * np.abs(c[1::2])))


def switch_branch(branch, point, points: int, floquet: str, run_branch, index: dict,
                  names: dict, max_harmonics: int):
    """The period-doubled branch from ``point`` of ``branch`` (see the module docstring).

    ``run_branch``, ``index`` and ``names`` come from :mod:`membrane.periodic.branch`
    (passed in: that module imports this one)."""
    _INDEX, _Q = index, names

    mem, wf = branch.membrane, branch.waveform
    h1 = (point.samples.size - 1) // 2
    sys2 = harmonic_system(mem, wf.cos, wf.sin, 2 * h1, 2)
    lam_star = double(point.samples)
    i_q = _INDEX[branch.parameter]
    q = np.array([branch.base_omega, wf.dc, wf.ac], dtype=float)
    q[i_q] = point.value
    _, jac = sys2.jacobian(lam_star, q)
    _, _, vt = np.linalg.svd(np.asarray(jac, dtype=float))
    v = vt[-1]
    fn = sys2.continuation_function(_Q[branch.parameter], q)
    scale = max(point.amplitude, 1e-3)
    n = sys2.n
    x, p = ca.SX.sym("x", n), ca.SX.sym("p")
    r = fn(x, p)
    jf = ca.Function("augmented", [x, p], [r, ca.jacobian(r, ca.vertcat(x, p))])
    lo, hi = float(branch.values.min()), float(branch.values.max())
    for eps in (0.3, 0.1, 0.03, 0.01, 0.003):
        y = _constrained(jf, v, lam_star, eps * scale * np.sqrt(n), point.value)
        if y is None or _antiperiodic_part(y[:-1]) < 1e-6:
            continue
        floor = 1e-3 * _antiperiodic_part(y[:-1])

        def back_on_primary(x: np.ndarray, p: float, floor: float = floor) -> bool:
            return _antiperiodic_part(x) < floor

        # near the point F_x is nearly singular on the new branch too (its tangent is
        # nearly v): start on the hyperplane normal to (v, 0), oriented away from the
        # primary branch (increasing v . (lam - lam*))
        try:
            return run_branch(mem, wf, branch.base_omega if branch.parameter != "omega"
                              else float(y[-1]), branch.parameter, y[:-1], float(y[-1]),
                              (lo, hi), 1, points, floquet, 2, stop=back_on_primary,
                              max_harmonics=max_harmonics, tangent=np.append(v, 0.0))
        except ValueError:
            continue
    raise ValueError(f"period_doubled: no period-doubled orbit found near "
                     f"{branch.parameter}={point.value:.6g}")


def _constrained(jf, v: np.ndarray, lam_star: np.ndarray, target: float,
                 p0: float) -> np.ndarray | None:
    """Newton on ``F(lam, p) = 0, v . (lam - lam*) = target``."""
    y = np.concatenate([lam_star + target * v, [p0]])
    for _ in range(40):
        res, jj = jf(y[:-1], y[-1])
        res = np.concatenate([np.asarray(res).ravel(), [v @ (y[:-1] - lam_star) - target]])
        jj = np.vstack([np.asarray(jj), np.concatenate([v, [0.0]])])
        try:
            dy = np.linalg.solve(jj, res)
        except np.linalg.LinAlgError:
            return None
        y = y - dy
        if not np.all(np.isfinite(y)) or np.any(y[:-1] <= 0):
            return None
        if np.linalg.norm(dy) < 1e-11 * (1 + np.linalg.norm(y)):
            return y
    return None
