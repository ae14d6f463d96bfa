"""Plot functions of the membrane core; result objects' ``.plot()`` call these.

Each function takes the data (a material or a result object) and an optional
Axes, draws with labelled axes, and returns the Axes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["material_plot"]


def _axes(ax: Any) -> Any:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    return ax


def material_plot(material: Any, ax: Any = None, stretch: Any = None) -> Any:
    """Equibiaxial material function ``du/dlam`` versus stretch (Fig. 5.4b).

    Parameters
    ----------
    material : membrane.Material
        The material.
    ax : matplotlib.axes.Axes, optional
        Axes to draw in (a new figure if None).
    stretch : array_like, optional
        Stretches; default 1 to 99 % of the lock-up stretch (or 1 to 8).

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import membrane as m
    >>> ax = material_plot(m.Gent(Jm=138.8))
    """
    ax = _axes(ax)
    if stretch is None:
        top = min(8.0, 0.995 * material.max_stretch)
        stretch = np.linspace(1.0, top, 400)
    stretch = np.asarray(stretch, dtype=float)
    ax.plot(stretch, material.material_function(stretch), label=type(material).__name__)
    ax.set_xlabel(r"stretch $\lambda$ (-)")
    ax.set_ylabel(r"material function $\partial \hat u_m/\partial\lambda$ (-)")
    ax.legend()
    return ax
