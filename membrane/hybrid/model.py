"""Hybrid actuator: active disk in a passive annulus on a fixed ring (Sec. 5.4, 5.7.2).

The electroded disk ``R < R1`` is homogeneous and equibiaxial (stretch
``lam_a``) with the Maxwell stress of the voltage; the passive annulus
``R1 < R < R2`` is the inhomogeneous membrane of :mod:`membrane.hybrid.bvp`,
clamped at the ring with ``lam_t(R2) = prestretch``.  Radius and radial force
are continuous at the interface:

    W_1(lam_a, lam_a) - phi^2 lam_a^3 = s_r(R1+),   phi = sqrt(eps/mu) V / H0,

with all stresses nominal and over mu.  The branch is parametrised by the
active stretch.  Under voltage control, the reduced potential of the active
stretch has ``dPi/dlam_a ~ W_1 - phi^2 lam_a^3 - s_r(R1+)``, so
``d2Pi/dlam_a^2 = lam_a^3 d(phi^2)/dlam_a`` on the branch: a point is stable
(to axisymmetric perturbations) exactly where the voltage rises with the
stretch, and the fold (snap-through) is the voltage maximum.  Membrane theory
holds only while both principal stresses are tensile (``taut``); the first
loss of tension is the wrinkling onset.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import brentq

from membrane._checks import real
from membrane.actuator.scales import VHB4910
from membrane.hybrid._admissible import check_stretches
from membrane.hybrid.bvp import ODE_TOL, Annulus, AnnulusFailure
from membrane.hybrid.results import HybridBranch, HybridPoint, HybridProfile
from membrane.hybrid.spectral import COLLOCATION_TOL, HybridAccuracyWarning

__all__ = ["HybridMembrane"]

_PROFILE_POINTS = 121
#: Annulus solvers: Chebyshev collocation (fast, with an error estimate) and CVODES shooting.
METHODS = ("spectral", "shooting")


@functools.lru_cache(maxsize=32)
def _shared_annulus(cls: type, material: Any, ratio: float) -> Annulus:
    return Annulus(material, ratio)


def _positive(name: str, value: Any) -> float:
    value = real("HybridMembrane", name, value)
    if not value > 0:
        raise ValueError(f"HybridMembrane: {name} must be finite and > 0, got {value!r}")
    return value


@dataclass(frozen=True)
class HybridMembrane:
    """Active disk plus passive annulus on a fixed ring, in membrane theory.

    Parameters
    ----------
    material : membrane.Material
        Incompressible material (any model of the library: the annulus stresses
        come from ``material.energy`` by casadi AD).
    prestretch : float
        Equibiaxial pre-stretch ``Lambda_0 > 1``, held by the ring.
    active_radius : float
        Radius of the electroded disk after pre-stretch (m); default 12.7 mm.
    ring_radius : float
        Ring radius after pre-stretch (m), ``> active_radius``; default 60.96 mm.
    thickness : float
        Undeformed thickness ``H0`` (m); default 1 mm.
    shear_modulus : float
        Small-strain shear modulus mu (Pa); default VHB 4910, 16.92 kPa.
    permittivity : float
        Permittivity ``eps = eps_r eps_0`` (F/m); default VHB 4910, 4.14 eps_0.
    method : {"spectral", "shooting"}
        Annulus solver: Chebyshev collocation with Newton on the exact Jacobian
        and an error estimate (default, about 1 ms per branch point), or shooting
        with CVODES at 1e-12 (the reference, about 10 times slower).  The results
        agree to about 1e-11 in stretch.

    Examples
    --------
    >>> import membrane as m
    >>> h = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0)
    >>> round(h.active_stretch(voltage=4000.0), 2)  # Sec. 5.7.2 FE: 2.14
    2.14
    """

    material: Any
    prestretch: float
    active_radius: float = 12.7e-3
    ring_radius: float = 60.96e-3
    thickness: float = 1e-3
    shear_modulus: float = VHB4910.shear_modulus
    permittivity: float = VHB4910.permittivity
    method: str = "spectral"

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ValueError(f"HybridMembrane: method must be one of {METHODS}, got "
                             f"{self.method!r}")
        if not callable(getattr(self.material, "energy", None)):
            raise TypeError(
                f"HybridMembrane: material must have a casadi energy(lam1, lam2), got "
                f"{self.material!r}"
            )
        for name in ("active_radius", "ring_radius", "thickness", "shear_modulus",
                     "permittivity", "prestretch"):
            object.__setattr__(self, name, _positive(name, getattr(self, name)))
        if not self.prestretch > 1:
            raise ValueError(
                f"HybridMembrane: prestretch must be > 1 (the ring holds the annulus in "
                f"tension), got {self.prestretch!r}"
            )
        if not self.ring_radius > self.active_radius:
            raise ValueError(
                f"HybridMembrane: ring_radius must be larger than active_radius "
                f"({self.active_radius!r} m), got {self.ring_radius!r} m"
            )
        if not self.prestretch < self.material.max_stretch:
            raise ValueError(
                f"HybridMembrane: prestretch must be below the lock-up stretch "
                f"{self.material.max_stretch:.6g} of {self.material!r}, got {self.prestretch!r}"
            )

    @classmethod
    def from_physical(cls, material: Any, *, prestretch: float, shear_modulus: float,
                      permittivity: float, thickness: float, active_radius: float = 12.7e-3,
                      ring_radius: float = 60.96e-3) -> HybridMembrane:
        """Build from SI data: mu (Pa), eps (F/m), H0 (m), radii after pre-stretch (m).

        Parameters
        ----------
        material : membrane.Material
            Incompressible material (e.g. ``m.VHB4910.material``).
        prestretch : float
            Equibiaxial pre-stretch held by the ring (> 1).
        shear_modulus : float
            mu (Pa).
        permittivity : float
            Absolute permittivity eps (F/m), e.g. ``m.VHB4910.permittivity``.
        thickness : float
            Undeformed thickness H0 (m).
        active_radius, ring_radius : float
            Electrode and ring radii after pre-stretch (m); Sec. 5.5.2: 12.7 and 60.96 mm.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.VHB4910
        >>> h = m.HybridMembrane.from_physical(
        ...     v.material, prestretch=1.2, shear_modulus=v.shear_modulus,
        ...     permittivity=v.permittivity, thickness=1e-3)
        >>> round(h.undeformed_active_radius * 1e3, 2)  # 12.7 mm / 1.2
        10.58
        """
        return cls(material, prestretch, active_radius=active_radius, ring_radius=ring_radius,
                   thickness=thickness, shear_modulus=shear_modulus, permittivity=permittivity)

    # ------------------------------------------------------------- scales
    @property
    def undeformed_active_radius(self) -> float:
        """R1 = active_radius / prestretch (m)."""
        return self.active_radius / self.prestretch

    @property
    def undeformed_ring_radius(self) -> float:
        """R2 = ring_radius / prestretch (m)."""
        return self.ring_radius / self.prestretch

    @property
    def voltage_scale(self) -> float:
        """Volts per unit phi: ``H0 sqrt(mu/eps)`` (Eq. 5.6)."""
        return self.thickness * math.sqrt(self.shear_modulus / self.permittivity)

    @property
    def force_scale(self) -> float:
        """Newtons per unit nominal stress at the interface: ``2 pi R1 H0 mu``."""
        return 2 * math.pi * self.undeformed_active_radius * self.thickness * self.shear_modulus

    @property
    def single_active_chi(self) -> float:
        """Constant load chi of the single-active model with the same pre-stretch (Eq. 5.8)."""
        return 0.5 * float(self.material.material_function(self.prestretch))

    @functools.cached_property
    def _annulus(self) -> Annulus:
        ratio = self.ring_radius / self.active_radius
        try:  # equal membranes share the annulus: its Functions and solved states
            return _shared_annulus(type(self.material), self.material, ratio)
        except TypeError:  # an unhashable user material
            return Annulus(self.material, ratio)

    # --------------------------------------------------------- point solves
    def _solve(self, lam_a: float, q0: float) -> tuple[float, float, float, float]:
        """(q, phi^2, d phi^2/d lam_a, dq/d lam_a) at active stretch ``lam_a``."""
        an = self._annulus
        if self.method == "spectral":
            sol = an.solve_spectral(lam_a, self.prestretch, q0)
            q, dq = sol.q, sol.dq
        else:
            q, dq = an.shoot(lam_a, self.prestretch, q0)
        # both solvers have checked q and lam_a against the lock-up
        sr, _, w11, w12 = an._stress(float(q), float(lam_a))
        s_a, _, a11, a12 = an._stress(float(lam_a), float(lam_a))
        phi2 = (float(s_a) - float(sr)) / lam_a**3
        dphi2 = (float(a11 + a12) - float(w11) * dq - float(w12)) / lam_a**3 - 3 * phi2 / lam_a
        return q, phi2, dphi2, dq

    def _spectral_solution(self, lam_a: float, q: float) -> Any:
        """The collocation solution with ``lam_r(R1+) = q`` at ``lam_a`` (re-solved if gone)."""
        an = self._annulus
        sol = an._solutions.get(self.prestretch, {}).get(float(lam_a))
        if sol is None or sol.q != q:
            sol = an.solve_spectral(lam_a, self.prestretch, q)
        return sol

    def _errors(self, lam_a: float, q: float) -> tuple[float, float]:
        """Estimated errors: of the stretches (``lam_r(R1+)``, profiles) and of phi^2."""
        if self.method == "spectral":
            err_q = self._spectral_solution(lam_a, q).error
        else:  # nominal: the CVODES tolerance, not an estimate
            err_q = ODE_TOL * max(1.0, q)
        w11 = float(self._annulus._stress(float(q), float(lam_a))[2])
        return err_q, abs(w11) * err_q / lam_a**3

    def _voltage_error(self, phi2: float, err_phi2: float) -> float:
        """Error of the voltage (V) from that of phi^2 (``sqrt(phi^2 + e) - phi``, finite at 0)."""
        phi = math.sqrt(max(phi2, 0.0))
        return self.voltage_scale * err_phi2 / (math.sqrt(max(phi2, 0.0) + err_phi2) + phi)

    def _point(self, lam_a: float, q: float, phi2: float, dphi2: float,
               arr: dict[str, Any] | None = None) -> HybridPoint:
        phi = math.sqrt(max(phi2, 0.0))
        arr = self._profile_arrays(lam_a, q) if arr is None else arr
        err_q, err_phi2 = self._errors(lam_a, q)
        return HybridPoint(
            stretch=float(lam_a), phi=phi, voltage=phi * self.voltage_scale,
            stable=bool(dphi2 > 0), taut=bool(arr["min_stress"] > 0 and phi2 >= 0),
            interface_radial_stretch=float(q), ring_radial_stretch=float(arr["lam_r"][-1]),
            interface_force=float(arr["s_r"][0]) * self.force_scale,
            stretch_error=err_q, voltage_error=self._voltage_error(phi2, err_phi2),
        )

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state.pop("_profiles", None)  # a cache of solved profiles, rebuilt on use
        return state

    @functools.cached_property
    def _profiles(self) -> dict[tuple[float, float], dict[str, Any]]:
        return {}

    def _profile_arrays(self, lam_a: float, q: float) -> dict[str, Any]:
        key = (float(lam_a), float(q))
        cache = self._profiles
        if key in cache:
            return cache[key]
        if len(cache) > 4096:
            cache.clear()
        cache[key] = arr = self._compute_profile(lam_a, q)
        return arr

    def _compute_profile(self, lam_a: float, q: float) -> dict[str, Any]:
        an = self._annulus
        s = np.linspace(0.0, an.length, _PROFILE_POINTS)
        if self.method == "spectral":
            lam_t, lam_r = self._spectral_solution(lam_a, q).uniform_profile(_PROFILE_POINTS)
        else:
            lam_t, lam_r = an.profile(lam_a, q, s)
        if not np.all(lam_r > 0):
            raise AnnulusFailure(f"annulus: lam_r <= 0 at lam_a={lam_a!r}")
        check_stretches(self.material, lam_r, lam_t)
        s_r, s_t, w11, _ = an._stress(lam_r, lam_t)
        if not np.all(w11 > 0):
            raise AnnulusFailure(f"annulus loses ellipticity (W_rr <= 0) at lam_a={lam_a!r}")
        return {"R": self.undeformed_active_radius * np.exp(s), "lam_r": lam_r, "lam_t": lam_t,
                "s_r": s_r, "s_t": s_t, "min_stress": float(min(s_r.min(), s_t.min()))}

    def _min_stress(self, lam_a: float, q0: float) -> float:
        q = self._solve(lam_a, q0)[0]
        return self._profile_arrays(lam_a, q)["min_stress"]

    # ------------------------------------------------------------- branch
    @functools.lru_cache(maxsize=4)  # noqa: B019 (frozen, hashable instance)
    def branch(self, step: float = 0.02, overshoot: float = 0.1) -> HybridBranch:
        """Equilibrium branch parametrised by the active stretch, through fold and wrinkling.

        The active stretch is stepped from the pre-stretch (tangent predictor,
        shooting corrector) until both the fold (voltage maximum) and the
        wrinkling onset are passed and ``overshoot`` (relative stretch) beyond
        the later one, or until the annulus becomes inadmissible (lock-up,
        ``lam_r -> 0``, loss of ellipticity).  Fold and onset are located to
        1e-12 in stretch by ``brentq`` and inserted as branch points.

        Parameters
        ----------
        step : float
            Stretch increment relative to the pre-stretch, in (0, 0.2].
        overshoot : float
            Relative stretch continued past the later of fold and wrinkling onset.

        Returns
        -------
        HybridBranch

        Examples
        --------
        >>> import membrane as m
        >>> b = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0).branch()
        >>> round(b.fold.voltage / 1e3, 2), round(b.fold.stretch, 2)
        (6.54, 3.14)
        """
        for name, val, hi in (("step", step, 0.2), ("overshoot", overshoot, 10.0)):
            val = real("branch", name, val)
            if not 0 < val <= hi:
                raise ValueError(f"branch: {name} must be in (0, {hi}], got {val!r}")
        lam0 = self.prestretch
        h = step * lam0
        lam_stop = 0.98 * min(self.material.max_stretch, 50.0)
        arr0 = self._profile_arrays(lam0, lam0)
        rows = [(lam0, lam0, 0.0, 1.0, 1.0, arr0)]  # lam, q, phi2, dphi2, dq, profile
        fold = onset = None
        end = lam_stop
        while rows[-1][0] < end:
            lam, q, _, dphi2_old, dq, arr_old = rows[-1]
            lam_new = min(lam + h, end)
            try:
                sol = self._solve(lam_new, q + dq * (lam_new - lam))
                arr = self._profile_arrays(lam_new, sol[0])
            except (AnnulusFailure, ValueError):
                break
            if fold is None and dphi2_old > 0 >= sol[2]:
                x = brentq(lambda x, q=q: self._solve(x, q)[2], lam, lam_new, xtol=1e-13)
                fold = self._point(x, *self._solve(x, q)[:2], 0.0)
            if onset is None and arr["min_stress"] <= 0 < arr_old["min_stress"]:
                x = brentq(lambda x, q=q: self._min_stress(x, q), lam, lam_new, xtol=1e-13)
                sx = self._solve(x, q)
                onset = dataclasses.replace(self._point(x, *sx[:3]), taut=False)
            rows.append((lam_new, *sol, arr))
            if fold is not None and onset is not None and end == lam_stop:
                end = min((1 + overshoot) * max(fold.stretch, onset.stretch), lam_stop)
        pts = [self._point(r[0], r[1], r[2], r[3], r[5]) for r in rows]
        pts = sorted(pts + [p for p in (fold, onset) if p is not None], key=lambda p: p.stretch)
        worst = max(pts, key=lambda p: p.stretch_error)
        if self.method == "spectral" and worst.stretch_error > COLLOCATION_TOL:
            warnings.warn(HybridAccuracyWarning(
                f"HybridMembrane.branch: estimated stretch error {worst.stretch_error:.2g} "
                f"exceeds the collocation tolerance {COLLOCATION_TOL:.0e} (worst at active "
                f"stretch {worst.stretch:.6g}); use method='shooting' to check"), stacklevel=2)
        return HybridBranch.from_points(self, pts, fold, onset)

    def fold(self) -> HybridPoint:
        """The snap-through point: voltage maximum of the branch, ``.voltage`` (V), ``.stretch``.

        Returns
        -------
        HybridPoint
            ``taut`` tells whether membrane theory still holds there (for
            pre-stretch 1.2 the wrinkling onset comes first).

        Examples
        --------
        >>> import membrane as m
        >>> f = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=1.2).fold()
        >>> round(f.voltage / 1e3, 2), f.taut  # past the wrinkling onset
        (12.57, False)
        """
        b = self.branch()
        if b.fold is None:
            raise ValueError("HybridMembrane: no fold found on the admissible branch")
        return b.fold

    def wrinkling(self) -> HybridPoint | None:
        """First loss of tension on the branch (wrinkling onset), or None if never.

        Returns
        -------
        HybridPoint or None
            The point where the smallest principal stress (at the interface,
            radial) reaches zero; ``interface_force`` is then 0.

        Examples
        --------
        >>> import membrane as m
        >>> w = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=1.2).wrinkling()
        >>> round(w.voltage / 1e3, 2), round(w.stretch, 3)
        (12.56, 1.691)
        """
        return self.branch().wrinkling

    # ------------------------------------------------------------- queries
    def _limit(self) -> HybridPoint:
        """End of the stable taut branch: fold, wrinkling onset or last admissible point."""
        b = self.branch()
        cands = [p for p in (b.fold, b.wrinkling) if p is not None]
        if not cands:
            i = int(np.flatnonzero(b.valid)[-1])
            return HybridPoint(float(b.stretch[i]), float(b.phi[i]), float(b.voltage[i]), True,
                               True, float(b.interface_radial_stretch[i]),
                               float(b.ring_radial_stretch[i]), float(b.interface_force[i]),
                               float(b.stretch_error[i]), float(b.voltage_error[i]))
        return min(cands, key=lambda p: p.stretch)

    def active_stretch(self, voltage: float) -> float:
        """Active stretch on the stable, taut branch at ``voltage`` (V), by inversion.

        Parameters
        ----------
        voltage : float
            Applied voltage (V), >= 0.

        Raises
        ------
        ValueError
            If ``voltage`` is negative or non-finite, or above the end of the stable
            taut branch (the fold, or the wrinkling onset if it comes first); the
            message says where the fold is.

        Examples
        --------
        >>> import membrane as m
        >>> h = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=1.2)
        >>> round(h.active_stretch(voltage=5000.0), 2)  # Sec. 5.7.2 FE: 1.22
        1.22
        """
        return float(self.profile(voltage).stretch)

    def profile(self, voltage: float) -> HybridProfile:
        """Profiles lam_r(R), lam_t(R), lam_z(R) on the stable taut branch at ``voltage`` (V).

        Parameters
        ----------
        voltage : float
            Applied voltage (V), >= 0, up to the end of the stable taut branch.

        Returns
        -------
        HybridProfile
            Radii 0 to R2 (undeformed, m), stretches and nominal stresses over mu.

        Examples
        --------
        >>> import membrane as m
        >>> p = m.HybridMembrane(m.Gent(Jm=138.8), prestretch=2.0).profile(voltage=6500.0)
        >>> round(float(p.lam_r[-1]), 2), round(float(p.lam_z[0]), 2)  # Sec. 5.7.2: 1.91, 0.12
        (1.92, 0.12)
        """
        if isinstance(voltage, bool) or not isinstance(voltage, (int, float, np.floating,
                                                                 np.integer)):
            raise TypeError(f"HybridMembrane: voltage must be a real number (V), got {voltage!r}")
        v = float(voltage)
        if not (math.isfinite(v) and v >= 0):
            raise ValueError(f"HybridMembrane: voltage must be finite and >= 0 V, got {voltage!r}")
        end, b = self._limit(), self.branch()
        if v > end.voltage:
            fold = b.fold
            where = ("no fold on the computed branch" if fold is None else
                     f"the fold (snap-through) is at {fold.voltage:.6g} V, active stretch "
                     f"{fold.stretch:.4f}")
            why = "" if end is fold else (
                f"; membrane tension is lost (wrinkling) first, at {end.voltage:.6g} V "
                f"(stretch {end.stretch:.4f})" if end is b.wrinkling else
                f"; the admissible branch ends at {end.voltage:.6g} V (stretch {end.stretch:.4f})")
            raise ValueError(
                f"HybridMembrane: voltage {v:.6g} V is above the end of the stable taut branch; "
                f"{where}{why}")
        keep = b.stretch <= end.stretch
        phi2_t = (v / self.voltage_scale) ** 2
        lam_s, q_s = b.stretch[keep], b.interface_radial_stretch[keep]
        phi2_s = b.phi[keep] ** 2
        lo, hi = float(lam_s[0]), float(end.stretch)
        lam = float(np.interp(phi2_t, phi2_s, lam_s))  # phi^2 increases on the stable branch
        q0 = float(np.interp(lam, lam_s, q_s))
        sol = self._solve(lam, q0)
        for _ in range(50):  # safeguarded Newton on phi^2(lam) = phi2_t, bracket [lo, hi]
            res = sol[1] - phi2_t
            if abs(res) <= 1e-11 * max(phi2_t, 1e-2):
                break
            lo, hi = (lam, hi) if res < 0 else (lo, lam)
            step = -res / sol[2] if sol[2] > 0 else math.inf
            lam_new = lam + step
            if not lo < lam_new < hi:
                lam_new = 0.5 * (lo + hi)
            if hi - lo < 1e-14:
                break
            lam = lam_new
            sol = self._solve(lam, sol[0] + sol[3] * step if math.isfinite(step) else
                              float(np.interp(lam, lam_s, q_s)))
        return self._make_profile(lam, *sol[:3])

    def _make_profile(self, lam: float, q: float, phi2: float, dphi2: float) -> HybridProfile:
        arr = self._profile_arrays(lam, q)
        err_q, err_phi2 = self._errors(lam, q)
        # the voltage fixes phi^2: its error moves the active stretch by err / (d phi^2/d lam)
        err_inv = err_phi2 / dphi2 if dphi2 > 0 else math.inf
        err = max(err_q, err_inv)
        if self.method == "spectral" and err > COLLOCATION_TOL:
            why = ("" if err_q >= err_inv else
                   f"; near the fold the voltage fixes the stretch poorly (d phi^2/d lam = "
                   f"{dphi2:.3g}), which amplifies the voltage error {err_phi2:.2g} in phi^2")
            warnings.warn(HybridAccuracyWarning(
                f"HybridMembrane.profile: estimated stretch error {err:.2g} exceeds the "
                f"collocation tolerance {COLLOCATION_TOL:.0e} at active stretch {lam:.6g}"
                f"{why}"), stacklevel=3)
        r1 = self.undeformed_active_radius
        r_act = np.linspace(0.0, r1, 25)[:-1]
        one = np.ones_like(r_act)
        lam_r = np.concatenate([lam * one, arr["lam_r"]])
        lam_t = np.concatenate([lam * one, arr["lam_t"]])
        point = self._point(lam, q, phi2, dphi2)
        return HybridProfile(
            voltage=point.voltage, phi=point.phi, stretch=lam, radius=np.concatenate(
                [r_act, arr["R"]]), lam_r=lam_r, lam_t=lam_t, lam_z=1 / (lam_r * lam_t),
            s_r=np.concatenate([arr["s_r"][0] * one, arr["s_r"]]),
            s_t=np.concatenate([arr["s_r"][0] * one, arr["s_t"]]),
            active_radius=r1, taut=point.taut, stable=point.stable, stretch_error=err)
