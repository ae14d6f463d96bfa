"""Campbell diagrams of the 3-D model: tracked branches, stability, inertial crossings.

The reduced model (:class:`~gyrorotor.solid.reduced.ReducedSolid`) is a beam-style
discretisation, so :func:`gyrorotor.analysis.sweep.sweep` tracks its branches
(MAC assignment with step halving), finds the divergence and flutter
intervals (boundaries to 1e-6) and the veering regions, exactly as for the
Galerkin model.  :class:`SolidCampbell` adds the kind of each branch and the
crossings of ``omega_inertial = W`` in the inertial frame (Table 4.3).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from gyrorotor.analysis.sweep import SpeedSweep, check_speeds, sweep

if TYPE_CHECKING:
    from gyrorotor.solid.model import SolidModel

__all__ = ["SolidCampbell", "campbell", "comparison_plot", "inertial_crossings"]


@dataclass(frozen=True, eq=False)
class SolidCampbell:
    """Tracked Campbell diagram of the 3-D model.

    Attributes
    ----------
    sweep : SpeedSweep
        Tracked branches, stability intervals and veering (nondimensional).
    kinds : tuple of str
        Kind of each branch at the first speed (``"bending-1"``, ...).

    Examples
    --------
    >>> SolidCampbell.__name__
    'SolidCampbell'
    """

    sweep: SpeedSweep
    kinds: tuple[str, ...]

    @property
    def speeds(self) -> np.ndarray:
        """Nondimensional speeds."""
        return self.sweep.speeds

    @property
    def speeds_hz(self) -> np.ndarray:
        """Speeds in Hz (revolutions per second)."""
        return self.sweep.speeds * self.sweep.params.scales.frequency / (2 * np.pi)

    @property
    def frequencies(self) -> np.ndarray:
        """Rotating-frame frequencies, nondimensional, shape (S, B)."""
        return self.sweep.frequencies

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Rotating-frame frequencies in Hz."""
        return self.sweep.frequencies * self.sweep.params.scales.frequency / (2 * np.pi)

    @property
    def inertial_frequencies(self) -> np.ndarray:
        """Inertial-frame frequencies; torsion and axial branches are frame-independent."""
        out = self.sweep.inertial_frequencies.copy()
        for j, kind in enumerate(self.kinds):
            if kind in ("torsion", "axial"):
                out[:, j] = self.sweep.frequencies[:, j]
        return out

    def crossings(self) -> list[tuple[str, str, float]]:
        """Crossings of ``omega_inertial = W``: ``(label, kind, speed)`` (Table 4.3)."""
        return inertial_crossings(self)

    def plot(self, frame: str = "rotating", ax=None):
        """Campbell diagram (frequencies and real parts) in Hz and rpm.

        Parameters
        ----------
        frame : {"rotating", "inertial"}
            Frame of the frequencies.
        ax : array of 2 Axes, optional
            Axes to draw on.

        Returns
        -------
        ndarray of Axes
        """
        from gyrorotor.analysis.plotting import campbell_plot

        axes = campbell_plot(self.sweep, frame=frame, ax=ax)
        return _thousands(axes)


def _thousands(axes):
    """krpm and kHz tick labels instead of an offset text ("1e6") that hides the unit.

    Examples
    --------
    >>> _thousands.__name__
    '_thousands'
    """
    from matplotlib.ticker import FuncFormatter

    kilo = FuncFormatter(lambda v, _pos: f"{v / 1e3:g}")
    for a in np.ravel(axes):
        for axis, get, put in ((a.xaxis, a.get_xlabel, a.set_xlabel),
                               (a.yaxis, a.get_ylabel, a.set_ylabel)):
            label = get()
            for unit, new in (("(rpm)", "(krpm)"), ("(Hz)", "(kHz)")):
                if label.endswith(unit):
                    axis.set_major_formatter(kilo)
                    put(label[: -len(unit)] + new)
    return axes


def inertial_crossings(result: SolidCampbell) -> list[tuple[str, str, float]]:
    """Speeds where a bending branch's inertial frequency equals the speed.

    Linear interpolation between grid speeds.  Forward branches (label ``F``)
    cross at the rotating-frame critical speeds; the backward crossings are
    an artefact of reading the rotating system in the inertial frame.

    Parameters
    ----------
    result : SolidCampbell
        A tracked diagram.

    Returns
    -------
    list of (label, kind, speed)

    Examples
    --------
    >>> inertial_crossings.__name__
    'inertial_crossings'
    """
    W = result.speeds
    f = result.inertial_frequencies
    out = []
    for j, (label, kind) in enumerate(zip(result.sweep.labels, result.kinds, strict=True)):
        if not kind.startswith("bending"):
            continue
        d = f[:, j] - W
        ok = np.isfinite(d[:-1]) & np.isfinite(d[1:]) & (d[:-1] * d[1:] < 0)
        for k in np.nonzero(ok)[0]:
            out.append((label, kind, float(W[k] - d[k] * (W[k + 1] - W[k]) / (d[k + 1] - d[k]))))
    return sorted(out, key=lambda r: r[2])


def campbell(model: SolidModel, speeds, count: int = 8, modes: int = 30) -> SolidCampbell:
    """Track ``count`` branches of the reduced 3-D model over ``speeds``.

    Parameters
    ----------
    model : SolidModel
        The model.
    speeds : array_like of float, or Quantity
        Strictly increasing spin speeds (plain floats nondimensional).
    count : int
        Branches tracked.
    modes : int
        Stationary modes of the reduction.

    Returns
    -------
    SolidCampbell

    Examples
    --------
    >>> from gyrorotor.model.geometry import Material
    >>> from gyrorotor.model.sections import Rectangle
    >>> from gyrorotor.solid.model import SolidModel
    >>> m = SolidModel.from_geometry(Rectangle(4e-3, 5e-3), 0.04,
    ...                              Material(70e9, 26.3e9, 2700.0), element_size=4e-3)
    >>> c = m.campbell([0.0, 0.5, 1.0], count=2, modes=8)
    >>> c.kinds
    ('bending-1', 'bending-2')
    """
    from gyrorotor.solid.modes import classify

    grid = check_speeds(np.atleast_1d(model.speed(speeds, "speeds")))
    red = model.reduced(modes)
    result = sweep(red, grid, branches=count)
    lam0, vec = red.eig(float(grid[0]))
    kinds = []
    for j in range(count):
        k = int(np.argmin(np.abs(lam0 - result.eigenvalues[0, j])))
        kinds.append(classify(model, red.basis @ vec[: red.ndof, k]))
    return SolidCampbell(result, tuple(kinds))


def comparison_plot(solid: SolidCampbell, beam: SpeedSweep, frame: str = "inertial", ax=None):
    """3-D (dashed red) and beam (solid black) branches over speed, Fig. 4.6 style.

    Parameters
    ----------
    solid : SolidCampbell
        3-D diagram.
    beam : SpeedSweep
        Galerkin diagram of the same geometry.
    frame : {"rotating", "inertial"}
        Frame of the frequencies.
    ax : matplotlib Axes, optional
        Axes to draw on.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> comparison_plot.__name__
    'comparison_plot'
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    f3 = solid.inertial_frequencies if frame == "inertial" else solid.frequencies
    fb = beam.frequencies_in(frame)

    def broken(f):  # no vertical lines where a branch changes orbit (inertial jumps)
        f = f.copy()
        jump = np.abs(np.diff(f, axis=0)) > 1.5
        f[1:][jump] = np.nan
        return f

    for j, col in enumerate(broken(fb).T):
        ax.plot(beam.speeds, col, "k-", lw=1.2, label="beam (Galerkin)" if j == 0 else None)
    for j, col in enumerate(broken(f3).T):
        ax.plot(solid.speeds, col, "r--", lw=1.2,
                label="3-D solid (rotating frame, reduced)" if j == 0 else None)
    if frame == "inertial":
        ax.plot(solid.speeds, solid.speeds, "b:", lw=1, label="omega = W")
    hz = solid.sweep.params.scales.frequency / (2 * np.pi)
    ax.set_xlabel(f"spin speed W (nondimensional, Eq. 2.10; 1 = {hz:.0f} Hz)")
    ax.set_ylabel(f"{frame}-frame frequency (nondimensional; 1 = {hz:.0f} Hz)")
    ax.legend(fontsize=8)
    return ax
