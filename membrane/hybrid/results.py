"""Result objects and plots of the hybrid actuator (Figs. 5.14 and 5.16 style)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from gyromembrane.style import styled
from membrane._checks import instance, integer

__all__ = ["HybridBranch", "HybridPoint", "HybridProfile", "hybrid_plot", "hybrid_profile_plot"]


@runtime_checkable
class HybridLike(Protocol):
    """What the results need of a :class:`~membrane.hybrid.model.HybridMembrane`.

    A protocol, so that this module does not import the model that builds it.
    """

    def fold(self) -> Any: ...

    def branch(self) -> Any: ...


@dataclass(frozen=True)
class HybridPoint:
    """One equilibrium of the hybrid actuator.

    Attributes
    ----------
    stretch : float
        Active (equibiaxial) stretch.
    phi, voltage : float
        Nondimensional (Eq. 5.6) and SI (V) voltage.
    stable : bool
        ``d phi / d stretch > 0`` (stable under voltage control).
    taut : bool
        Both principal stresses tensile everywhere (membrane theory valid).
    interface_radial_stretch, ring_radial_stretch : float
        ``lam_r`` just outside the interface and at the ring.
    interface_force : float
        Radial force the annulus exerts on the active disk (N).
    stretch_error : float
        Estimated error of the annulus stretches (``lam_r(R1+)`` and the profile);
        for ``method="shooting"`` the nominal CVODES tolerance.
    voltage_error : float
        The resulting error of ``voltage`` (V).

    Examples
    --------
    >>> import membrane as m
    >>> h = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0)
    >>> f = h.fold()
    >>> round(f.voltage / 1e3, 2), f.stable, f.taut
    (6.54, False, True)
    """

    stretch: float
    phi: float
    voltage: float
    stable: bool
    taut: bool
    interface_radial_stretch: float
    ring_radial_stretch: float
    interface_force: float
    stretch_error: float = 0.0
    voltage_error: float = 0.0


@dataclass(frozen=True)
class HybridProfile:
    """Radial profiles at one equilibrium; ``radius`` is the undeformed R (m), 0 to R2.

    ``.plot(ax=None)`` draws lam_r, lam_t (and lam_z) versus R (Fig. 5.14 style).

    Parameters
    ----------
    voltage, phi : float
        SI (V) and nondimensional voltage.
    stretch : float
        Active stretch.
    radius : ndarray
        Undeformed radii R (m), 0 to R2.
    lam_r, lam_t, lam_z : ndarray
        Radial, hoop and axial stretch at ``radius``.
    s_r, s_t : ndarray
        Nominal radial and hoop stresses over mu.
    active_radius : float
        Undeformed electrode radius R1 (m).
    taut, stable : bool
        Both principal stresses tensile; stable under voltage control.
    stretch_error : float
        Estimated error of the stretches: of the active stretch found for the
        voltage and of the annulus profile (nominal CVODES tolerance for
        ``method="shooting"``).

    Examples
    --------
    >>> import membrane as m
    >>> h = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0)
    >>> p = h.profile(voltage=4e3)
    >>> round(p.stretch, 2), round(float(p.lam_t[-1]), 9)  # lam_t = prestretch at the ring
    (2.14, 2.0)
    """

    voltage: float
    phi: float
    stretch: float
    radius: np.ndarray
    lam_r: np.ndarray
    lam_t: np.ndarray
    lam_z: np.ndarray
    s_r: np.ndarray
    s_t: np.ndarray
    active_radius: float
    taut: bool
    stable: bool
    stretch_error: float = 0.0

    def plot(self, ax: Any = None) -> Any:
        """Draw the profiles (:func:`hybrid_profile_plot`); returns the Axes.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw into, or an (upper, lower) pair (a new two-panel figure if None).

        Returns
        -------
        matplotlib.axes.Axes
            The lower (lambda_z) Axes of a new figure, else ``ax``.

        Examples
        --------
        >>> import membrane as m
        >>> h = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0)
        >>> h.profile(voltage=4e3).plot().get_ylabel()
        'stretch $\\\\lambda_z$ (-)'
        """
        return hybrid_profile_plot([self], ax=ax)


@dataclass(frozen=True)
class HybridBranch:
    """Equilibrium branch of the hybrid actuator, parametrised by the active stretch.

    Attributes
    ----------
    stretch, phi, voltage : ndarray
        Active stretch, nondimensional and SI (V) voltage.
    stable, taut : ndarray of bool
        Stability under voltage control, and tension everywhere.
    interface_radial_stretch, ring_radial_stretch, interface_force : ndarray
        ``lam_r(R1+)``, ``lam_r(R2)`` and the interface radial force (N).
    radius : ndarray
        Undeformed radii (m) of the profile samples, 0 to R2.
    lam_r, lam_t : ndarray, shape (len(stretch), len(radius))
        Profiles at every branch point; ``lam_z = 1/(lam_r lam_t)``.
    fold, wrinkling : HybridPoint or None
        Voltage maximum (snap-through) and first loss of tension.
    single_active_voltage : ndarray
        Voltage (V) of the single-active constant-force model (Eq. 5.8, chi from
        the same pre-stretch) at the same stretches (NaN where phi^2 < 0 cannot
        occur: it is >= 0 for stretch >= pre-stretch).
    single_active_fold : HybridPoint or None
        Snap-through of the single-active model (only stretch/voltage/phi are meaningful).
    prestretch, active_radius : float
        Pre-stretch and undeformed active radius (m).
    stretch_error, voltage_error : ndarray
        Estimated error of the annulus stretches at every point and of the
        voltage (V) that follows; ``HybridAccuracyWarning`` when a stretch error
        exceeds ``membrane.hybrid.spectral.COLLOCATION_TOL``.

    Examples
    --------
    >>> import membrane as m
    >>> h = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0)
    >>> b = h.branch()
    >>> bool(b.stable[0] and b.taut[0]), b.lam_r.shape[1] == b.radius.size
    (True, True)
    """

    stretch: np.ndarray
    phi: np.ndarray
    voltage: np.ndarray
    stable: np.ndarray
    taut: np.ndarray
    interface_radial_stretch: np.ndarray
    ring_radial_stretch: np.ndarray
    interface_force: np.ndarray
    radius: np.ndarray
    lam_r: np.ndarray
    lam_t: np.ndarray
    fold: HybridPoint | None
    wrinkling: HybridPoint | None
    single_active_voltage: np.ndarray
    single_active_fold: HybridPoint | None
    prestretch: float
    active_radius: float
    stretch_error: np.ndarray | None = None
    voltage_error: np.ndarray | None = None

    @property
    def lam_z(self) -> np.ndarray:
        """Axial stretch profiles ``1/(lam_r lam_t)``."""
        return 1.0 / (self.lam_r * self.lam_t)

    @property
    def valid(self) -> np.ndarray:
        """Points that are admissible membrane equilibria on the stable branch (stable and taut)."""
        return self.stable & self.taut

    @classmethod
    def from_points(cls, membrane: Any, points: list[HybridPoint], fold: HybridPoint | None,
                    wrinkling: HybridPoint | None) -> HybridBranch:
        """Assemble a branch from its points (profiles recomputed on a common grid).

        Parameters
        ----------
        membrane : HybridMembrane
            The actuator the points belong to.
        points : list of HybridPoint
            Branch points, sorted by stretch.
        fold, wrinkling : HybridPoint or None
            The fold and the wrinkling onset (also among ``points``), if found.

        Returns
        -------
        HybridBranch

        Examples
        --------
        >>> import membrane as m
        >>> h = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0)
        >>> m.HybridBranch.from_points(h, [h.fold()], h.fold(), None).stretch.size
        1
        """
        instance("HybridBranch.from_points", "membrane", membrane, HybridLike,
                 "a membrane.HybridMembrane")
        if not (isinstance(points, (list, tuple)) and points
                and all(isinstance(p, HybridPoint) for p in points)):
            raise TypeError(f"HybridBranch.from_points: points must be a non-empty list of "
                            f"HybridPoint, got {points!r}")
        for name, value in (("fold", fold), ("wrinkling", wrinkling)):
            if value is not None and not isinstance(value, HybridPoint):
                raise TypeError(f"HybridBranch.from_points: {name} must be a HybridPoint or "
                                f"None, got {value!r}")
        stretch = np.array([p.stretch for p in points])
        r_act = np.linspace(0.0, membrane.undeformed_active_radius, 25)[:-1]
        lam_r, lam_t = [], []
        for p in points:
            arr = membrane._profile_arrays(p.stretch, p.interface_radial_stretch)
            lam_r.append(np.concatenate([np.full(r_act.size, p.stretch), arr["lam_r"]]))
            lam_t.append(np.concatenate([np.full(r_act.size, p.stretch), arr["lam_t"]]))
            radius = np.concatenate([r_act, arr["R"]])
        mf = membrane.material.material_function
        chi = membrane.single_active_chi
        phi_s = np.sqrt(np.maximum((np.asarray(mf(stretch)) / 2 - chi) / stretch**3, 0.0))
        single_fold = _single_active_fold(membrane)
        return cls(
            stretch=stretch, phi=np.array([p.phi for p in points]),
            voltage=np.array([p.voltage for p in points]),
            stable=np.array([p.stable for p in points]), taut=np.array([p.taut for p in points]),
            interface_radial_stretch=np.array([p.interface_radial_stretch for p in points]),
            ring_radial_stretch=np.array([p.ring_radial_stretch for p in points]),
            interface_force=np.array([p.interface_force for p in points]),
            radius=radius, lam_r=np.array(lam_r), lam_t=np.array(lam_t), fold=fold,
            wrinkling=wrinkling, single_active_voltage=phi_s * membrane.voltage_scale,
            single_active_fold=single_fold, prestretch=membrane.prestretch,
            active_radius=membrane.undeformed_active_radius,
            stretch_error=np.array([p.stretch_error for p in points]),
            voltage_error=np.array([p.voltage_error for p in points]))

    def plot(self, ax: Any = None) -> Any:
        """Voltage-stretch curve against the single-active model (Fig. 5.16 style).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw into (a new figure if None).

        Returns
        -------
        matplotlib.axes.Axes

        Examples
        --------
        >>> import membrane as m
        >>> h = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0)
        >>> h.branch().plot().get_ylabel()
        'voltage $\\\\Phi$ (kV)'
        """
        return hybrid_plot(self, ax=ax)

    def plot_profiles(self, ax: Any = None, count: int = 5) -> Any:
        """Profiles lam_r, lam_t at ``count`` voltages of the stable taut branch (Fig. 5.14).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw into (a new figure if None).
        count : int
            Number of profiles (>= 1), evenly spread over the stable taut points.

        Returns
        -------
        matplotlib.axes.Axes

        Examples
        --------
        >>> import membrane as m
        >>> h = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0)
        >>> h.branch().plot_profiles(count=3).get_xlabel()
        'undeformed radius $R$ (mm)'
        """
        count = integer("HybridBranch.plot_profiles", "count", count, minimum=1)
        idx = np.flatnonzero(self.valid)
        if idx.size == 0:
            raise ValueError("HybridBranch.plot_profiles: the branch has no stable taut point")
        pick = idx[np.linspace(0, idx.size - 1, count).round().astype(int)]
        profiles = [
            HybridProfile(voltage=self.voltage[i], phi=self.phi[i], stretch=self.stretch[i],
                          radius=self.radius, lam_r=self.lam_r[i], lam_t=self.lam_t[i],
                          lam_z=self.lam_z[i], s_r=np.full_like(self.radius, np.nan),
                          s_t=np.full_like(self.radius, np.nan), active_radius=self.active_radius,
                          taut=bool(self.taut[i]), stable=bool(self.stable[i]))
            for i in pick
        ]
        return hybrid_profile_plot(profiles, ax=ax)


def _single_active_fold(membrane: Any) -> HybridPoint | None:
    """Snap-through of the constant-force model with the same pre-stretch (:func:`folds`)."""
    from membrane.actuator.equilibria import folds
    from membrane.actuator.membrane import CircularMembrane

    chi = membrane.single_active_chi
    single = CircularMembrane(membrane.material, chi=chi)
    through = [f for f in folds(single)
               if f.kind == "snap-through" and f.stretch > membrane.prestretch]
    if not through:
        return None
    f = through[0]
    return HybridPoint(stretch=f.stretch, phi=f.phi, voltage=f.phi * membrane.voltage_scale,
                       stable=False, taut=True, interface_radial_stretch=math.nan,
                       ring_radial_stretch=math.nan, interface_force=chi * membrane.force_scale)


@styled
def hybrid_plot(branch: HybridBranch, ax: Any = None) -> Any:
    """Voltage (kV) against active stretch: hybrid branch and single-active model (Fig. 5.16).

    Stable taut points solid, unstable dashed, non-taut (membrane theory invalid)
    dotted; fold and wrinkling onset marked.

    Parameters
    ----------
    branch : HybridBranch
        Result of ``HybridMembrane.branch()``.
    ax : matplotlib Axes, optional
        Axes to draw into (a new figure if None).

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> import membrane as m
    >>> ax = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0).branch().plot()
    >>> ax.get_xlabel()
    'active stretch $\\\\lambda$ (-)'
    """
    from membrane.plotting import _axes

    instance("hybrid_plot", "branch", branch, HybridBranch, "a membrane.HybridBranch")
    ax = _axes(ax)
    kv = branch.voltage / 1e3
    for mask, style, label in ((branch.valid, "-", "hybrid, stable"),
                               (~branch.stable & branch.taut, "--", "hybrid, unstable"),
                               (~branch.taut, ":", "hybrid, not taut")):
        if mask.any():
            ax.plot(np.where(mask, branch.stretch, np.nan), np.where(mask, kv, np.nan),
                    color="#0072B2", ls=style, label=label)
    sa = branch.single_active_voltage / 1e3
    ax.plot(branch.stretch, sa, "k-", lw=0.8, label="single active, constant force")
    if branch.fold is not None:
        ax.plot(branch.fold.stretch, branch.fold.voltage / 1e3, "o", color="#D55E00",
                label=f"fold {branch.fold.voltage / 1e3:.2f} kV")
    if branch.wrinkling is not None:
        ax.plot(branch.wrinkling.stretch, branch.wrinkling.voltage / 1e3, "s", color="#E69F00",
                label=f"wrinkling onset {branch.wrinkling.voltage / 1e3:.2f} kV")
    if branch.single_active_fold is not None:
        f = branch.single_active_fold
        ax.plot(f.stretch, f.voltage / 1e3, "kx",
                label=f"single-active fold {f.voltage / 1e3:.2f} kV")
    ax.set_xlabel(r"active stretch $\lambda$ (-)")
    ax.set_ylabel(r"voltage $\Phi$ (kV)")
    ax.set_title(rf"hybrid actuator, pre-stretch $\Lambda_0$ = {branch.prestretch:g}")
    from gyromembrane.style import legend

    legend(ax)
    return ax


@styled
def hybrid_profile_plot(profiles: list[HybridProfile], ax: Any = None) -> Any:
    """lam_r (solid), lam_t (dashed), lam_z (dotted) against undeformed R (mm) (Fig. 5.14).

    One colour per voltage; on a new figure lam_z gets its own lower panel (it
    is small) and the active/passive interface is marked in both.

    Parameters
    ----------
    profiles : list of HybridProfile
        Profiles to draw, one colour each.
    ax : matplotlib Axes or pair of Axes, optional
        Axes to draw into, or (upper, lower) Axes for lam_r, lam_t and lam_z
        (a new two-panel figure if None).

    Returns
    -------
    matplotlib Axes
        The lam_z (lower) Axes.

    Examples
    --------
    >>> import membrane as m
    >>> ax = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0).profile(voltage=5e3).plot()
    >>> ax.get_xlabel()
    'undeformed radius $R$ (mm)'
    """

    if not (isinstance(profiles, (list, tuple)) and profiles
            and all(isinstance(p, HybridProfile) for p in profiles)):
        raise TypeError(f"hybrid_profile_plot: profiles must be a non-empty list of "
                        f"membrane.HybridProfile, got {profiles!r}")
    import matplotlib.pyplot as plt

    from gyromembrane.style import COLOURS, legend

    if ax is None:  # lam_z is small: its own panel so that the curves can be told apart
        _, (top, ax) = plt.subplots(2, 1, figsize=(6.4, 5.2), sharex=True,
                                    height_ratios=(2, 1))
    elif np.ndim(np.asarray(ax, dtype=object)) == 1 and len(ax) == 2:
        top, ax = ax
    else:
        top = ax
    handles = []
    for i, p in enumerate(profiles):
        c = COLOURS[i % len(COLOURS)]
        mm = p.radius * 1e3
        handles += top.plot(mm, p.lam_r, color=c, ls="-", label=f"{p.voltage / 1e3:.2f} kV")
        top.plot(mm, p.lam_t, color=c, ls="--")
        ax.plot(mm, p.lam_z, color=c, ls=":", marker="os^vD"[i % 5], markevery=0.12, ms=3.5)
    interface = profiles[0].active_radius * 1e3
    for a in {id(top): top, id(ax): ax}.values():
        a.axvline(interface, color="0.5", lw=0.8, ls=(0, (1, 1)))
    handles += [top.plot([], [], color="k", ls=ls, label=lab)[0] for ls, lab in
                (("-", r"$\lambda_r$"), ("--", r"$\lambda_\theta$"), (":", r"$\lambda_z$"))]
    handles.append(top.plot([], [], color="0.5", lw=0.8, ls=(0, (1, 1)),
                            label=f"active/passive\ninterface R = {interface:.3g} mm")[0])
    ax.set_xlabel("undeformed radius $R$ (mm)")
    if top is ax:
        ax.set_ylabel("stretch (-)")
    else:
        top.set_ylabel(r"stretch $\lambda_r$, $\lambda_\theta$ (-)")
        ax.set_ylabel(r"stretch $\lambda_z$ (-)")
    legend(top, handles=handles, outside=True)
    return ax
