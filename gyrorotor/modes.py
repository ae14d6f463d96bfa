"""Critical speeds and vibration modes of the spinning beam (Secs. 2.3.1, 2.3.2).

:func:`critical_speeds` solves ``det(K - W^2 C) = 0`` as one symmetric-definite
generalised eigenproblem ``C v = sigma K v`` with ``sigma = 1 / W^2`` (``K`` is
positive definite), so no speed scanning is needed and degenerate critical
speeds appear twice.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from .discretisation import Discretisation, Method, as_model, check_speed
from .params import BeamTipBody

__all__ = ["critical_speeds"]


def critical_speeds(
    system: BeamTipBody | Discretisation,
    n: int = 25,
    max_speed: float | None = None,
    method: Method = "galerkin",
    elements: int = 60,
) -> np.ndarray:
    """Nondimensional spin speeds at which an eigenvalue vanishes.

    The speeds ``W`` with ``det(K - W^2 C) = 0`` follow from the symmetric-
    definite problem ``C v = sigma K v``: every ``sigma > 0`` gives
    ``W = 1 / sqrt(sigma)``.  Multiply by ``params.scales.frequency`` for rad/s.

    Parameters
    ----------
    system : BeamTipBody or Discretisation
        Parameters (discretised with ``method``) or a ready model.
    n : int
        Galerkin basis functions per field (``method="galerkin"``).
    max_speed : float, optional
        Keep only speeds ``<= max_speed`` (nondimensional, >= 0).
    method : {"galerkin", "fem"}
        Discretisation used when ``system`` is a BeamTipBody.
    elements : int
        Finite elements (``method="fem"``).

    Returns
    -------
    ndarray
        Critical speeds, ascending; degenerate ones (symmetric systems) twice.
        As many as the discretisation resolves (about ``2 n`` for Galerkin).

    Examples
    --------
    >>> from gyrorotor.modes import critical_speeds
    >>> from gyrorotor.params import SYMMETRIC
    >>> critical_speeds(SYMMETRIC, max_speed=20).round(3)  # Sec. 2.3.1
    array([ 1.861,  1.861, 13.749, 13.749])
    """
    limit = None if max_speed is None else check_speed(max_speed, "max_speed")
    if limit is not None and limit < 0:
        raise ValueError(f"max_speed={max_speed!r} is invalid: must be >= 0")
    model = as_model(system, method=method, n=n, elements=elements)
    sigma = sla.eigh(model.C, model.K, eigvals_only=True, check_finite=False)
    # sigma -> 0 means W -> inf; drop values that round-off cannot resolve
    scale = np.max(np.abs(sigma)) if sigma.size else 0.0
    positive = sigma[sigma > 1e-13 * scale]
    speeds = np.sort(1.0 / np.sqrt(positive))
    if limit is not None:
        speeds = speeds[speeds <= limit]
    return speeds
