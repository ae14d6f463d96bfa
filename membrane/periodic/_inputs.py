"""Validation and units at the boundary of the periodic-orbit functions (private).

A plain float is nondimensional; a :class:`gyromembrane.units.Quantity` (Hz,
rad/s, V, kV) is converted through ``membrane.scales`` (or raises
``UnitError`` when the membrane has none): Omega over ``1/scales.time``, a
voltage over ``scales.voltage``.
"""

from __future__ import annotations

import contextlib
import functools
import math
import threading
from collections.abc import Iterator
from typing import Any

from gyromembrane.units import is_quantity, nondimensional
from membrane._checks import integer, real
from membrane.actuator.membrane import CircularMembrane

__all__: list[str] = []


def membrane_arg(owner: str, membrane: Any) -> CircularMembrane:
    if not isinstance(membrane, CircularMembrane):
        raise TypeError(f"{owner}: membrane must be a membrane.CircularMembrane, got "
                        f"{membrane!r}")
    return membrane


def elastic_membrane_arg(owner: str, membrane: Any) -> CircularMembrane:
    """An elastic membrane: a viscoelastic one raises ValueError, naming the alternatives."""
    membrane = membrane_arg(owner, membrane)
    if membrane.n_inelastic:
        raise ValueError(
            f"{owner}: not available for a viscoelastic membrane ({membrane.n_inelastic} Maxwell "
            "branches; their dashpots make it non-conservative and add states); use "
            "membrane.long_term() or membrane.instantaneous(xi), or for the viscoelastic orbits "
            "m.periodic_orbit, m.frequency_response and m.continue_orbit")
    return membrane


def rate_scale(membrane: CircularMembrane) -> float | None:
    """rad/s per unit of nondimensional angular frequency (None without scales)."""
    s = getattr(membrane, "scales", None)
    return None if s is None else 1.0 / s.time


def voltage_scale(membrane: CircularMembrane) -> float | None:
    s = getattr(membrane, "scales", None)
    return None if s is None else s.voltage


def omega_arg(owner: str, membrane: CircularMembrane, value: Any, name: str = "omega") -> float:
    if is_quantity(value):
        value = nondimensional(value, "rate", rate_scale(membrane), name)
        value = float(value)
    value = real(owner, name, value)
    if not value > 0:
        raise ValueError(f"{owner}: {name} must be a positive angular frequency (rad per unit "
                         f"tau, or a Quantity such as hz(50)), got {value!r}")
    return value


def voltage_arg(owner: str, membrane: CircularMembrane, value: Any, name: str, *,
                nonnegative: bool = False) -> float:
    if is_quantity(value):
        value = float(nondimensional(value, "voltage", voltage_scale(membrane), name))
    return real(owner, name, value, nonnegative=nonnegative)


def harmonics_arg(owner: str, value: Any) -> int:
    value = integer(owner, "harmonics", value, minimum=1)
    if value > 400:
        raise ValueError(f"{owner}: harmonics must be an int in 1..400, got {value}")
    return value


def range_arg(owner: str, membrane: CircularMembrane, value: Any, name: str,
              kind: str) -> tuple[float, float]:
    if not (isinstance(value, (tuple, list)) and len(value) == 2):
        raise TypeError(f"{owner}: {name} must be a pair (low, high), got {value!r}")
    if kind == "rate":
        low, high = (omega_arg(owner, membrane, v, name) for v in value)
    else:
        low, high = (voltage_arg(owner, membrane, v, name, nonnegative=True) for v in value)
    if not low < high:
        raise ValueError(f"{owner}: {name} must be (low, high) with low < high, got "
                         f"({low!r}, {high!r})")
    return low, high


def tolerance_arg(owner: str, value: Any) -> float:
    value = real(owner, "tol", value, positive=True)
    if not value < 1:
        raise ValueError(f"{owner}: tol must be in (0, 1), got {value!r}")
    return value


def hz(membrane: CircularMembrane, omega: Any) -> Any:
    """Omega in Hz (None without scales)."""
    scale = rate_scale(membrane)
    return None if scale is None else omega * scale / (2 * math.pi)


@functools.cache
def _controller() -> Any:
    try:
        from threadpoolctl import ThreadpoolController
    except ImportError:  # pragma: no cover - threadpoolctl is a dependency
        return None
    return ThreadpoolController()


@contextlib.contextmanager
def single_thread() -> Iterator[None]:
    """One BLAS thread inside the block: the dense problems here are tiny (N <= ~800),
    and a multi-threaded BLAS on few shared cores makes them several times slower.
    Applied only while no other non-daemon Python thread runs (the limit is process-global;
    daemon threads such as tqdm's monitor do no BLAS work)."""
    ctl = _controller()
    if ctl is None or sum(not t.daemon for t in threading.enumerate()) > 1:
        yield
        return
    with ctl.limit(limits=1, user_api="blas"):
        yield


def rest_equilibrium(owner: str, membrane: CircularMembrane, phi_dc: float) -> float:
    """The smallest stable equilibrium stretch at the DC voltage."""
    from membrane.actuator.equilibria import equilibria

    stable = [e.stretch for e in equilibria(membrane, phi_dc) if e.stable]
    if not stable:
        raise ValueError(f"{owner}: no stable equilibrium at phi_dc={phi_dc:.6g} (beyond the "
                         "snap-through voltage?)")
    return stable[0]
