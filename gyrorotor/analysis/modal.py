"""Modal properties shared by :func:`gyrorotor.analysis.modes.modes` and the speed sweeps.

Pure functions of eigenvalues, eigenvectors and complex mode shapes:

- :func:`classify_stability`: stable / divergence / flutter per eigenvalue;
- :func:`select_modes`: one eigenvalue per conjugate pair (one per mode);
- :func:`shear_energy_ratio`: chi of Eq. 2.25 for generalised eigenvectors;
- :func:`orbit_ratio`, :func:`orbit_direction`: forward / backward orbits;
- :func:`normalise_modes`: the dissertation's normalisation (max |u1| = 0.5).

Orbit convention.  A mode ``q e^{lambda t} + cc`` with ``omega = Im(lambda) > 0``
moves a material point at station x along ``u1(t) = 2 Re(a e^{j omega t})``,
``u2(t) = 2 Re(b e^{j omega t})`` with ``a = u1(x)``, ``b = u2(x)`` complex.  Its
time-averaged angular momentum about the undeformed axis, ``u1 u2. - u2 u1.``,
is ``-4 omega Im(conj(a) b)``.  The orbit is *forward* (the point moves with the
spin, counter-clockwise about +E3) when ``Im(conj(a) b) < 0``, e.g.
``b = -j a`` (Sec. 2.3.2: ``u2 = -j u``, eigenvalue ``j0.358``), and
*backward* when it is > 0.  :func:`orbit_ratio` scales this to
``r = -2 Im(conj(a) b) / (|a|^2 + |b|^2)`` in [-1, 1]: +1 is a circular
forward orbit, -1 circular backward, 0 a straight line ("planar", also used
where the point does not move, e.g. at the clamp, and for real eigenvalues).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from gyrorotor.model.discretisation import Discretisation

__all__ = [
    "Orbit",
    "Stability",
    "classify_stability",
    "inertial_frequency",
    "normalise_modes",
    "orbit_direction",
    "orbit_ratio",
    "select_modes",
    "shear_energy_ratio",
]

Orbit = Literal["forward", "backward", "planar"]
Stability = Literal["stable", "divergence", "flutter"]


def _finite_eigenvalues(eigenvalues: object) -> np.ndarray:
    try:
        ev = np.asarray(eigenvalues, dtype=complex)
    except (TypeError, ValueError):
        raise TypeError(f"eigenvalues must be complex numbers, got {eigenvalues!r}") from None
    if not np.all(np.isfinite(ev)):
        raise ValueError(f"eigenvalues={ev!r} is invalid: must be finite")
    return ev


def _tolerance(eigenvalues: np.ndarray, rtol: float) -> np.ndarray:
    if not (np.isfinite(rtol) and 0 < rtol < 1):
        raise ValueError(f"rtol={rtol!r} is invalid: must be in (0, 1)")
    return rtol * np.maximum(np.abs(eigenvalues), 1.0)


def classify_stability(eigenvalues: np.ndarray, rtol: float = 1e-6) -> np.ndarray:
    """Stability class of each first-order eigenvalue.

    The undamped gyroscopic system has a spectrum symmetric about both axes,
    so an eigenvalue off the imaginary axis always has a growing partner; the
    class therefore uses ``|Re(lambda)|``: "stable" when
    ``|Re| <= rtol max(|lambda|, 1)``, otherwise "divergence" if the
    eigenvalue is real to the same tolerance and "flutter" if not.

    Parameters
    ----------
    eigenvalues : array_like of complex
        First-order eigenvalues (nondimensional).
    rtol : float
        Relative tolerance in (0, 1).

    Returns
    -------
    ndarray of str
        "stable", "divergence" or "flutter", same shape as ``eigenvalues``.

    Examples
    --------
    >>> classify_stability([1j, 0.5, -0.5, 0.1 + 2j]).tolist()
    ['stable', 'divergence', 'divergence', 'flutter']
    """
    ev = _finite_eigenvalues(eigenvalues)
    tol = _tolerance(ev, rtol)
    out = np.full(ev.shape, "stable", dtype=object)
    unstable = np.abs(ev.real) > tol
    out[unstable & (np.abs(ev.imag) <= tol)] = "divergence"
    out[unstable & (np.abs(ev.imag) > tol)] = "flutter"
    return out.astype(str)


def select_modes(eigenvalues: np.ndarray) -> np.ndarray:
    """Indices of one eigenvalue per mode (conjugate pair), by frequency.

    ``eigenvalues`` must come from a real matrix (as ``scipy.linalg.eig`` of
    the state matrix gives them): complex ones in exact conjugate pairs, real
    ones with zero imaginary part.  Kept are those with ``Im > 0`` and, of
    the real ones (divergence pairs ``+-sigma``), the larger half.  So a
    system with ``ndof`` coordinates has ``ndof`` modes, sorted by ``Im``
    ascending (real ones first, then larger ``Re`` first among equal ``Im``).

    Parameters
    ----------
    eigenvalues : array_like of complex
        All first-order eigenvalues.

    Returns
    -------
    ndarray of int
        Indices into ``eigenvalues``.

    Examples
    --------
    >>> select_modes([2j, -2j, 0.3, -0.3, 5j, -5j]).tolist()
    [2, 0, 4]
    """
    ev = _finite_eigenvalues(eigenvalues)
    if ev.ndim != 1:
        raise ValueError(f"eigenvalues must be a 1-D array, got shape {ev.shape}")
    idx = np.arange(ev.size)
    real = idx[ev.imag == 0]
    real = real[np.argsort(-ev.real[real], kind="stable")][: (real.size + 1) // 2]
    chosen = np.concatenate([real, idx[ev.imag > 0]])
    order = np.lexsort((-ev.real[chosen], ev.imag[chosen]))
    return chosen[order]


def shear_energy_ratio(model: Discretisation, q: np.ndarray) -> np.ndarray:
    """Shear strain energy ratio chi (Eq. 2.25) of generalised vectors.

    ``chi = Re(q^H K_shear q) / Re(q^H K q)``: the share of the strain energy
    stored in shear.  Zero for ``kappa = inf``.

    Parameters
    ----------
    model : Discretisation
        Model whose coordinates ``q`` refers to.
    q : ndarray, shape (ndof,) or (ndof, k)
        Real or complex generalised vectors (columns).

    Returns
    -------
    float or ndarray, shape (k,)
        chi in [0, 1] for each column.

    Examples
    --------
    >>> import numpy as np
    >>> from gyrorotor.model.galerkin import galerkin
    >>> from gyrorotor.model.params import SYMMETRIC
    >>> model = galerkin(SYMMETRIC, n=10)
    >>> lam, vec = model.eig(0.0)
    >>> k = np.argmin(np.abs(lam - 1.8475j))
    >>> round(float(shear_energy_ratio(model, vec[:model.ndof, k])), 4)  # Sec. 2.3.2
    0.0322
    """
    arr = np.asarray(q)
    if arr.shape[:1] != (model.ndof,) or arr.ndim > 2:
        raise ValueError(f"q has shape {arr.shape}, expected ({model.ndof},) or ({model.ndof}, k)")
    # q^H A q per column as sum(conj(q) * (A @ q)): a matrix product, not an einsum loop
    num = np.sum(arr.conj() * (model.K_shear @ arr), axis=0).real
    den = np.sum(arr.conj() * (model.K @ arr), axis=0).real
    if np.any(den <= 0):
        raise ValueError("q has a zero column: its strain energy vanishes")
    return num / den


def _check_finite(u1: np.ndarray, u2: np.ndarray) -> None:
    for name, arr in (("u1", u1), ("u2", u2)):
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name}={arr[~np.isfinite(arr)][:3]} is invalid: must be finite")


def orbit_ratio(u1: np.ndarray, u2: np.ndarray) -> np.ndarray:
    """Signed roundness ``-2 Im(conj(u1) u2) / (|u1|^2 + |u2|^2)`` of orbits.

    Parameters
    ----------
    u1, u2 : array_like of complex
        Complex amplitudes of the two displacements (same shape) of a mode
        with positive frequency ``Im(lambda) > 0``.

    Returns
    -------
    ndarray of float
        In [-1, 1]: +1 circular forward, -1 circular backward, 0 straight
        line or no motion (see the module docstring).

    Examples
    --------
    >>> orbit_ratio([1.0, 1.0, 0.0], [-1j, 0.5j, 0.0]).round(2).tolist()
    [1.0, -0.8, 0.0]
    """
    a = np.asarray(u1, dtype=complex)
    b = np.asarray(u2, dtype=complex)
    _check_finite(a, b)
    if a.shape != b.shape:
        raise ValueError(f"u1 and u2 have shapes {a.shape} and {b.shape}; they must match")
    power = np.abs(a) ** 2 + np.abs(b) ** 2
    signed = -2 * (a.conj() * b).imag
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(power > 0, signed / np.where(power > 0, power, 1.0), 0.0)


def orbit_direction(u1: np.ndarray, u2: np.ndarray, rtol: float = 1e-6) -> np.ndarray:
    """Orbit direction ("forward", "backward", "planar") from complex shapes.

    Parameters
    ----------
    u1, u2 : array_like of complex
        Complex amplitudes of a mode with ``Im(lambda) > 0``, e.g. the mode
        shapes along the span (same shape).
    rtol : float
        ``|orbit_ratio| <= rtol`` counts as "planar".  Stations whose
        amplitude is below ``rtol`` times the largest amplitude in the array
        are also "planar" (the clamp, round-off at nodes); for 2-D input
        (stations x modes) the largest amplitude is taken per column.

    Returns
    -------
    ndarray of str
        Same shape as ``u1``.

    Examples
    --------
    >>> orbit_direction([0.0, 0.5, 0.5], [0.0, -0.5j, 0.2j]).tolist()
    ['planar', 'forward', 'backward']
    """
    a = np.asarray(u1, dtype=complex)
    b = np.asarray(u2, dtype=complex)
    r = orbit_ratio(a, b)
    _tolerance(np.zeros(1), rtol)
    amp = np.sqrt(np.abs(a) ** 2 + np.abs(b) ** 2)
    peak = amp.max(axis=0, keepdims=True) if amp.size and amp.ndim else amp
    moving = amp > rtol * peak
    out = np.full(r.shape, "planar", dtype=object)
    out[moving & (r > rtol)] = "forward"
    out[moving & (r < -rtol)] = "backward"
    return out.astype(str)


def inertial_frequency(frequency, speed, forward) -> np.ndarray:
    """Inertial-frame frequency of a rotating-frame frequency (Chapter 4).

    ``omega + W`` for a forward orbit, ``|omega - W|`` for a backward one.

    Parameters
    ----------
    frequency : array_like
        Rotating-frame frequencies ``Im(lambda)``.
    speed : float or array_like
        Spin speed ``W`` (broadcast against ``frequency``).
    forward : array_like of bool
        Whether each mode orbits forward.

    Returns
    -------
    ndarray

    Examples
    --------
    >>> inertial_frequency([1.0, 1.0], 1.5, [True, False])
    array([2.5, 0.5])
    """
    w, W = np.asarray(frequency, dtype=float), np.asarray(speed, dtype=float)
    if not np.all(np.isfinite(W)):
        raise ValueError(f"speed={speed!r} is invalid: must be finite")
    fwd = np.asarray(forward)
    if fwd.dtype != bool:
        raise TypeError(f"forward must be booleans, got dtype {fwd.dtype}")
    try:
        np.broadcast_shapes(w.shape, W.shape, fwd.shape)
    except ValueError:
        raise ValueError(
            f"frequency, speed and forward must broadcast together, got shapes {w.shape}, "
            f"{W.shape} and {fwd.shape}"
        ) from None
    return np.where(fwd, w + W, np.abs(w - W))


def normalise_modes(model: Discretisation, q: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Scale mode columns as in Sec. 2.3.2: max |u1| = 0.5 with u1 real there.

    Each column is multiplied by ``0.5 / u1(x*)``, with ``x*`` the station of
    ``x`` (and the tip) where ``|u1|`` is largest, so u1 is real wherever the
    mode allows it.  A mode without u1 (``max |u1| <= 1e-9 max |u2|``, e.g.
    a bending mode of an asymmetric system at rest) uses u2 instead.

    Parameters
    ----------
    model : Discretisation
        Model whose coordinates ``q`` refers to.
    q : ndarray, shape (ndof, k)
        Eigenvector columns (complex).
    x : ndarray
        Stations in [0, 1] where the maximum is sought.

    Returns
    -------
    ndarray, shape (ndof, k)
        Scaled copies of the columns.

    Examples
    --------
    >>> import numpy as np
    >>> from gyrorotor.model.galerkin import galerkin
    >>> from gyrorotor.model.params import SYMMETRIC
    >>> model = galerkin(SYMMETRIC, n=6)
    >>> lam, vec = model.eig(1.5)
    >>> qn = normalise_modes(model, vec[:model.ndof], np.linspace(0, 1, 11))
    >>> u1 = model.field_rows("u1", 1.0) @ qn
    >>> bool(np.allclose(np.max(np.abs(u1)), 0.5))
    True
    """
    q = np.asarray(q, dtype=complex)
    if q.ndim != 2 or q.shape[0] != model.ndof:
        raise ValueError(f"q has shape {q.shape}, expected ({model.ndof}, k)")
    stations = np.union1d(np.asarray(x, dtype=float), [1.0])
    u1 = model.field_rows("u1", stations) @ q
    u2 = model.field_rows("u2", stations) @ q
    cols = np.arange(q.shape[1])
    a1 = u1[np.argmax(np.abs(u1), axis=0), cols]
    a2 = u2[np.argmax(np.abs(u2), axis=0), cols]
    ref = np.where(np.abs(a1) > 1e-9 * np.abs(a2), a1, a2)
    if np.any(ref == 0):
        raise ValueError("a mode has no displacement u1 or u2 at the stations x")
    return q * (0.5 / ref)
