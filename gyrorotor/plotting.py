"""Figures of gyrorotor results (matplotlib).

Every function takes a result object and an optional Axes (or array of
Axes), draws, and returns what it drew on.  Result objects call these from
their ``.plot()`` methods.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .modes import Modes

__all__ = ["modes_plot"]

_ROWS = (
    (("u1", "u2"), "displacement $u/L$ (-)"),
    (("theta1", "theta2"), "rotation $\\theta$ (rad)"),
    (("eps13", "eps23"), "shear strain (-)"),
)
_LABEL = {
    "u1": "u_1",
    "u2": "u_2",
    "theta1": "\\theta_1",
    "theta2": "\\theta_2",
    "eps13": "\\epsilon_{13}",
    "eps23": "\\epsilon_{23}",
}


def modes_plot(
    result: Modes, ax: np.ndarray | None = None, modes: tuple[int, ...] = (0, 1)
) -> np.ndarray:
    """Complex mode shapes as in Fig. 2.3: one column per mode.

    Rows: displacements u1, u2; rotations theta1, theta2; shear strains
    eps13, eps23.  Real parts are solid, imaginary parts dashed (blue/red for
    the first quantity of a panel, cyan/orange for the second); parts that
    vanish (below 1e-9 of the panel's largest value) are dotted black.

    Parameters
    ----------
    result : Modes
        Result of :func:`gyrorotor.modes.modes`.
    ax : ndarray of Axes, shape (3, len(modes)), optional
        Axes to draw on; a new figure when omitted.
    modes : tuple of int
        Mode indices (0 = lowest frequency) to draw.

    Returns
    -------
    ndarray of Axes, shape (3, len(modes))

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from gyrorotor.modes import modes
    >>> from gyrorotor.params import SYMMETRIC
    >>> axes = modes_plot(modes(SYMMETRIC, 1.5, n=10))
    >>> axes.shape
    (3, 2)
    """
    import matplotlib.pyplot as plt

    cols = tuple(int(k) for k in modes)
    if not cols:
        raise ValueError("modes must name at least one mode index")
    nmodes = result.frequencies.size
    for k in cols:
        if not -nmodes <= k < nmodes:
            raise ValueError(f"mode index {k} is invalid: must be in [0, {nmodes})")
    if ax is None:
        fig, ax = plt.subplots(
            3, len(cols), figsize=(4.2 * len(cols), 7.5), sharex=True, squeeze=False,
            layout="constrained",
        )
    ax = np.asarray(ax, dtype=object).reshape(3, len(cols))
    colours = (("tab:blue", "tab:red"), ("tab:cyan", "tab:orange"))
    for j, k in enumerate(cols):
        lam = result.mode_eigenvalues[k]
        for i, (names, ylabel) in enumerate(_ROWS):
            a = ax[i, j]
            data = [getattr(result, name)[:, k] for name in names]
            peak = max(float(np.abs(d).max()) for d in data) or 1.0
            for (name, d), (c_re, c_im) in zip(zip(names, data, strict=True), colours, strict=True):
                for part, style, colour, tag in (
                    (d.real, "-", c_re, "Re"),
                    (d.imag, "--", c_im, "Im"),
                ):
                    vanish = np.abs(part).max() <= 1e-9 * peak
                    a.plot(
                        result.x,
                        part,
                        ":" if vanish else style,
                        color="k" if vanish else colour,
                        label=f"{tag} ${_LABEL[name]}$",
                    )
            a.set_ylabel(ylabel)
            a.grid(True, alpha=0.3)
            if i == 0:
                value = f"j{lam.imag:.4g}"
                if result.mode_stability[k] != "stable":
                    value = f"{lam.real:.4g} + {value}"
                a.set_title(f"$\\lambda$ = {value}, {result.direction[k]}")
            if i == 2:
                a.set_xlabel("$x_3 = X_3/L$ (-)")
            a.legend(fontsize="x-small", ncol=2)
    return ax
