"""Figures of gyrorotor results (matplotlib).

Every function takes a result object and an optional Axes (or array of
Axes), draws, and returns what it drew on.  Result objects call these from
their ``.plot()`` methods.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from gyromembrane.style import STATE_STYLES, end_labels, frequency_factor, legend, styled

if TYPE_CHECKING:
    from gyrorotor.analysis.modes import Modes
    from gyrorotor.analysis.stability import StabilityMap, StabilityRegions
    from gyrorotor.analysis.sweep import SpeedSweep

__all__ = [
    "campbell_plot",
    "chi_plot",
    "locus_plot",
    "modes_plot",
    "regions_plot",
    "stability_map_plot",
]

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


@styled
def modes_plot(
    result: Modes, ax: np.ndarray | None = None, modes: tuple[int, ...] = (0, 1)
) -> np.ndarray:
    """Complex mode shapes as in Fig. 2.3: one column per mode.

    Rows: displacements u1, u2; rotations theta1, theta2; shear strains
    eps13, eps23.  The first quantity of a panel is blue (real part solid,
    imaginary dashed), the second vermilion (real dash-dot, imaginary dotted);
    parts that vanish (below 1e-9 of the panel's largest value) or repeat a
    drawn curve (circular orbits) are not drawn but named above the panel
    ("Im u1 = Re u2 = 0; Im u2 = Re u1").  One legend per row, on the right.

    Parameters
    ----------
    result : Modes
        Result of :func:`gyrorotor.analysis.modes.modes`.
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
    >>> from gyrorotor.analysis.modes import modes
    >>> from gyrorotor.model.params import SYMMETRIC
    >>> axes = modes_plot(modes(SYMMETRIC, 1.5, n=10))
    >>> axes.shape
    (3, 2)
    """
    import matplotlib.pyplot as plt

    from gyromembrane.style import COLOURS

    cols = tuple(int(k) for k in modes)
    if not cols:
        raise ValueError("modes must name at least one mode index")
    nmodes = result.frequencies.size
    for k in cols:
        if not 0 <= k < nmodes:
            raise ValueError(f"mode index {k} is invalid: must be in [0, {nmodes})")
    if ax is None:
        fig, ax = plt.subplots(
            3, len(cols), figsize=(3.3 * len(cols) + 1.3, 6.4), sharex=True, squeeze=False,
        )
    ax = np.asarray(ax, dtype=object).reshape(3, len(cols))
    # first quantity blue, second vermilion; real parts solid/dash-dot, imaginary dashed/dotted
    styles = (((COLOURS[0], "-"), (COLOURS[0], "--")), ((COLOURS[1], "-."), (COLOURS[1], ":")))
    for j, k in enumerate(cols):
        lam = result.mode_eigenvalues[k]
        for i, (names, ylabel) in enumerate(_ROWS):
            a = ax[i, j]
            data = [getattr(result, name)[:, k] for name in names]
            peak = max(float(np.abs(d).max()) for d in data) or 1.0
            zero, same, drawn = [], [], []
            for name, d, pair in zip(names, data, styles, strict=True):
                for part, (colour, ls), tag in ((d.real, pair[0], "Re"), (d.imag, pair[1], "Im")):
                    label = f"{tag} ${_LABEL[name]}$"
                    twin = [lab for lab, q in drawn if np.abs(part - q).max() <= 1e-9 * peak]
                    if np.abs(part).max() <= 1e-9 * peak:  # vanishing part: say so, no line
                        zero.append(label)
                    elif twin:  # the same curve as one already drawn (a circular orbit)
                        same.append(f"{label} = {twin[0]}")
                    else:
                        a.plot(result.x, part, color=colour, ls=ls, label=label)
                        drawn.append((label, part))
                        continue
                    a.plot([], [], color=colour, ls=ls, label=label)
            note = "; ".join(([" = ".join(zero) + " = 0"] if zero else []) + same)
            if i == 0:
                value = f"j{lam.imag:.4g}"
                if result.mode_stability[k] != "stable":
                    value = f"{lam.real:.4g} + {value}"
                title = f"mode {k + 1}: $\\lambda$ = {value}, {result.direction[k]}"
                a.set_title(title + (f"\n{note}" if note else ""))
            elif note:
                a.set_title(note, fontsize="small")
            a.set_ylabel(ylabel)
            if i == 2:
                a.set_xlabel("$x_3 = X_3/L$ (-)")
            if j == len(cols) - 1:
                a.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                         fontsize="small")
    return ax


# --- speed sweeps (issue 7) ---------------------------------------------------------------
_STATE_COLOURS = {k: v["color"] for k, v in STATE_STYLES.items()}


_SYMBOL = {"alpha": "$\\alpha$", "kappa": "$\\kappa$", "mu": "$\\mu$", "eta": "$\\eta$",
           "d": "$d$", "nu11": "$\\nu_{11}$", "nu22": "$\\nu_{22}$"}


def _units(params) -> tuple[float, float, str, str, str]:
    """(speed factor, frequency factor, speed label, frequency label, rate label)."""
    scales = getattr(params, "scales", None)
    if scales is None:
        return (
            1.0, 1.0, "spin speed $\\hat\\Omega$ (-)", "frequency $\\omega$ (-)",
            "growth rate Re $\\lambda$ (-)",
        )
    rpm, hz = frequency_factor(scales)
    return rpm, hz, "spin speed (rpm)", "frequency (Hz)", "growth rate Re $\\lambda$ (1/s)"


def _states(result: SpeedSweep) -> np.ndarray:
    lam = result.eigenvalues
    tol = 1e-10 * max(1.0, float(np.nanmax(np.abs(lam))))
    out = np.full(lam.shape, "stable", dtype=object)
    unstable = ~result.stable
    out[unstable & (np.abs(lam.imag) <= tol)] = "divergence"
    out[unstable & (np.abs(lam.imag) > tol)] = "flutter"
    return out


def _axes_pair(ax):
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(2, 1, figsize=(6.5, 6.2), sharex=True, height_ratios=(3, 1))
    ax = np.asarray(ax, dtype=object).ravel()
    if ax.size != 2:
        raise ValueError(f"ax must hold 2 Axes (frequency, real part), got {ax.size}")
    return ax


@styled
def campbell_plot(result: SpeedSweep, frame: str = "rotating", ax=None) -> np.ndarray:
    """Campbell diagram as in Fig. 2.2: frequencies (top) and real parts (bottom).

    Each branch is one blue line, labelled at its right end; where it diverges
    (green, dashed) or flutters (vermilion, dash-dot) a thick line is drawn over
    it from its first unstable grid point, and the lower panel shades the
    interpolated instability intervals.  Triangles mark the critical speeds.
    In the inertial frame the line ``omega = W`` is dashed; forward branches
    meet it at the critical speeds.  Hz and rpm when ``result.params.scales``
    is set.  The legend sits above the axes.

    Parameters
    ----------
    result : SpeedSweep
        Result of :func:`gyrorotor.analysis.sweep.sweep`.
    frame : {"rotating", "inertial"}
        Frame of the frequencies.
    ax : array of 2 Axes, optional
        Frequency and real-part Axes; a new figure when omitted.

    Returns
    -------
    ndarray of Axes, shape (2,)

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from gyrorotor import SYMMETRIC
    >>> from gyrorotor.analysis.sweep import sweep
    >>> campbell_plot(sweep(SYMMETRIC, [0.0, 1.0, 2.0], n=6, branches=4)).shape
    (2,)
    """
    freq = result.frequencies_in(frame)
    if frame == "inertial":  # no vertical connectors where the orbit type flips
        flip = np.diff(np.sign(result.orbit), axis=0, prepend=np.sign(result.orbit[:1])) != 0
        freq = np.where(flip, np.nan, freq)
    ax = _axes_pair(ax)
    sx, sf, xlabel, flabel, rlabel = _units(result.params)
    rate = sf * 2 * np.pi  # 1/s per nondimensional rate
    W = result.speeds * sx
    states = _states(result)
    # every branch one continuous line; unstable stretches drawn over it, thick, in
    # the colour and line style of their state, from their first unstable grid point
    stable = states == "stable"
    near = stable | np.vstack([stable[1:], stable[-1:]]) | np.vstack([stable[:1], stable[:-1]])
    for a, values, scale in ((ax[0], freq, sf), (ax[1], result.growth_rates, rate)):
        a.plot(W, np.where(near, values, np.nan) * scale, color=STATE_STYLES["stable"]["color"],
               lw=1.0, ls="-")
        for state in ("divergence", "flutter"):
            mask = states == state
            if mask.any():
                a.plot(W, np.where(mask, values, np.nan) * scale, lw=2.4, marker=".",
                       ms=5, **STATE_STYLES[state])  # markers: single unstable points show
    handles = [ax[0].plot([], [], lw=2.4 if k != "stable" else 1.0,
                          marker="." if k != "stable" else None, label=k, **v)[0]
               for k, v in STATE_STYLES.items()]
    crit = np.asarray(result.critical_speeds)
    if crit.size:
        y = crit * sf if frame == "inertial" else np.zeros_like(crit)
        handles.append(ax[0].plot(crit * sx, y, ls="none", marker="v", color="k", ms=5,
                                  clip_on=False, label="critical speed", zorder=5)[0])
    if frame == "inertial":
        handles.append(ax[0].plot(W, result.speeds * sf, "k--", lw=0.8,
                                  label="$\\omega = \\hat\\Omega$")[0])
        handles.append(ax[0].plot([], [], " ", label="gaps: mixed orbit (no single\n"
                                  "inertial frequency)")[0])
    for a, b in result.divergence:
        ax[1].axvspan(a * sx, b * sx, color=STATE_STYLES["divergence"]["color"], alpha=0.15, lw=0)
    for a, b in result.flutter:
        ax[1].axvspan(a * sx, b * sx, color=STATE_STYLES["flutter"]["color"], alpha=0.15, lw=0)
    ax[0].set_ylabel(f"{frame}-frame {flabel}")
    ax[0].set_ylim(bottom=0)
    ax[0].set_xlim(W[0], W[-1])
    end_labels(ax[0], W, freq * sf, result.labels, fontsize="x-small")
    ax[0].legend(handles=handles, loc="lower left", bbox_to_anchor=(0.0, 1.02), ncol=3,
                 borderaxespad=0.0, fontsize="small")
    ax[1].set_ylabel(rlabel)
    ax[1].set_xlabel(xlabel)
    return ax


def _pick(result: SpeedSweep, labels) -> list[int]:
    if labels is None:
        return list(range(len(result.labels)))
    return [result.branch(lab) for lab in labels]


@styled
def locus_plot(result: SpeedSweep, labels=None, ax=None):
    """Eigenvalue loci in the complex plane as in Fig. 2.12(b, d, f).

    Circles mark the first speed, crosses the last; an arrow on each branch
    points towards increasing speed.  Colours and line styles as in
    :func:`campbell_plot`; branch labels at the first speed, kept apart.

    Parameters
    ----------
    result : SpeedSweep
        Result of :func:`gyrorotor.analysis.sweep.sweep`.
    labels : sequence of str, optional
        Branches to draw (default: all tracked).
    ax : Axes, optional
        Axes to draw on.

    Returns
    -------
    Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from gyrorotor import ASYMMETRIC
    >>> from gyrorotor.analysis.sweep import sweep
    >>> s = sweep(ASYMMETRIC, [1.5, 2.0, 2.5], n=6, branches=2)
    >>> locus_plot(s, labels=["1F"]).get_xlabel().startswith("Re")
    True
    """
    import matplotlib.pyplot as plt

    cols = _pick(result, labels)
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 4.8))
    _, sf, _, _, _ = _units(result.params)
    scale = sf * 2 * np.pi if result.params.scales is not None else 1.0
    unit = "(1/s)" if result.params.scales is not None else "(-)"
    states = _states(result)
    lam = result.eigenvalues * scale
    span = float(np.nanmax(np.abs(lam[:, cols]))) if cols else 1.0
    for j in cols:
        z = lam[:, j]
        seg = states[1:, j]  # state of the segment from point k to k + 1
        step = np.abs(np.diff(z))
        typical = float(np.median(step[step > 0])) if np.any(step > 0) else 0.0
        jump = step > 8 * typical  # a coarse speed step, not a path: thin dotted
        kind = np.where(jump, "jump", seg)
        cuts = np.flatnonzero(kind[1:] != kind[:-1]) + 1
        for lo, hi in zip(np.r_[0, cuts], np.r_[cuts, seg.size], strict=True):
            style = dict(STATE_STYLES[seg[lo]])
            if jump[lo]:
                style.update(ls=":", lw=0.8)
            ax.plot(z.real[lo : hi + 1], z.imag[lo : hi + 1], **style)
        ax.plot(z.real[0], z.imag[0], "o", mfc="none", color="k", ms=5)
        ax.plot(z.real[-1], z.imag[-1], "x", color="k", ms=5)
        arc = np.concatenate([[0.0], np.cumsum(np.where(jump, 0.0, step))])
        if z.size > 2 and arc[-1] > 0:  # the arrow half way along the path
            k = min(int(np.searchsorted(arc, 0.5 * arc[-1])), z.size - 2)
            ax.annotate("", xy=(z.real[k + 1], z.imag[k + 1]), xytext=(z.real[k], z.imag[k]),
                        arrowprops={"arrowstyle": "-|>", "color": "k", "lw": 0.8})
    _label_points(ax, [lam[0, j] for j in cols], [result.labels[j] for j in cols], span)
    w0, w1 = result.speeds[0], result.speeds[-1]
    handles = [ax.plot([], [], label=k, **v)[0] for k, v in STATE_STYLES.items()]
    handles += [
        ax.plot([], [], "o", mfc="none", color="k", label=f"$\\hat\\Omega$ = {w0:g}")[0],
        ax.plot([], [], "x", color="k", label=f"$\\hat\\Omega$ = {w1:g}")[0],
        ax.plot([], [], " ", label="arrows: increasing speed")[0],
        ax.plot([], [], ":", color="0.3", lw=0.8, label="jump between speeds")[0],
    ]
    legend(ax, handles=handles, outside=True)
    ax.set_xlabel(f"Re $\\lambda$ {unit}")
    ax.set_ylabel(f"Im $\\lambda$ {unit}")
    return ax


def _label_points(ax, points, labels, span: float) -> None:
    """Branch labels next to their start points, moved apart when closer than 4 %."""
    placed: list[complex] = []
    for z, text in sorted(zip(points, labels, strict=True), key=lambda p: p[0].imag):
        pos = complex(z)
        while any(abs(pos - q) < 0.04 * span for q in placed):
            pos += 0.045j * span
        placed.append(pos)
        ax.annotate(text, (z.real, z.imag), xytext=(pos.real, pos.imag), fontsize="small",
                    ha="left", va="bottom")


@styled
def chi_plot(result: SpeedSweep, labels=None, ax=None):
    """Shear strain energy ratio chi (Eq. 2.25) versus speed, as in Fig. 2.5.

    Parameters
    ----------
    result : SpeedSweep
        Result of :func:`gyrorotor.analysis.sweep.sweep`.
    labels : sequence of str, optional
        Branches to draw (default: all tracked).
    ax : Axes, optional
        Axes to draw on.

    Returns
    -------
    Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from gyrorotor import SYMMETRIC
    >>> from gyrorotor.analysis.sweep import sweep
    >>> chi_plot(sweep(SYMMETRIC, [0.0, 1.0], n=6, branches=2)).get_ylabel()[:12]
    'shear strain'
    """
    import matplotlib.pyplot as plt

    from gyromembrane.style import curve_styles

    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 4.2))
    sx, _, xlabel, _, _ = _units(result.params)
    cols = _pick(result, labels)
    styles = curve_styles(len(cols), markers=len(cols) > 4)
    for j, style in zip(cols, styles, strict=True):
        ax.plot(result.speeds * sx, result.chi[:, j], label=result.labels[j], **style)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("shear strain energy ratio $\\chi$ (-)")
    ax.set_ylim(0, 1)
    legend(ax, outside=True, ncol=1 if len(cols) <= 12 else 2)
    return ax


@styled
def stability_map_plot(result: StabilityMap, ax=None):
    """Critical speeds (black lines) and instability intervals versus a parameter (Fig. 2.10).

    At each parameter value, a vertical bar spans each divergence interval
    (green, wide) and each flutter interval (vermilion, narrow), with a marker
    at its middle so that narrow flutter bubbles stay visible.  The legend is
    outside the axes.

    Parameters
    ----------
    result : StabilityMap
        Result of :func:`gyrorotor.analysis.stability.stability_map`.
    ax : Axes, optional
        Axes to draw on.

    Returns
    -------
    Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from gyrorotor import ASYMMETRIC
    >>> from gyrorotor.analysis.stability import stability_map
    >>> m = stability_map(ASYMMETRIC, "alpha", [1.2, 1.5], [0.0, 2.0, 3.0], n=6)
    >>> stability_map_plot(m).get_xlabel()
    '$\\\\alpha$ (-)'
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 4.6))
    sx, _, ylabel, _, _ = _units(result.params)
    x = result.values
    crit = result.critical_speeds
    for k in range(crit.shape[1]):
        ax.plot(x, crit[:, k] * sx, "k-", lw=0.9, label="critical speeds" if k == 0 else None)
    for kind, lw, marker in (("divergence", 5, "o"), ("flutter", 2.2, "d")):
        xs, lo, hi = [], [], []
        for v, res in zip(x, result.results, strict=True):
            for a, b in getattr(res, kind):
                xs.append(v)  # at the parameter value itself: the bar widths tell them apart
                lo.append(a * sx)
                hi.append(b * sx)
        xs_, lo_, hi_ = np.array(xs), np.array(lo), np.array(hi)
        colour = STATE_STYLES[kind]["color"]
        ax.vlines(xs_, lo_, hi_, colors=colour, lw=lw, alpha=0.7)
        ax.plot(xs_, 0.5 * (lo_ + hi_), ls="none", marker=marker, ms=3.5, mfc="white",
                color=colour, label=f"{kind} interval (bar), its middle (marker)")
    symbol = _SYMBOL.get(result.parameter, result.parameter)
    ax.set_xlabel(f"{symbol} (-)")  # every mapped parameter is nondimensional
    ax.set_ylabel(ylabel)
    legend(ax, outside=True)
    return ax


@styled
def regions_plot(result: StabilityRegions, ax=None):
    """Divergence (green) and flutter (red) intervals along the speed axis, critical speeds as
    ticks.

    Parameters
    ----------
    result : StabilityRegions
        Result of :func:`gyrorotor.analysis.stability.stability_regions`.
    ax : Axes, optional
        Axes to draw on.

    Returns
    -------
    Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from gyrorotor import ASYMMETRIC
    >>> from gyrorotor.analysis.stability import stability_regions
    >>> regions_plot(stability_regions(ASYMMETRIC, [0.0, 1.5, 3.0], n=6)).get_yticks().tolist()
    [0.0, 1.0]
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 2.0))
    for row, kind in enumerate(("divergence", "flutter")):
        spans = [(a, b - a) for a, b in getattr(result, kind)]
        ax.broken_barh(spans, (row - 0.3, 0.6), color=_STATE_COLOURS[kind])
    ax.vlines(result.critical_speeds, -0.5, 1.5, color="k", lw=0.8, label="critical speeds")
    legend(ax, outside=True)
    ax.set_yticks([0.0, 1.0], ["divergence", "flutter"])
    ax.set_xlim(*result.speeds)
    ax.set_xlabel("spin speed $\\hat\\Omega$ (-)")
    ax.grid(False, axis="y")
    return ax
