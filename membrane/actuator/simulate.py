"""Time simulation of the membrane (Eq. 5.7) with CVODES and the dynamic snap-through voltage.

:func:`simulate` integrates ``x' = f(x, phi(tau))`` with casadi's CVODES
interface in one call over the output grid; the voltage is piecewise linear
between its samples (exact for a constant or a step held over the run).  A
periodic voltage (a :class:`~membrane.actuator.waveform.Waveform` or DC + AC at
``omega``) is a casadi expression of the time inside the ODE instead: one CVODES
run with fixed parameters, no samples, no restart at the output points.

:func:`dynamic_snap_through` finds the smallest step voltage that makes the
undamped membrane, at rest at the pre-stretch, escape over the potential
barrier: from the energy integral ``E = (1/2) m lam'^2 + V(lam; phi)``, the
escape threshold is ``V(lam_u; phi) = V(lam_0; phi)`` with ``lam_u`` the
unstable (middle) equilibrium at ``phi``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import brentq

from membrane._checks import integer, is_real, real
from membrane.actuator._forcing import (
    is_periodic,
    periodic_arguments,
    periodic_run,
    sampled_run,
    time_reached,
    units,
)
from membrane.actuator.equilibria import _check_membrane, folds
from membrane.actuator.membrane import CircularMembrane
from membrane.actuator.roots import stretch_range

__all__ = ["SimulationError", "SimulationResult", "dynamic_snap_through", "simulate"]

#: Largest number of output points (about 72 bytes each in the result and the integrator).
MAX_POINTS = 10_000_000
#: Bytes per output point: t, stretch, rate, phi, three control rows and the CVODES output.
_BYTES_PER_POINT = 72
#: CVODES options that keep SUNDIALS quiet: a failure becomes one SimulationError.
_QUIET = {"disable_internal_warnings": True, "verbose": False, "print_stats": False,
          "show_eval_warnings": False}
#: Longest run in nondimensional time (CVODES steps grow linearly with it).
MAX_T_FINAL = 1e7
#: Largest voltage magnitude (the electrostatic term phi^2 lam^3 must stay finite).
MAX_PHI = 1e100


class SimulationError(RuntimeError):
    """CVODES could not integrate Eq. 5.7 to ``t_final``; the message says how far it got.

    Examples
    --------
    >>> import membrane as m
    >>> issubclass(m.SimulationError, RuntimeError)
    True
    """


def _check_points(owner: str, name: str, n: int) -> None:
    if n > MAX_POINTS:
        raise ValueError(
            f"{owner}: {name} = {n} exceeds the limit {MAX_POINTS} (the run would need about "
            f"{n * _BYTES_PER_POINT / 2**30:.3g} GiB); use fewer output points"
        )


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Time history of a simulation (nondimensional time tau).

    Attributes
    ----------
    t, stretch, rate, phi : numpy.ndarray
        Time, stretch lam, rate lam' and voltage at the output points.
    membrane : CircularMembrane
        The simulated membrane.
    inelastic : numpy.ndarray or None
        Inelastic stretches of a viscoelastic membrane, shape (n_branches, n); else None.
    waveform : Waveform or None
        The periodic voltage ``phi = waveform.values(omega * t)`` (nondimensional levels),
        or None for a constant, sampled or callable voltage.
    omega : float or None
        Its forcing angular frequency (rad per unit tau).

    Examples
    --------
    >>> import membrane as m
    >>> res = m.simulate(m.CircularMembrane(m.Gent(), chi=1.0), 0.2, t_final=5.0, n_points=11)
    >>> res.t.shape, bool(abs(res.energy[-1] / res.energy[0] - 1) < 1e-8)
    ((11,), True)
    """

    t: np.ndarray
    stretch: np.ndarray
    rate: np.ndarray
    phi: np.ndarray
    membrane: CircularMembrane
    inelastic: np.ndarray | None = None
    waveform: Any = None
    omega: float | None = None

    @property
    def states(self) -> np.ndarray:
        """All states ``[lam, lam', xi_1, ...]`` at the output points, shape (n_states, n)."""
        rows = [self.stretch, self.rate]
        if self.inelastic is not None:
            rows.extend(np.atleast_2d(self.inelastic))
        return np.vstack(rows)

    @property
    def energy(self) -> np.ndarray:
        """Total energy ``(1/2) m lam'^2 + V(lam, xi; phi)`` at each output point."""
        fn = self.membrane._casadi["energy"]
        return np.asarray(fn(self.states, self.phi.reshape(1, -1))[0]).ravel()

    @property
    def dissipation(self) -> np.ndarray:
        """Dashpot dissipation rate (energy of :attr:`energy` per unit tau; >= 0).

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(), branches=[(m.NeoHookean(), 1.0, 5.0)])
        >>> res = m.simulate(m.CircularMembrane(v, chi=1.0, damping=0.5), 0.2, t_final=20.0)
        >>> bool(res.dissipation.min() >= 0)
        True
        """
        fn = self.membrane._casadi["dissipation"]
        return np.asarray(fn(self.states)).ravel()

    @property
    def time_s(self) -> np.ndarray:
        """Time in s (needs a membrane built with ``from_physical``)."""
        return np.asarray(self.membrane.seconds_from_tau(self.t))

    @property
    def voltage_v(self) -> np.ndarray:
        """Voltage in V (needs a membrane built with ``from_physical``)."""
        return np.asarray(self.membrane.volts_from_phi(self.phi))

    def to_response(self) -> Any:
        """The run as a ``control.TimeResponseData`` with named signals.

        Examples
        --------
        >>> import membrane as m
        >>> res = m.simulate(m.CircularMembrane(m.Gent(), chi=1.0), 0.2, t_final=5.0)
        >>> res.to_response().output_labels
        ['stretch', 'rate']
        """
        import control

        x = np.vstack([self.stretch, self.rate])
        return control.TimeResponseData(
            self.t, x, states=x, inputs=self.phi.reshape(1, -1),
            output_labels=["stretch", "rate"], state_labels=["stretch", "rate"],
            input_labels=["phi"], sysname="membrane",
        )

    def plot(self, ax: Any = None) -> Any:
        """Stretch and voltage versus time; see :func:`membrane.plotting.simulation_plot`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in (a new figure if None).

        Returns
        -------
        matplotlib.axes.Axes

        Examples
        --------
        >>> import membrane as m
        >>> res = m.simulate(m.CircularMembrane(m.Gent(), chi=1.0), 0.2, t_final=5.0)
        >>> res.plot().get_ylabel()
        'stretch $\\\\lambda$ (-)'
        """
        from membrane.plotting import simulation_plot

        return simulation_plot(self, ax=ax)


def _positive(name: str, value: Any) -> float:
    value = real("simulate", name, value)
    if not value > 0:
        raise ValueError(f"{name} must be finite and positive, got {value!r}")
    if name == "t_final" and value > MAX_T_FINAL:
        raise ValueError(
            f"simulate: t_final must be <= {MAX_T_FINAL:g} (about {MAX_T_FINAL / 2.6:.2g} "
            f"oscillation periods at the default load; split a longer run into pieces), got "
            f"{value!r}"
        )
    return value


def _times(times: Any, t_final: float) -> np.ndarray:
    try:
        t = np.asarray(times, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"simulate: times must be real numbers, got {times!r}") from None
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"simulate: times must be a 1-D grid of at least 2 values, got shape "
                         f"{t.shape}")
    if not np.all(np.isfinite(t)) or not np.all(np.diff(t) > 0):
        raise ValueError(f"simulate: times must be finite and strictly increasing, got {times!r}")
    if t[0] != 0.0 or not math.isclose(t[-1], t_final, rel_tol=1e-12, abs_tol=0.0):
        raise ValueError(f"simulate: times must run from 0 to t_final = {t_final:.6g}, got "
                         f"{t[0]:.6g} .. {t[-1]:.6g}")
    t[-1] = t_final
    return t


def _samples(phi: Any, n_points: int, t_final: float,
             times: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    if times is not None and (callable(phi) or np.ndim(phi) == 0):
        raise TypeError("simulate: times needs phi as samples (one per time), got "
                        f"{type(phi).__name__}")
    if callable(phi):
        t = np.linspace(0.0, t_final, n_points)
        values = np.empty(n_points)
        for i, tt in enumerate(t):
            v = phi(tt)
            if not is_real(v) and not (isinstance(v, np.ndarray) and v.size == 1):
                raise TypeError(
                    f"phi(tau) must return a real number, got {v!r} at tau = {tt:.6g}"
                )
            values[i] = float(v)
    elif np.ndim(phi) == 0:
        if not is_real(phi):
            raise TypeError(f"phi must be a number, a callable or samples, got {phi!r}")
        t = np.linspace(0.0, t_final, n_points)
        values = np.full(n_points, float(phi))
    else:
        try:
            values = np.asarray(phi, dtype=float)
        except (TypeError, ValueError):
            raise TypeError(f"phi samples must be real numbers, got {phi!r}") from None
        if values.ndim != 1:
            raise ValueError(f"phi samples must be 1-dimensional, got shape {values.shape}")
        if values.size < 2:
            raise ValueError(f"phi samples need at least 2 values, got {values.size}")
        t = np.linspace(0.0, t_final, values.size) if times is None else times
        if values.size != t.size:
            raise ValueError(f"simulate: phi has {values.size} samples but times has "
                             f"{t.size}")
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        raise ValueError(
            f"phi must be finite; got {values[bad[0]]!r} at tau = {t[bad[0]]:.6g} (sample {bad[0]})"
        )
    return t, values


def simulate(
    membrane: CircularMembrane,
    phi: float | Callable[[float], float] | Sequence[float] | np.ndarray | None = None,
    t_final: Any = None,
    x0: Sequence[float] | None = None,
    n_points: int = 1001,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    times: Sequence[float] | np.ndarray | None = None,
    *,
    voltage: Any = None,
    omega: Any = None,
    phi_dc: Any = None,
    phi_ac: Any = None,
) -> SimulationResult:
    """Integrate Eq. 5.7 with CVODES (casadi), with the inelastic stretches if viscoelastic.

    Nondimensional call: ``phi`` (plain numbers) and ``t_final`` in tau.  Physical
    call (membrane from ``from_physical``): ``voltage=`` in volts and ``t_final``
    (and ``times``) in seconds, all as :mod:`gyromembrane.units` quantities.  A call
    is one or the other: mixing raises :class:`~gyromembrane.units.UnitError`, as do
    quantities for a membrane without scales and a plain number for ``voltage=``.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator.
    phi : float, callable, array_like or Waveform
        Voltage: a :class:`~membrane.actuator.waveform.Waveform` at ``omega``
        (inside the ODE, exact; see ``omega``), a constant (step at tau = 0), a function
        ``phi(tau)`` sampled
        at the ``n_points`` output times, or samples on the uniform grid
        ``linspace(0, t_final, len(phi))`` (or at ``times``); linear between samples.
        A callable is sampled at the output times: choose ``n_points`` fine enough
        for its variation.
    t_final : float or Quantity
        Final time: nondimensional tau (> 0), or ``seconds(...)`` with ``voltage=``.
    x0 : sequence of float, optional
        Initial ``[lam, lam', xi_1, ...]`` (:attr:`CircularMembrane.n_states` values);
        default :meth:`CircularMembrane.rest_state`, rest (and relaxed) at the pre-stretch.
    n_points : int
        Number of output points (ignored for sampled ``phi``).
    rtol, atol : float
        CVODES tolerances.
    times : array_like or Quantity, optional
        Sample times of ``phi`` samples on a non-uniform grid (strictly increasing,
        from 0 to ``t_final``); they are also the output times.  With a periodic
        voltage (``omega``) they are the output times only.
    voltage : Quantity or callable, optional
        Keyword only, instead of ``phi``: volts (``kilovolts(4.6)``; an array quantity
        gives samples), or a function of the time in s returning volts.
    omega : float or Quantity, optional
        Keyword only: forcing angular frequency Omega (> 0, rad per unit tau; ``hz(f)``
        in SI) of a periodic voltage ``phi(tau) = dc + ac * shape(Omega tau)``, the
        waveform's phase being zero at tau = 0.  It is integrated with the voltage as a
        casadi expression of tau in the ODE: one CVODES run over the output grid
        (``n_points`` or ``times``), no sampling error and no restart per sample.
    phi_dc, phi_ac : float or Quantity, optional
        Keyword only, with ``omega``: DC level and AC amplitude (>= 0); they replace
        the levels of a waveform ``phi`` (its shape is kept), or without one give
        ``phi_dc + phi_ac cos(Omega tau)``.  In SI (``kilovolts(...)``, with ``omega``
        and ``t_final`` as quantities) they are required.

    Returns
    -------
    SimulationResult
        ``t`` and ``phi`` nondimensional; ``time_s`` and ``voltage_v`` in SI.

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0)
    >>> res = m.simulate(mem, 0.2, t_final=10.0)
    >>> bool(res.stretch.min() >= mem.prestretch - 1e-9)
    True
    >>> from gyromembrane.units import kilovolts, milliseconds
    >>> v = m.VHB4910
    >>> mem = m.CircularMembrane.from_physical(v.material, v.shear_modulus, v.permittivity,
    ...     v.density, thickness=1e-3, radius=6.35e-3, prestretch=2.0)
    >>> res = m.simulate(mem, voltage=kilovolts(4.0), t_final=milliseconds(20))
    >>> round(float(res.time_s[-1]), 6), round(float(res.voltage_v[0]), 6)
    (0.02, 4000.0)

    DC + AC voltage inside the ODE (nondimensional, then SI with the same membrane):

    >>> mem2 = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    >>> res = m.simulate(mem2, m.Waveform(0.2, 0.01), t_final=40.0, omega=1.5)
    >>> round(float(res.phi[0]), 12), res.omega
    (0.21, 1.5)
    >>> from gyromembrane.units import hz
    >>> res = m.simulate(mem, t_final=milliseconds(20), omega=hz(200),
    ...                  phi_dc=kilovolts(4.0), phi_ac=kilovolts(0.2))
    >>> round(float(res.voltage_v[0]), 6), round(float(res.voltage_v[125]), 6)  # t = 2.5 ms
    (4200.0, 3800.0)
    """
    membrane = _check_membrane(membrane)
    forcing = None
    if is_periodic(phi, voltage, omega, phi_dc, phi_ac):
        forcing, t_final, times = periodic_arguments(membrane, phi, voltage, omega, phi_dc,
                                                     phi_ac, t_final, times)
    else:
        phi, t_final, times = units(membrane, phi, t_final, times, voltage)
    t_final = _positive("t_final", t_final)
    n_points = integer("simulate", "n_points", n_points, minimum=2)
    _check_points("simulate", "n_points", n_points)
    for name, value in (("phi samples", phi), ("times", times)):
        if value is not None and not callable(value) and np.ndim(value) == 1:
            _check_points("simulate", f"the number of {name}", len(value))
    _positive("rtol", rtol)
    _positive("atol", atol)
    grid = None if times is None else _times(times, t_final)
    if forcing is None:
        t, values = _samples(phi, n_points, t_final, grid)
        top = values[np.argmax(np.abs(values))]
    else:
        t = np.linspace(0.0, t_final, n_points) if grid is None else grid
        top = forcing.bound
    if abs(top) > MAX_PHI:
        raise ValueError(
            f"simulate: |phi| must be <= {MAX_PHI:g} (the electrostatic term phi^2 lam^3 of "
            f"Eq. 5.7 overflows beyond), got {top!r}"
        )
    if forcing is not None:
        values = forcing.values(t)
    k = membrane.n_states
    what = "[stretch, rate]" if k == 2 else f"[stretch, rate, {k - 2} inelastic stretches]"
    count = "two" if k == 2 else str(k)
    if x0 is None:
        x0 = membrane.rest_state()
    try:
        x0 = np.asarray(x0, dtype=float).ravel()
    except (TypeError, ValueError):
        raise TypeError(f"x0 must be {count} real numbers {what}, got {x0!r}") from None
    if x0.shape != (k,) or not np.all(np.isfinite(x0)):
        raise ValueError(f"x0 must be {count} finite numbers {what}, got {x0!r}")
    if not x0[0] >= 1.0:
        raise ValueError(
            f"simulate: the initial stretch x0[0] must be >= 1 (the membrane is pre-stretched; "
            f"below 1 it is compressed and wrinkles, as equilibria and fit assume), got "
            f"{float(x0[0])!r}"
        )
    membrane.material.check_stretch(x0[0])
    if k > 2 and not np.all(x0[2:] > 0):
        raise ValueError(f"x0: the inelastic stretches must be positive, got {x0[2:]!r}")

    opts = {"abstol": atol, "reltol": rtol, "max_num_steps": 100_000,
            "min_step_size": 1e-14 * max(1.0, t_final), **_QUIET}
    run = sampled_run(membrane, opts, t, values) if forcing is None else periodic_run(
        membrane, opts, t, forcing)
    try:
        xf = np.column_stack([x0, np.asarray(run(0, t.size - 1, x0))])
    except RuntimeError:
        reached, state = time_reached(run, t, x0)
        span = (forcing.describe() if forcing is not None else
                f"phi = {values[0]:.6g}" if np.all(values == values[0]) else
                f"phi from {values.min():.6g} to {values.max():.6g}")
        raise SimulationError(
            f"simulate: CVODES could not integrate {membrane!r} at {span} beyond tau = "
            f"{reached:.6g} of t_final = {t_final:.6g} (state there: stretch {state[0]:.10g}, "
            f"rate {state[1]:.6g}; lock-up stretch {membrane.max_stretch:.6g}); the stretch "
            f"is driven to the lock-up, or the tolerances rtol={rtol:g}, atol={atol:g} are "
            f"too tight for this run"
        ) from None
    return SimulationResult(t=t, stretch=xf[0], rate=xf[1], phi=values, membrane=membrane,
                            inelastic=xf[2:] if k > 2 else None,
                            waveform=None if forcing is None else forcing.waveform,
                            omega=None if forcing is None else forcing.omega)


def dynamic_snap_through(membrane: CircularMembrane, stretch_max: float | None = None) -> float:
    """Smallest step voltage that snaps the undamped membrane from rest at the pre-stretch.

    Solves ``V(lam_u; phi) = V(lam_0; phi)`` with ``r(lam_u, phi) = 0`` on the
    unstable branch (parameterised by ``lam_u`` with ``phi^2 = g(lam_u)``),
    where ``V = 2u - phi^2 lam^4 - 4 chi lam`` and ``lam_0`` is the pre-stretch.
    It lies below the static snap-through voltage.

    Parameters
    ----------
    membrane : CircularMembrane
        The actuator (its damping is ignored: the threshold is conservative).
    stretch_max : float, optional
        Search bound for materials without lock-up (see :func:`membrane.actuator.equilibria`).

    Returns
    -------
    float
        The dynamic snap-through voltage phi.

    Examples
    --------
    >>> import membrane as m
    >>> mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0)
    >>> phi_d = m.dynamic_snap_through(mem)
    >>> bool(phi_d < m.folds(mem)[0].phi)
    True
    """
    membrane = _check_membrane(membrane)
    found = folds(membrane, stretch_max)
    through = [f for f in found if f.kind == "snap-through"]
    if not through:
        raise ValueError("dynamic_snap_through: the membrane has no snap-through fold")
    st = through[0]
    back = [f for f in found if f.kind == "snap-back" and f.stretch > st.stretch]
    lam_end = back[0].stretch if back else stretch_range(membrane, stretch_max)[1]
    lam0 = membrane.prestretch

    def gap(lam_u: float) -> float:
        phi2 = float(membrane.phi_squared(lam_u))
        ph = math.sqrt(max(phi2, 0.0))
        return float(membrane.potential(lam_u, ph) - membrane.potential(lam0, ph))

    a, b = st.stretch, lam_end
    if not (gap(a) < 0 < gap(b)):
        raise ValueError(
            "dynamic_snap_through: no escape threshold on the unstable branch "
            f"(V gap {gap(a):.3g} at the snap-through, {gap(b):.3g} at stretch {b:.4g})"
        )
    lam_u = brentq(gap, a, b, xtol=1e-14, rtol=4 * np.finfo(float).eps)
    return math.sqrt(float(membrane.phi_squared(lam_u)))
