"""A vibratory rate gyroscope made of the beam-tip-body resonator (design sheet).

The two bending families of the beam are the drive and sense modes.  A rate
``Omega`` about E3 is the spin speed of the rotating frame, so it couples them
through the Coriolis matrix ``W G`` of ``M q'' + (W G + D) q' + (K - W^2 C) q = f``
(``W = Omega / f``, ``f`` = ``scales.frequency``).

**Two-mode formula.**  With mass-normalised non-spinning modes ``phi_d``,
``phi_s`` (frequencies ``w_d``, ``w_s``), the Coriolis coefficient
``g = |phi_s^T G phi_d|`` (2 for a point mass) and the tip participations
``p = r phi`` (``r``: the tip row of ``u1c`` or ``u2c``), a drive motion of tip
amplitude ``A_x`` at ``w_d`` forces the sense mode with ``W g w_d A_x / p_d``, and
the sense tip amplitude per rate is

    SF = A_x g |p_s / p_d| w_d / |w_s^2 - w_d^2 + i w_d w_s / Q_s|,

which is ``A_x g Q_s / w_s`` matched and ``A_x g w_d / |w_s^2 - w_d^2|`` far
apart (``2 A_x Q / w`` and ``2 A_x w_d / (w_s^2 - w_d^2)`` for a point mass).  The
full model solves the same problem with every mode: ``q0 = Z(w_d)^-1 r_d^T``,
``q1 = Z(w_d)^-1 (-i w_d G q0)`` with ``Z(w) = K - w^2 M + i w D``.

**Rate bandwidth.**  A rate ``cos(w_r t)`` modulates the Coriolis force into
the sidebands ``w_d +- w_r``; after coherent demodulation the rate transfer is
``T(w_r) = (e^-ip H(w_d + w_r) + conj(e^-ip H(w_d - w_r))) / 2`` (``p = arg
H(w_d)``).  The bandwidth is the lowest ``w_r`` where ``|T / T(0)|`` leaves
``[1/sqrt 2, sqrt 2]``: ``f / (2 Q_s)`` matched, about ``0.54`` times the split
far apart (Acar and Shkel, *MEMS Vibratory Gyroscopes*, Springer 2009, Sec. 2.4).

**Linear range** (open loop, constant drive force): the rate at which the
sense amplitude per rate deviates by 1 % from its small-rate value.  The
Coriolis force feeds back on the drive mode (two-mode:
``S = -i w W g b / (D_d D_s - w^2 W^2 g^2)``), so matched modes are linear only
up to about ``0.1 w / (Q g)``.

Electrodes and defects act on the tip body's mass-centre displacements
``u1c``, ``u2c`` (rows ``r1``, ``r2``): a tuning pair on the stiffer axis adds
``k_t r_a^T r_a``, a quadrature pair at +-45 degrees adds ``k_q (r1 +- r2)^T (r1
+- r2) / 2`` and a cross stiffness ``k_xy (r1^T r2 + r2^T r1)``; a misalignment
``theta`` of the section's principal axes counts as ``k_xy = theta (k_1 - k_2)``
(first order, ``k_i`` the tip stiffness of the mode along E_i).  All SI.
"""

from __future__ import annotations

import copy
import math
import numbers
import warnings
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq

from gyromembrane.units import is_quantity, nondimensional
from gyrorotor._blas import single_threaded_blas
from gyrorotor._checks import check_count, check_real
from gyrorotor.design._gyroscope_tuning import quadrature_of, solve_tuning
from gyrorotor.design.electrostatics import ParallelPlate
from gyrorotor.design.gyroscope_results import ModeInfo, QuadratureResult, TuningVoltages
from gyrorotor.design.noise import arw_from_density, grade, rate_noise_density
from gyrorotor.design.tuning import Design
from gyrorotor.lti.damping import ModalDamping, damping_matrix
from gyrorotor.model.build import discretise
from gyrorotor.model.params import BeamTipBody

__all__ = ["DiscretisationWarning", "Gyroscope"]


class DiscretisationWarning(UserWarning):
    """The Galerkin discretisation error of the drive or sense frequency exceeds 1e-6."""


#: Fields that also accept a gyromembrane.units quantity (stored in SI).
_SI_FIELDS = {"drive_amplitude": "length", "tuning_voltage": "voltage",
              "quadrature_voltage": "voltage"}


def _default_tuning() -> ParallelPlate:
    return ParallelPlate(area=1.5e-4, gap=5e-6)


def _default_quadrature() -> ParallelPlate:
    return ParallelPlate(area=0.5e-4, gap=5e-6)


@dataclass(frozen=True)
class Gyroscope:
    """Vibratory gyroscope from a :class:`Design` or parameters with SI scales.

    Parameters
    ----------
    system : Design or BeamTipBody
        The resonator; a ``BeamTipBody`` needs ``scales`` (``from_geometry``).
    drive, sense : int or str
        Mode number (1-based, ascending non-spinning frequencies of the
        untuned resonator) or label ``"E1-1"``, ``"E2-1"``, ...; default the
        first pair.  They must bend along different axes.
    q_drive, q_sense : float
        Quality factors, > 0.
    drive_amplitude : float or Quantity
        Drive tip amplitude ``A_x`` in m (or ``metres(...)``), > 0.  The
        design sheet is in SI: plain floats here are SI values, not
        nondimensional ones (the electrodes have no nondimensional form).
    tuning_electrode, quadrature_electrode : ParallelPlate
        Electrode pairs on the tip body (tuning: on the stiffer axis;
        quadrature: at +-45 degrees).
    tuning_voltage, quadrature_voltage : float or Quantity
        Applied DC voltages in V or ``volts(...)`` (below pull-in).
    cross_stiffness : float
        Anisoelastic defect ``k_xy`` in N/m between ``u1c`` and ``u2c``.
    misalignment : float
        Rotation of the section's principal axes in rad (``|theta| < 0.1``).
    temperature : float
        Temperature in K, > 0.
    n : int
        Galerkin basis functions per field.

    Examples
    --------
    >>> from gyrorotor.design.gyroscope import Gyroscope
    >>> from gyrorotor.model.params import from_geometry
    >>> from gyrorotor.model.geometry import Material, Prism
    >>> from gyrorotor.model.sections import RectangularTube
    >>> p = from_geometry(RectangularTube(10e-3, 12.5e-3, 6e-3, 8.5e-3), 0.08,
    ...                   Material(68.9e9, 26e9, 2710.0, poisson=0.3),
    ...                   Prism(10e-3, 15e-3, 20e-3, 2710.0))  # Table 2.1, asymmetric
    >>> gyro = Gyroscope(p, n=8)
    >>> gyro.drive_mode.label, gyro.sense_mode.label, round(gyro.drive_mode.frequency_hz)
    ('E1-1', 'E2-1', 800)
    """

    system: Design | BeamTipBody
    drive: int | str = 1
    sense: int | str = 2
    q_drive: float = 1000.0
    q_sense: float = 1000.0
    drive_amplitude: float = 1e-6
    tuning_electrode: ParallelPlate = field(default_factory=_default_tuning)
    quadrature_electrode: ParallelPlate = field(default_factory=_default_quadrature)
    tuning_voltage: float = 0.0
    quadrature_voltage: float = 0.0
    cross_stiffness: float = 0.0
    misalignment: float = 0.0
    temperature: float = 300.0
    n: int = 12

    def __post_init__(self) -> None:
        if not isinstance(self.system, (Design, BeamTipBody)):
            raise TypeError(f"system must be a Design or a BeamTipBody, got {self.system!r}")
        if self.params.scales is None:
            raise ValueError("system has no SI scales: build it with from_geometry(...)")
        for name, kind in _SI_FIELDS.items():  # quantities (metres(1e-6), volts(80)) -> SI
            if is_quantity(getattr(self, name)):
                object.__setattr__(self, name, nondimensional(getattr(self, name), kind, 1.0, name))
        for name in ("q_drive", "q_sense", "drive_amplitude", "temperature"):
            check_real(name, getattr(self, name), minimum=0.0, strict=True)
        for name in ("tuning_voltage", "quadrature_voltage", "cross_stiffness"):
            check_real(name, getattr(self, name))
        check_real("misalignment", self.misalignment, minimum=-0.1, maximum=0.1)
        for name in ("tuning_electrode", "quadrature_electrode"):
            if not isinstance(getattr(self, name), ParallelPlate):
                raise TypeError(f"{name} must be a ParallelPlate, got {getattr(self, name)!r}")
        object.__setattr__(self, "n", check_count("n", self.n, minimum=2))
        d, s = self._resolve("drive", self.drive), self._resolve("sense", self.sense)
        if d == s:
            raise ValueError(f"drive={self.drive!r} and sense={self.sense!r} are the same mode")
        if self._labels[d][1] == self._labels[s][1]:
            raise ValueError(
                f"drive={self.drive!r} and sense={self.sense!r} bend along the same axis: "
                "no Coriolis coupling; choose modes along E1 and E2 (e.g. 'E1-1', 'E2-1')"
            )
        if self.drive_amplitude >= 0.3 * self.tuning_electrode.gap:
            raise ValueError(
                f"drive_amplitude={self.drive_amplitude!r} m is invalid: must be < 0.3 x the "
                f"tuning gap ({self.tuning_electrode.gap:g} m), the parallel-plate model is linear"
            )

    # ---- model -------------------------------------------------------------------------
    @cached_property
    def params(self) -> BeamTipBody:
        """Nondimensional parameters with SI scales."""
        return self.system if isinstance(self.system, BeamTipBody) else self.system.params()

    @cached_property
    def _base(self):
        model = discretise(self.params, n=self.n)
        rows = {1: model.tip_rows("u1c"), 2: model.tip_rows("u2c")}
        return model, rows

    @cached_property
    @single_threaded_blas
    def _labels(self) -> list[tuple[str, int]]:
        model, rows = self._base
        _, phi = sla.eigh(model.K, model.M)
        return _label(phi, rows)

    def _resolve(self, name: str, value: object) -> int:
        labels = [lab for lab, _ in self._labels]
        if isinstance(value, str):
            if value not in labels:
                raise ValueError(f"{name}={value!r} is unknown; valid labels: {labels[:6]}")
            return labels.index(value)
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise TypeError(f"{name} must be a mode number or a label, got {value!r}")
        if not 1 <= value <= len(labels):
            raise ValueError(f"{name}={value!r} is invalid: must be in 1..{len(labels)}")
        return int(value) - 1

    @property
    def _scales(self) -> tuple[float, float, float]:
        s = self.params.scales
        return s.frequency, s.length, s.force / s.length  # rad/s, m, N/m

    def _axis(self, which: str) -> int:
        return self._labels[self._resolve(which, getattr(self, which))][1]

    @cached_property
    def tuning_axis(self) -> int:
        """Axis (1 or 2) of the stiffer of the drive and sense modes (untuned)."""
        model, _ = self._base
        w2 = sla.eigh(model.K, model.M, eigvals_only=True)
        d, s = self._resolve("drive", self.drive), self._resolve("sense", self.sense)
        return self._axis("sense") if w2[s] > w2[d] else self._axis("drive")

    def _mechanical_cross(self) -> float:
        if self.misalignment == 0:
            return self.cross_stiffness
        k = {m.axis: m.stiffness for m in self._modes(self._base[0].K, mechanical=True)}
        return self.cross_stiffness + self.misalignment * (k[1] - k[2])

    def _stiffness(self, tuning: float, quadrature: float, cross: float) -> np.ndarray:
        """Nondimensional ``K`` with the electrodes and the defect (SI arguments)."""
        model, rows = self._base
        _, _, k_scale = self._scales
        r1, r2, ra = rows[1], rows[2], rows[self.tuning_axis]
        kt = self.tuning_electrode.stiffness(tuning) / k_scale
        kq = self.quadrature_electrode.stiffness(abs(quadrature)) / k_scale
        diag = r1 + np.sign(quadrature) * r2 if quadrature else r1
        K = model.K + kt * np.outer(ra, ra) + 0.5 * kq * np.outer(diag, diag)
        return K + (cross / k_scale) * (np.outer(r1, r2) + np.outer(r2, r1))

    @cached_property
    def _K(self) -> np.ndarray:
        return self._stiffness(self.tuning_voltage, self.quadrature_voltage,
                               self._mechanical_cross())

    def _modes(self, K: np.ndarray, mechanical: bool = False) -> tuple[ModeInfo, ModeInfo]:
        model, rows = self._base
        f, L, k_scale = self._scales
        w2, phi = sla.eigh(K, model.M)
        if w2[0] <= 0:
            raise ValueError("the electrostatic stiffness exceeds the mechanical one (pull-in)")
        labels = _label(phi, rows)
        out = []
        for which in ("drive", "sense"):
            want = self._labels[self._resolve(which, getattr(self, which))][0]
            k = [lab for lab, _ in labels].index(want) if not mechanical else \
                self._resolve(which, getattr(self, which))
            axis = labels[k][1]
            p = float(rows[axis] @ phi[:, k])
            mass = k_scale / f**2 / p**2
            out.append(ModeInfo(labels[k][0], axis, math.sqrt(w2[k]) * f / (2 * math.pi),
                                mass, mass * w2[k] * f**2))
        return out[0], out[1]

    @cached_property
    @single_threaded_blas
    def _modal(self):
        model, rows = self._base
        w2, phi = sla.eigh(self._K, model.M)
        labels = [lab for lab, _ in _label(phi, rows)]
        d = labels.index(self._labels[self._resolve("drive", self.drive)][0])
        s = labels.index(self._labels[self._resolve("sense", self.sense)][0])
        q = [self.q_sense] * (max(d, s) + 2)  # higher modes take the last value
        q[d], q[s] = self.q_drive, self.q_sense
        tuned = copy.copy(model)
        tuned.__dict__.pop("_minv", None)
        tuned.__dict__.pop("_template", None)
        tuned.K = self._K
        damping = ModalDamping.from_q(tuple(q))
        return tuned, damping_matrix(tuned, damping), np.sqrt(w2), phi, d, s, damping

    @property
    def damping(self) -> ModalDamping:
        """Modal damping of the tuned modes (``Q_drive``, ``Q_sense``; higher modes ``Q_sense``)."""
        return self._modal[6]

    @cached_property
    def drive_mode(self) -> ModeInfo:
        """The drive mode (tuned by the applied voltages)."""
        return self._modes(self._K)[0]

    @cached_property
    def sense_mode(self) -> ModeInfo:
        """The sense mode (tuned by the applied voltages)."""
        return self._modes(self._K)[1]

    @cached_property
    def discretisation_error(self) -> float:
        """Relative change of the drive and sense frequencies from ``n`` to ``n + 4``.

        Warns :class:`DiscretisationWarning` above 1e-6 (raise ``n``).
        """
        model, rows = self._base
        fine = discretise(self.params, n=self.n + 4)
        out = 0.0
        for which in ("drive", "sense"):
            k = self._resolve(which, getattr(self, which))
            a = sla.eigh(model.K, model.M, eigvals_only=True)[k]
            b = sla.eigh(fine.K, fine.M, eigvals_only=True)[k]
            out = max(out, abs(math.sqrt(a / b) - 1.0))
        if out > 1e-6:
            warnings.warn(f"drive/sense frequencies change by {out:.2e} from n={self.n} to "
                          f"n={self.n + 4}: raise n", DiscretisationWarning, stacklevel=2)
        return out

    @property
    def split_hz(self) -> float:
        """Sense minus drive frequency in Hz."""
        return self.sense_mode.frequency_hz - self.drive_mode.frequency_hz

    @property
    def coriolis_factor(self) -> float:
        """Coriolis coefficient ``g = |phi_s^T G phi_d|`` (2 for a point mass)."""
        tuned, _, _, phi, d, s, _ = self._modal
        return float(abs(phi[:, s] @ tuned.G @ phi[:, d]))

    def model(self):
        """The tuned discretisation (``K`` with electrodes and defect) and damping ``D``.

        Returns
        -------
        (Discretisation, ndarray)
            For :func:`gyrorotor.lti.statespace.to_statespace` and the harmonic solves.
        """
        tuned, D, *_ = self._modal
        return tuned, D

    # ---- open-loop figures ------------------------------------------------------------
    @cached_property
    def _row_pair(self):
        _, rows = self._base
        return rows[self.drive_mode.axis], rows[self.sense_mode.axis]

    def _rows(self):
        return self._row_pair

    def _Z(self, w: float, speed: float = 0.0) -> np.ndarray:
        tuned, D = self.model()
        return (tuned.K - speed**2 * tuned.C - w * w * tuned.M
                + 1j * w * (speed * tuned.G + D))

    @cached_property
    @single_threaded_blas
    def _harmonic(self):
        tuned, D = self.model()
        rd, rs = self._rows()
        wd = self._modal[2][self._modal[4]]
        lu = sla.lu_factor(self._Z(wd))
        q0 = sla.lu_solve(lu, rd.astype(complex))
        v = -1j * wd * (tuned.G @ q0)
        q1 = sla.lu_solve(lu, v)
        return wd, q0, v, q1

    @property
    def scale_factor(self) -> float:
        """Sense tip amplitude per rate in m/(rad/s) at the drive amplitude (full model)."""
        return self.drive_amplitude * self.scale_factor_per_amplitude

    @property
    def scale_factor_per_amplitude(self) -> float:
        """Sense amplitude per rate and per drive amplitude, in s (full model)."""
        rd, rs = self._rows()
        _, q0, _, q1 = self._harmonic
        return float(abs(rs @ q1) / abs(rd @ q0) / self._scales[0])

    @property
    def scale_factor_per_force(self) -> float:
        """Sense amplitude per rate and per newton of resonant drive force, m/N/(rad/s)."""
        _, rs = self._rows()
        f, _, k_scale = self._scales  # 1 N is 1 / (k_scale L) force units, 1 unit is L m
        return float(abs(rs @ self._harmonic[3]) / (k_scale * f))

    @cached_property
    def _two_mode_data(self):
        tuned, _, w, phi, d, s, _ = self._modal
        rd, rs = self._rows()
        return w[d], w[s], self.coriolis_factor, float(rd @ phi[:, d]), float(rs @ phi[:, s])

    def _two_mode(self):
        return self._two_mode_data

    @property
    def scale_factor_two_mode(self) -> float:
        """The two-mode formula of the module docstring, m/(rad/s)."""
        wd, ws, g, pd, ps = self._two_mode()
        den = abs(ws**2 - wd**2 + 1j * wd * ws / self.q_sense)
        return self.drive_amplitude * g * abs(ps / pd) * wd / den / self._scales[0]

    def _rate_transfer(self, wr: np.ndarray, two_mode: bool) -> np.ndarray:
        wd, ws, *_ = self._two_mode()
        if two_mode:
            H = lambda w: 1.0 / (ws**2 - w**2 + 1j * w * ws / self.q_sense)  # noqa: E731
        else:
            _, rs = self._rows()
            v = self._harmonic[2]
            H = lambda w: rs @ np.linalg.solve(self._Z(w), v)  # noqa: E731
        # the full model's response at wd is already solved (rs @ q1 of _harmonic)
        h0 = H(wd) if two_mode else rs @ self._harmonic[3]
        ph = np.exp(-1j * np.angle(h0))
        return np.array([0.5 * (ph * H(wd + x) + np.conj(ph * H(wd - x))) for x in wr])

    @single_threaded_blas
    def bandwidth(self, two_mode: bool = False) -> float:
        """Rate bandwidth in Hz (the module docstring's definition).

        Parameters
        ----------
        two_mode : bool
            Use the two-mode formula instead of the full model.
        """
        f = self._scales[0]
        wd, ws, *_ = self._two_mode()
        t0 = abs(self._rate_transfer(np.array([0.0]), two_mode)[0])
        dev = lambda x: abs(math.log(abs(self._rate_transfer(np.array([x]), two_mode)[0]) / t0))
        grid = np.geomspace(1e-4, 3.0, 80) * max(wd / (2 * self.q_sense), abs(ws - wd))
        half = 0.5 * math.log(2.0)
        prev = grid[0] * 1e-3
        for x in grid:
            if dev(x) >= half:
                return brentq(lambda y: dev(y) - half, prev, x, xtol=1e-14 * x) * f / (2 * math.pi)
            prev = x
        raise ValueError("no rate bandwidth found below 3 x max(split, f / 2Q)")

    @property
    def bandwidth_hz(self) -> float:
        """Open-loop rate bandwidth in Hz (full model)."""
        return self.bandwidth()

    @single_threaded_blas
    def linear_range(self, two_mode: bool = False, tolerance: float = 0.01) -> float:
        """Rate in rad/s where the open-loop sense amplitude per rate deviates by ``tolerance``.

        Parameters
        ----------
        two_mode : bool
            Use the two-mode formula (no centrifugal term, two modes).
        tolerance : float
            Relative deviation, in (0, 0.5).
        """
        tol = check_real("tolerance", tolerance, minimum=0.0, maximum=0.5, strict=True)
        f = self._scales[0]
        rd, rs = self._rows()
        wd, ws, g, pd, ps = self._two_mode()
        slope = abs(rs @ self._harmonic[3])
        s0 = rs @ self._harmonic[1]  # quadrature (zero when nulled)
        Dd, Ds = 1j * wd**2 / self.q_drive, ws**2 - wd**2 + 1j * wd * ws / self.q_sense

        def dev(W: float) -> float:
            if two_mode:
                return abs(Dd * Ds / (Dd * Ds - wd**2 * W**2 * g**2)) - 1.0
            return abs(rs @ np.linalg.solve(self._Z(wd, W), rd) - s0) / (W * slope) - 1.0

        W = 1e-7
        while abs(dev(W)) < tol:
            W *= 1.5
            if W > 10.0:
                raise ValueError("linear range beyond W = 10 (nondimensional)")
        return brentq(lambda x: abs(dev(x)) - tol, W / 1.5, W, xtol=1e-15) * f

    # ---- tuning and quadrature ----------------------------------------------------------
    @single_threaded_blas
    def tuning_voltages(self, split_hz: float = 0.0) -> TuningVoltages:
        """Voltages that null the quadrature and set the split (default: match the modes).

        Parameters
        ----------
        split_hz : float
            Target sense minus drive frequency in Hz.

        Returns
        -------
        TuningVoltages
        """
        return solve_tuning(self, check_real("split_hz", split_hz))

    def tuned(self, split_hz: float = 0.0) -> Gyroscope:
        """A copy with the voltages of :meth:`tuning_voltages` applied.

        Parameters
        ----------
        split_hz : float
            Target split in Hz (default 0: matched).
        """
        t = self.tuning_voltages(split_hz)
        return replace(self, tuning_voltage=t.tuning_voltage,
                       quadrature_voltage=t.quadrature_voltage)

    @single_threaded_blas
    def quadrature(self) -> QuadratureResult:
        """Quadrature error of the defect in equivalent rate, and its nulling voltage.

        Returns
        -------
        QuadratureResult
        """
        return quadrature_of(self)

    def _quadrature_rate(self) -> float:
        rd, rs = self._rows()
        wd, q0, _, q1 = self._harmonic
        return float(abs(rs @ q0) / abs(rs @ q1) * self._scales[0])

    # ---- noise -------------------------------------------------------------------------
    @property
    def coriolis_gain(self) -> float:
        """Coriolis force on the sense tip per rate, N/(rad/s) (``2 m w_d A_x``, point mass)."""
        wd, _, g, pd, ps = self._two_mode()
        f, _, k_scale = self._scales
        return g * wd * f * self.drive_amplitude * (k_scale / f**2) / abs(pd * ps)

    @property
    def rate_noise_density(self) -> float:
        """Brownian rate noise density (one-sided) in (deg/s)/sqrt(Hz)."""
        s = self.sense_mode
        c = s.mass * 2 * math.pi * s.frequency_hz / self.q_sense
        return math.degrees(rate_noise_density(c, self.coriolis_gain, self.temperature))

    @property
    def angle_random_walk(self) -> float:
        """Angle random walk in deg/sqrt(h) (IEEE Std 952, ``sigma(tau) = N / sqrt(tau)``)."""
        return arw_from_density(self.rate_noise_density)

    @property
    def grade(self) -> str:
        """Performance grade from the angle random walk; see :func:`noise.grade`."""
        return grade(self.angle_random_walk)

    def allan(self, duration: float = 200.0, seed: int = 0):
        """Allan deviation of a simulated rate output; see :func:`noise.simulate_rate_noise`.

        Parameters
        ----------
        duration : float
            Simulated time in s.
        seed : int
            Random seed.
        """
        from gyrorotor.design.noise import simulate_rate_noise

        s = self.sense_mode
        return simulate_rate_noise(
            s.mass, s.stiffness, self.q_sense, 2 * math.pi * self.drive_mode.frequency_hz,
            self.coriolis_gain, self.temperature, duration=duration, seed=seed,
        )

    # ---- loops and report --------------------------------------------------------------
    def drive_loop(self, bandwidth_hz: float = 10.0, pll_bandwidth_hz: float = 20.0):
        """AGC and PLL drive loop; see :func:`gyrorotor.design.loops.drive_loop`.

        Parameters
        ----------
        bandwidth_hz, pll_bandwidth_hz : float
            Target amplitude-loop and phase-loop bandwidths in Hz.
        """
        from gyrorotor.design.loops import drive_loop

        return drive_loop(self, bandwidth_hz, pll_bandwidth_hz)

    def sense_loop(self, bandwidth_hz: float = 50.0):
        """Force-to-rebalance sense loop; see :func:`gyrorotor.design.loops.sense_loop`.

        Parameters
        ----------
        bandwidth_hz : float
            Target closed-loop bandwidth in Hz.
        """
        from gyrorotor.design.loops import sense_loop

        return sense_loop(self, bandwidth_hz)

    def report(self, loops: bool = True):
        """Design report table; see :func:`gyrorotor.design.report.gyroscope_report`.

        Parameters
        ----------
        loops : bool
            Include the drive and sense loop figures.
        """
        from gyrorotor.design.report import gyroscope_report

        return gyroscope_report(self, loops=loops)


def _label(phi: np.ndarray, rows: dict[int, np.ndarray]) -> list[tuple[str, int]]:
    """``("E<axis>-<k>", axis)`` per mode from the dominant tip displacement."""
    count = {1: 0, 2: 0}
    out = []
    for k in range(phi.shape[1]):
        axis = 1 if abs(rows[1] @ phi[:, k]) >= abs(rows[2] @ phi[:, k]) else 2
        count[axis] += 1
        out.append((f"E{axis}-{count[axis]}", axis))
    return out
