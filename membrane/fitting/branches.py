"""Fitting the Maxwell branches of a viscoelastic material to relaxation or creep data.

Two data kinds, both for the equibiaxial membrane of
:mod:`membrane.materials.viscoelastic`:

- **relaxation**: the virgin material (``xi_b = 1``) is stretched at ``t = 0``
  to ``lam`` and held; the data are the equibiaxial nominal stress over mu,
  ``s(t) = du_eq/dlam + sum_b m_b (d/dlam) u_b(lam/xi_b(t))`` (half of it per
  direction, as :meth:`Material.stresses`).  At fixed ``lam`` each branch's
  evolution is ``dxi/dt = g_b(lam, xi)/tau_b``, so ``xi_b(t) = Xi_b(t/tau_b)``:
  one reference solution per branch (CVODES, once) serves every ``tau_b``.
- **creep**: a membrane at rest, relaxed at the pre-stretch, under a voltage
  step; the data are the stretch ``lam(t)``, each evaluation one
  :func:`membrane.actuator.simulate.simulate` run.

The equilibrium network is kept (fit it to the long-term data with
:func:`membrane.fitting.fit.fit`); the branch moduli ``m_b`` and times ``tau_b``
are fitted in log space by scipy's trust-region least squares, starting from the
template's values.  Standard errors come from the Jacobian at the solution,
``s^2 (J^T J)^-1`` with ``s^2 = SSR/(n - p)``, by the delta method.  Times in
seconds (a ``seconds(...)`` array) give relaxation times in seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np
from scipy.optimize import least_squares

from gyromembrane.units import is_quantity, nondimensional, seconds
from membrane._checks import real
from membrane.materials.viscoelastic import MaxwellBranch, ViscoelasticMaterial

__all__ = ["BranchFit", "branch_fit_plot", "fit_creep", "fit_relaxation", "relaxation_stress"]


@dataclass(frozen=True, eq=False)
class BranchFit:
    """Fitted Maxwell branches, their standard errors and the residuals.

    Attributes
    ----------
    material : ViscoelasticMaterial
        New material with the fitted branches (the template is untouched).
    kind : str
        ``"relaxation"`` or ``"creep"``.
    time : ndarray
        Data times (s if the data were in seconds, else nondimensional).
    data, model : ndarray
        Measured and fitted stress (relaxation) or stretch (creep).
    moduli, times : ndarray
        Fitted ``m_b = mu_b / mu`` and ``tau_b`` (in the unit of :attr:`time`).
    moduli_stderr, times_stderr : ndarray
        Their standard errors.
    solver : dict
        scipy's status, message, evaluations and success.

    Examples
    --------
    >>> import numpy as np, membrane as m
    >>> v = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
    ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
    >>> t = np.linspace(0.0, 10.0, 21)
    >>> f = m.fit_relaxation(v, t, m.relaxation_stress(v, t, 1.4), 1.4)
    >>> f.kind, bool(f.rms < 1e-9)
    ('relaxation', True)
    """

    material: ViscoelasticMaterial
    kind: str
    time: np.ndarray
    data: np.ndarray
    model: np.ndarray
    moduli: np.ndarray
    times: np.ndarray
    moduli_stderr: np.ndarray
    times_stderr: np.ndarray
    solver: dict = field(repr=False)

    @property
    def residuals(self) -> np.ndarray:
        """Model minus data."""
        return self.model - self.data

    @property
    def rms(self) -> float:
        """Root-mean-square residual."""
        return float(np.sqrt(np.mean(self.residuals**2)))

    @property
    def success(self) -> bool:
        """Whether the solver reported convergence."""
        return bool(self.solver.get("success", False))

    def plot(self, ax: Any = None) -> Any:
        """Data and fitted curve versus time; see :func:`branch_fit_plot`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in (a new figure if None).

        Returns
        -------
        matplotlib.axes.Axes

        Examples
        --------
        >>> ax = fit.plot()  # doctest: +SKIP
        """
        return branch_fit_plot(self, ax=ax)


def _template(material: Any) -> ViscoelasticMaterial:
    if not isinstance(material, ViscoelasticMaterial) or not material.n_branches:
        raise TypeError(f"material must be a ViscoelasticMaterial with at least one branch "
                        f"(the template: branch materials and starting values), got "
                        f"{material!r}")
    return material


def _time_data(time: Any, data: Any, what: str) -> tuple[np.ndarray, np.ndarray, bool]:
    physical = is_quantity(time)
    t = np.asarray(nondimensional(time, "time", 1.0, "time") if physical else time, dtype=float)
    y = np.asarray(data, dtype=float)
    if t.ndim != 1 or t.size < 2 or y.shape != t.shape:
        raise ValueError(f"time and {what} must be 1-D arrays of the same length >= 2, got "
                         f"shapes {t.shape} and {y.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        raise ValueError(f"time and {what} must be finite")
    if not (t[0] >= 0 and np.all(np.diff(t) > 0)):
        raise ValueError("time must be non-negative and strictly increasing")
    return t, y, physical


def _times_in(template: ViscoelasticMaterial, physical: bool) -> np.ndarray:
    out = []
    for b in template.branches:
        if is_quantity(b.time) != physical:
            raise ValueError("the template's relaxation times must be in the data's time unit "
                             "(seconds(...) for times in seconds, plain numbers otherwise)")
        out.append(nondimensional(b.time, "time", 1.0, "tau") if physical else b.time)
    return np.asarray(out, dtype=float)


def _result(template, kind, t, y, model_fn, sol, physical) -> BranchFit:
    n = template.n_branches
    p = sol.x
    moduli, times = np.exp(p[:n]), np.exp(p[n:])
    dof = max(y.size - p.size, 1)
    s2 = float(np.sum(sol.fun**2)) / dof
    try:
        cov = s2 * np.linalg.inv(sol.jac.T @ sol.jac)
        se = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    except np.linalg.LinAlgError:
        se = np.full(p.size, np.inf)
    branches = [MaxwellBranch(b.material, float(g), seconds(float(tau)) if physical else
                              float(tau))
                for b, g, tau in zip(template.branches, moduli, times, strict=True)]
    material = ViscoelasticMaterial(equilibrium=template.equilibrium, branches=branches,
                                    strict=template.strict)
    return BranchFit(material=material, kind=kind, time=t, data=y, model=model_fn(p),
                     moduli=moduli, times=times, moduli_stderr=moduli * se[:n],
                     times_stderr=times * se[n:],
                     solver={"success": bool(sol.success), "status": int(sol.status),
                             "message": str(sol.message), "nfev": int(sol.nfev)})


def _solve(fun, p0: np.ndarray, diff_step: float | None = None):
    return least_squares(fun, p0, method="trf", x_scale=1.0, xtol=1e-12, ftol=1e-12,
                         gtol=1e-12, max_nfev=200 * p0.size, diff_step=diff_step)


def fit_relaxation(material: ViscoelasticMaterial, time: Any, stress: Any,
                   stretch: float) -> BranchFit:
    """Fit branch moduli and times to an equibiaxial stress-relaxation test.

    Parameters
    ----------
    material : ViscoelasticMaterial
        Template: the equilibrium network (kept), the branch materials and the
        starting moduli and times.
    time : array_like or Quantity
        Times after the step (nondimensional, or ``seconds(...)``), strictly increasing.
    stress : array_like
        Equibiaxial nominal stress over mu (one direction, as :meth:`Material.stresses`).
    stretch : float
        The held equibiaxial stretch (> 0, before lock-up).

    Returns
    -------
    BranchFit

    Examples
    --------
    >>> import numpy as np, membrane as m
    >>> true = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
    ...                               branches=[(m.NeoHookean(), 2.0, 5.0)])
    >>> t = np.linspace(0.0, 30.0, 61)
    >>> s = relaxation_stress(true, t, 1.5)
    >>> guess = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
    ...                                branches=[(m.NeoHookean(), 1.0, 1.0)])
    >>> f = fit_relaxation(guess, t, s, 1.5)
    >>> np.round(f.moduli, 6).tolist(), np.round(f.times, 6).tolist()
    ([2.0], [5.0])
    """
    template = _template(material)
    t, y, physical = _time_data(time, stress, "stress")
    lam = real("fit_relaxation", "stretch", stretch, positive=True)
    template.check_stretch(lam)
    tables = _reference_solutions(template, lam, t)
    s_eq = 0.5 * float(template.equilibrium.material_function(lam))
    n = template.n_branches

    def model(p: np.ndarray) -> np.ndarray:
        out = np.full(t.size, s_eq)
        for i, (log_s, sigma) in enumerate(tables):
            scaled = _log(t / math.exp(p[n + i]))
            out += math.exp(p[i]) * np.interp(scaled, log_s, sigma)
        return out

    p0 = np.log(np.r_[np.maximum(template.moduli, 1e-3), _times_in(template, physical)])
    sol = _solve(lambda p: model(p) - y, p0)
    return _result(template, "relaxation", t, y, model, sol, physical)


def relaxation_stress(material: ViscoelasticMaterial, time: Any, stretch: float) -> np.ndarray:
    """Equibiaxial nominal stress over mu after a step to ``stretch`` (virgin at ``t = 0``).

    Parameters
    ----------
    material : ViscoelasticMaterial
        The material (times nondimensional, or seconds with ``time`` in seconds).
    time : array_like or Quantity
        Times after the step: finite, >= 0, a number or a 1-D array.
    stretch : float
        The held equibiaxial stretch.

    Returns
    -------
    ndarray
        The stress at each time (one direction).

    Raises
    ------
    ValueError
        For a negative or non-finite time, a 2-D time array or a stretch <= 0.

    Examples
    --------
    >>> import membrane as m
    >>> v = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
    ...                            branches=[(m.NeoHookean(), 2.0, 5.0)])
    >>> s = relaxation_stress(v, [0.0, 1e4], 1.5)
    >>> round(float(s[0] / s[-1]), 6)  # instantaneous (modulus 3) over long-term (modulus 1)
    3.0
    """
    template = _template(material)
    physical = is_quantity(time)
    t = np.asarray(nondimensional(time, "time", 1.0, "time") if physical else time, dtype=float)
    if t.ndim > 1 or not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError(f"relaxation_stress: time must be finite times >= 0 after the step "
                         f"(a number or a 1-D array), got {time!r}")
    t = np.atleast_1d(t)
    lam = real("relaxation_stress", "stretch", stretch, positive=True)
    tables = _reference_solutions(template, lam, t)
    taus = _times_in(template, physical)
    out = np.full(t.size, 0.5 * float(template.equilibrium.material_function(lam)))
    for (log_s, sigma), g, tau in zip(tables, template.moduli, taus, strict=True):
        out += g * np.interp(_log(t / tau), log_s, sigma)
    return out


def _log(x: np.ndarray) -> np.ndarray:
    """``log x`` with ``log 0 = -inf`` (interpolates to the instantaneous value)."""
    with np.errstate(divide="ignore"):
        return np.log(x)


def _reference_solutions(template: ViscoelasticMaterial, lam: float,
                         t: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per branch: ``(log s, sigma_b(Xi_b(s)))`` with ``dXi/ds = g_b(lam, Xi)``, ``Xi(0) = 1``."""
    log_s = np.linspace(-16.0, 12.0, 2801)  # s = t/tau from 1e-7 to 1.6e5
    grid = np.exp(log_s)
    out = []
    for b in template.branches:
        single = ViscoelasticMaterial(equilibrium=template.equilibrium, branches=[(b.material,
                                                                                   1.0, 1.0)])
        xi = ca.SX.sym("xi", 1)
        flow = single.flow_rates(ca.DM(lam), xi, [1.0])[0]
        lam_s = ca.SX.sym("lam")
        e = lam_s / xi[0]
        sig = ca.Function("sig", [lam_s, xi], [0.5 * ca.gradient(b.material.energy(e, e),
                                                                 lam_s)])
        integ = ca.integrator("relax", "cvodes", {"x": xi, "ode": flow}, 0.0, grid,
                              {"abstol": 1e-12, "reltol": 1e-10})
        xs = np.asarray(integ(x0=1.0)["xf"]).ravel()
        sigma = np.asarray(sig(lam, xs.reshape(1, -1))).ravel()
        log_grid = np.r_[-745.0, log_s]  # s -> 0 holds the instantaneous value
        out.append((log_grid, np.r_[float(sig(lam, 1.0)), sigma]))
    return out


def fit_creep(membrane: Any, time: Any, stretch: Any, phi: float) -> BranchFit:
    """Fit branch moduli and times to the creep of a membrane under a voltage step.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator, made of the template ``ViscoelasticMaterial``; it starts at rest,
        relaxed at the pre-stretch.
    time : array_like or Quantity
        Output times (from 0; nondimensional, or ``seconds(...)`` for a membrane built
        with ``from_physical``).
    stretch : array_like
        Measured stretches at ``time``.
    phi : float or Quantity
        The step voltage (nondimensional, or volts with times in seconds).

    Returns
    -------
    BranchFit

    Examples
    --------
    >>> import numpy as np, membrane as m
    >>> true = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
    ...                               branches=[(m.NeoHookean(), 2.0, 20.0)])
    >>> mem = m.CircularMembrane(true, chi=1.0, damping=4.0)
    >>> t = np.linspace(0.0, 150.0, 31)
    >>> lam = m.simulate(mem, np.full(t.size, 0.2), t[-1], times=t).stretch
    >>> guess = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
    ...                                branches=[(m.NeoHookean(), 1.0, 10.0)])
    >>> f = fit_creep(m.CircularMembrane(guess, chi=1.0, damping=4.0), t, lam, 0.2)
    >>> np.round(f.moduli, 4).tolist(), np.round(f.times, 3).tolist()
    ([2.0], [20.0])
    """
    from membrane.actuator.membrane import CircularMembrane
    from membrane.actuator.simulate import simulate

    if not isinstance(membrane, CircularMembrane):
        raise TypeError(f"membrane must be a CircularMembrane, got {membrane!r}")
    template = _template(membrane.material)
    physical = is_quantity(time)
    t, y, _ = _time_data(time, stretch, "stretch")
    if t[0] != 0.0:
        raise ValueError("fit_creep: time must start at 0 (the voltage step)")
    sc = membrane.scales
    if physical and sc is None:
        raise ValueError("fit_creep: times in seconds need a membrane built with from_physical")
    tau_unit = sc.time if physical else 1.0  # seconds per unit of the fitted times
    tau_grid = t / tau_unit
    ph = phi
    if is_quantity(ph):
        ph = nondimensional(ph, "voltage", None if sc is None else sc.voltage, "phi")
    ph = real("fit_creep", "phi", ph)
    n = template.n_branches

    def model(p: np.ndarray) -> np.ndarray:
        branches = [(b.material, math.exp(p[i]), math.exp(p[n + i]) / tau_unit)
                    for i, b in enumerate(template.branches)]
        mat = ViscoelasticMaterial(equilibrium=template.equilibrium, branches=branches)
        mem = CircularMembrane(mat, chi=membrane.chi, eta=membrane.eta,
                               damping=membrane.damping)
        res = simulate(mem, np.full(t.size, ph), float(tau_grid[-1]), times=tau_grid,
                       rtol=1e-9, atol=1e-11)
        return res.stretch

    p0 = np.log(np.r_[np.maximum(template.moduli, 1e-3), _times_in(template, physical)])
    sol = _solve(lambda p: model(p) - y, p0, diff_step=1e-4)  # well above the CVODES noise
    return _result(template, "creep", t, y, model, sol, physical)


def branch_fit_plot(result: BranchFit, ax: Any = None) -> Any:
    """Data (markers) and the fitted curve (line) versus time.

    Parameters
    ----------
    result : BranchFit
        From :func:`fit_relaxation` or :func:`fit_creep`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> ax = branch_fit_plot(fit)  # doctest: +SKIP
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots()
    unit = "s" if any(is_quantity(b.time) for b in result.material.branches) else "-"
    ax.plot(result.time, result.data, "o", ms=3, color="k", label="data")
    ax.plot(result.time, result.model, "-", color="tab:red", label="fitted branches")
    ax.set_xlabel(f"time ({unit})" if unit == "s" else r"time $\tau$ (-)")
    ax.set_ylabel(r"nominal stress / $\mu$ (-)" if result.kind == "relaxation"
                  else r"stretch $\lambda$ (-)")
    ax.legend()
    return ax
