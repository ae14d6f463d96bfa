"""Nondimensional parameters of the spinning beam with a rigid tip body (Eq. 2.10).

The beam is a cantilevered Timoshenko beam of length L spinning about its axis
E3 at speed Omega.  The nondimensional groups are (Eq. 2.10)

==========  ==========================================  ========================
name        definition                                  meaning
==========  ==========================================  ========================
``kappa``   G A L^2 / (E I11)                           shear stiffness
``mu``      I11 / (A L^2)                               rotary inertia
``alpha``   I22 / I11                                   bending asymmetry
``k13``     shear correction factor, plane (1, 3)
``k23``     shear correction factor, plane (2, 3)
``eta``     M / (rho A L)                               tip-body mass
``nu11``    J11 / (rho A L^3)                           tip-body inertia about e1
``nu22``    J22 / (rho A L^3)                           tip-body inertia about e2
``nu33``    J33 / (rho A L^3)                           tip-body inertia about e3
``d``       d / L                                       mass-centre offset
==========  ==========================================  ========================

Time is scaled by ``sqrt(rho A L^4 / (E I11))`` and lengths by ``L``; the
optional :class:`Scales` carry those factors for conversion to SI units.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import os
import sys
import warnings
from dataclasses import dataclass, field, fields
from types import MappingProxyType

from gyrorotor.model.geometry import (
    Circle,
    CircularTube,
    Cylinder,
    Material,
    Prism,
    Rectangle,
    RectangularTube,
    Section,
    TipBody,
    cowper_box,
)

__all__ = [
    "ASYMMETRIC",
    "SYMMETRIC",
    "TABLE_2_1",
    "BeamTipBody",
    "PhysicalityWarning",
    "Scales",
    "from_geometry",
    "table_2_1_geometry",
]


class PhysicalityWarning(UserWarning):
    """Parameters are computable but describe no physical rigid body."""


@dataclass(frozen=True)
class Scales:
    """Conversion factors between nondimensional and SI quantities.

    Parameters
    ----------
    frequency : float
        ``sqrt(E I11 / (rho A L^4))`` in rad/s.  A nondimensional frequency or
        speed times this value is in rad/s; nondimensional time divided by it
        is in seconds.
    length : float
        Beam length L in m.  Nondimensional displacements times L are in m.
    force : float
        Force scale ``E I11 / L^2`` in N (generalised forces of the
        nondimensional equations times this value are in N).

    Examples
    --------
    >>> from gyrorotor import Scales
    >>> s = Scales(frequency=2730.7, length=0.08, force=2.0)
    >>> s.moment  # force * length, N m
    0.16
    """

    frequency: float
    length: float
    force: float

    def __post_init__(self) -> None:
        for f in fields(self):
            _check_real(f.name, getattr(self, f.name))
            value = getattr(self, f.name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"Scales.{f.name}={value!r} is invalid: must be finite and > 0")

    @property
    def moment(self) -> float:
        """Moment scale ``E I11 / L`` in N m."""
        return self.force * self.length


def _check_real(name: str, value: object) -> None:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__} {value!r}")


def _outside_stacklevel() -> int:
    """``stacklevel`` that points a warning at the first caller outside gyrorotor.

    Skips this package's frames, :mod:`dataclasses` (``replace``) and the
    generated dataclass ``__init__``, so the warning names the user's line.
    """
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + os.sep  # gyrorotor/
    skip = os.path.abspath(dataclasses.__file__)
    frame, level = sys._getframe(1), 1  # level 1: the function that calls warnings.warn
    while frame.f_back is not None:
        name = frame.f_code.co_filename
        inside = (os.path.abspath(name).startswith(here) or os.path.abspath(name) == skip
                  or (name == "<string>" and frame.f_code.co_name == "__init__"))
        if not inside:
            break
        frame, level = frame.f_back, level + 1
    return level


@dataclass(frozen=True)
class BeamTipBody:
    """Nondimensional parameters of Eq. 2.10 (see the module docstring).

    Validation happens on construction.  ``kappa`` may be ``math.inf`` (a
    shear-rigid Rayleigh beam); with ``mu = 0`` as well it is the
    Euler-Bernoulli beam.  Principal inertias that violate the rigid-body
    triangle inequalities emit a :class:`PhysicalityWarning` but remain
    computable, since the dissertation's parametric studies use them.

    Parameters
    ----------
    kappa : float
        Shear stiffness ``G A L^2 / (E I11)``, > 0, may be ``math.inf``.
    mu : float
        Rotary inertia ``I11 / (A L^2)``, > 0 (0 only with ``kappa = inf``).
    alpha : float
        ``I22 / I11``, > 0.
    k13, k23 : float
        Shear correction factors, > 0.
    eta : float
        Tip mass ratio ``M / (rho A L)``, >= 0.
    nu11, nu22, nu33 : float
        Tip-body principal inertias ``J_ii / (rho A L^3)``, >= 0.
    d : float
        Offset of the tip-body mass centre from the beam tip, ``d / L``, >= 0.
    scales : Scales or None
        SI conversion factors, set by ``from_geometry``; not compared.

    Examples
    --------
    >>> from dataclasses import replace
    >>> from gyrorotor.model.params import SYMMETRIC
    >>> bare = replace(SYMMETRIC, eta=0.0, nu11=0.0, nu22=0.0, nu33=0.0, d=0.0)
    >>> bare.eta
    0.0
    """

    kappa: float
    mu: float
    alpha: float
    k13: float
    k23: float
    eta: float
    nu11: float
    nu22: float
    nu33: float
    d: float
    scales: Scales | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        for f in fields(self):
            if f.name == "scales":
                continue
            value = getattr(self, f.name)
            _check_real(f.name, value)
            if math.isnan(value) or (math.isinf(value) and f.name != "kappa"):
                raise ValueError(f"{f.name}={value!r} is invalid: must be finite")
        if self.scales is not None and not isinstance(self.scales, Scales):
            raise TypeError(f"scales must be a Scales instance or None, got {self.scales!r}")
        for name in ("kappa", "alpha", "k13", "k23"):
            value = getattr(self, name)
            if not value > 0:
                raise ValueError(f"{name}={value!r} is invalid: must be > 0")
        if self.mu < 0:
            raise ValueError(f"mu={self.mu!r} is invalid: must be >= 0")
        if self.mu == 0 and math.isfinite(self.kappa):
            raise ValueError(
                f"mu=0 with kappa={self.kappa!r} is invalid: mu = 0 is allowed only with "
                "kappa = inf (finite shear stiffness with massless rotations is singular)"
            )
        for name in ("eta", "nu11", "nu22", "nu33", "d"):
            value = getattr(self, name)
            if value < 0:
                raise ValueError(f"{name}={value!r} is invalid: must be >= 0")
        n1, n2, n3 = self.nu11, self.nu22, self.nu33
        for a, b, c, text in (
            (n1, n2, n3, "nu11 + nu22 >= nu33"),
            (n2, n3, n1, "nu22 + nu33 >= nu11"),
            (n3, n1, n2, "nu33 + nu11 >= nu22"),
        ):
            if a + b < c * (1 - 1e-12):
                warnings.warn(
                    f"tip-body inertias violate the rigid-body triangle inequality {text} "
                    f"(nu11={n1}, nu22={n2}, nu33={n3}); no rigid body has these inertias",
                    PhysicalityWarning,
                    stacklevel=_outside_stacklevel(),
                )

    @classmethod
    def from_geometry(
        cls,
        section: Section,
        length: float,
        material: Material,
        body: TipBody | None = None,
        offset: float | None = None,
        shear_factors: tuple[float, float] | None = None,
    ) -> BeamTipBody:
        """Parameters and SI :class:`Scales` from physical data (Table 2.1).

        See :func:`gyrorotor.model.geometry.from_geometry` for the parameters: a
        cross-section (``RectangularTube``, ``Rectangle``, ``CircularTube``,
        ``Circle``), the beam length in m, a ``Material``, an optional tip
        body (``Prism``, ``Cylinder``), the mass-centre offset in m (half the
        body length by default) and optional shear factors (Cowper's by
        default).

        Parameters
        ----------
        section : Section
            Beam cross-section.
        length : float
            Beam length in m.
        material : Material
            Beam material.
        body : TipBody, optional
            Rigid tip body.
        offset : float, optional
            Mass-centre offset d in m.
        shear_factors : (float, float), optional
            ``(k13, k23)`` instead of Cowper's factors.

        Examples
        --------
        >>> from gyrorotor.model.geometry import CircularTube, Material
        >>> p = BeamTipBody.from_geometry(CircularTube(12e-3, 6e-3), 0.08,
        ...                               Material(68.9e9, 26e9, 2710.0))
        >>> round(p.k13, 4)
        0.6224
        """
        return from_geometry(section, length, material, body, offset, shear_factors)

    @property
    def symmetric(self) -> bool:
        """True when ``alpha = 1``, ``k13 = k23`` and ``nu11 = nu22``."""
        return self.alpha == 1 and self.k13 == self.k23 and self.nu11 == self.nu22

    @property
    def shear_rigid(self) -> bool:
        """True for ``kappa = inf`` (no shear deformation)."""
        return math.isinf(self.kappa)


# Sec. 2.3: the printed nondimensional sets.  kappa, mu and eta are the
# rectangular system's values, used for both systems (see ERRATA.md).
SYMMETRIC = BeamTipBody(
    kappa=201.1069,
    mu=0.001876,
    alpha=1.0,
    k13=0.4355,
    k23=0.4355,
    eta=0.5068,
    nu11=0.00258875,
    nu22=0.00258875,
    nu33=0.00385782,
    d=0.0625,
)

ASYMMETRIC = BeamTipBody(
    kappa=201.1069,
    mu=0.001876,
    alpha=1.4860,
    k13=0.4355,
    k23=0.4355,
    eta=0.5068,
    nu11=0.003299,
    nu22=0.002144,
    nu33=0.004124,
    d=0.0625,
)


def table_2_1_geometry(system: str) -> tuple[RectangularTube, Prism]:
    """Section and tip body of a Table 2.1 system (as corrected in ERRATA.md), SI units.

    The beam is 80 mm of aluminium (``Material(68.9e9, 26e9, 2710.0)``) in
    both systems.

    Parameters
    ----------
    system : {"symmetric", "asymmetric"}
        The system.

    Returns
    -------
    (RectangularTube, Prism)

    Examples
    --------
    >>> table_2_1_geometry("asymmetric")[0].outer2
    0.0125
    """
    if system == "symmetric":
        return (RectangularTube(10.4e-3, 10.4e-3, 6e-3, 6e-3),
                Prism(10e-3, 17.1e-3, 17.1e-3, 2710.0))
    if system == "asymmetric":
        return (RectangularTube(10e-3, 12.5e-3, 6e-3, 8.5e-3),
                Prism(10e-3, 15e-3, 20e-3, 2710.0))
    raise ValueError(f"system={system!r} is unknown; valid: 'symmetric', 'asymmetric'")


def _table_2_1() -> dict[str, BeamTipBody]:
    # Table 2.1 as corrected in ERRATA.md: aluminium, L = 80 mm, d = half the body length
    material = Material(68.9e9, 26e9, 2710.0, poisson=0.3)
    # The dissertation uses Cowper's square-box factor (m = n = 1: 160 (1 + nu) / (384 + 312 nu))
    # for both systems; the rectangular tube's own box factors would be 0.3552 and 0.5155.
    square_box = cowper_box(1.0, 1.0, 1.0, 1.0, material.poisson)
    return {
        "symmetric": from_geometry(*_with(table_2_1_geometry("symmetric"), material)),
        "asymmetric": from_geometry(*_with(table_2_1_geometry("asymmetric"), material),
                                    shear_factors=(square_box, square_box)),
    }


def _with(geometry: tuple[RectangularTube, Prism], material: Material) -> tuple:
    section, body = geometry
    return section, 0.08, material, body


def from_geometry(
    section: Section,
    length: float,
    material: Material,
    body: TipBody | None = None,
    offset: float | None = None,
    shear_factors: tuple[float, float] | None = None,
) -> BeamTipBody:
    """Nondimensional parameters (Eq. 2.10) and SI scales from physical data.

    Parameters
    ----------
    section : RectangularTube, Rectangle, CircularTube or Circle
        Beam cross-section (sizes along E1, E2 in m).
    length : float
        Beam length L in m, > 0.
    material : Material
        Beam material.
    body : Prism or Cylinder, optional
        Rigid tip body; none gives ``eta = nu = d = 0``.
    offset : float, optional
        Distance d from the beam tip to the body's mass centre in m, >= 0;
        defaults to half the body length.
    shear_factors : (float, float), optional
        ``(k13, k23)``; defaults to Cowper's factors of ``section`` with
        ``material.nu``.

    Returns
    -------
    BeamTipBody
        With ``scales = Scales(sqrt(E I11 / (rho A L^4)) [rad/s], L [m],
        E I11 / L^2 [N])``.

    Examples
    --------
    >>> from gyrorotor.model.geometry import Material, Prism
    >>> from gyrorotor.model.sections import RectangularTube
    >>> from gyrorotor.model.params import from_geometry
    >>> p = from_geometry(RectangularTube(10.4e-3, 10.4e-3, 6e-3, 6e-3), 0.08,
    ...                   Material(68.9e9, 26e9, 2710.0, poisson=0.3),
    ...                   Prism(10e-3, 17.1e-3, 17.1e-3, 2710.0))  # Table 2.1
    >>> round(p.kappa, 2), round(p.k13, 4), round(p.scales.frequency, 1)
    (201.03, 0.4355, 2730.7)
    """
    if not isinstance(section, RectangularTube | Rectangle | CircularTube | Circle):
        raise TypeError(f"section must be a cross-section object, got {type(section).__name__}")
    if not isinstance(material, Material):
        raise TypeError(f"material must be a Material, got {type(material).__name__}")
    if body is not None and not isinstance(body, Prism | Cylinder):
        raise TypeError(f"body must be a Prism, a Cylinder or None, got {type(body).__name__}")
    if isinstance(length, bool) or not isinstance(length, numbers.Real):
        raise TypeError(f"length must be a real number, got {length!r}")
    if not (math.isfinite(length) and length > 0):
        raise ValueError(f"length={length!r} is invalid: must be finite and > 0 (m)")
    if offset is not None:
        if isinstance(offset, bool) or not isinstance(offset, numbers.Real):
            raise TypeError(f"offset must be a real number or None, got {offset!r}")
        if not (math.isfinite(offset) and offset >= 0):
            raise ValueError(f"offset={offset!r} is invalid: must be finite and >= 0 (m)")
    if shear_factors is None:
        k13, k23 = section.shear_factors(material.nu)
    else:
        if len(shear_factors) != 2:
            raise ValueError(f"shear_factors={shear_factors!r} is invalid: expected (k13, k23)")
        k13, k23 = (float(k) for k in shear_factors)
    try:
        A, I11, I22, L = section.area, section.I11, section.I22, float(length)
        rho_A = material.density * A
        if body is None:
            mass, (j11, j22, j33), d = 0.0, (0.0, 0.0, 0.0), 0.0 if offset is None else offset
        else:
            mass, (j11, j22, j33) = body.mass, body.inertia
            d = body.length / 2 if offset is None else offset
        EI = material.E * I11
        scales = Scales(
            frequency=math.sqrt(EI / (rho_A * L**4)), length=L, force=EI / L**2
        )
        params = BeamTipBody(
            kappa=material.G * A * L**2 / EI,
            mu=I11 / (A * L**2),
            alpha=I22 / I11,
            k13=k13,
            k23=k23,
            eta=mass / (rho_A * L),
            nu11=j11 / (rho_A * L**3),
            nu22=j22 / (rho_A * L**3),
            nu33=j33 / (rho_A * L**3),
            d=d / L,
            scales=scales,
        )
    except (OverflowError, ZeroDivisionError) as exc:
        raise ValueError(
            f"the geometry (section {section!r}, length={length!r}) and material give "
            f"nondimensional parameters outside double precision ({exc}); use sizes in m of "
            "realistic magnitude"
        ) from None
    return params


#: The Table 2.1 systems in SI units (geometry of ERRATA.md through :func:`from_geometry`,
#: with :class:`Scales`), so speeds and frequencies may be given as ``rpm(...)``/``hz(...)``.
#: ``"asymmetric"`` agrees with :data:`ASYMMETRIC` to the printed digits.  ``"symmetric"``
#: has the square tube's own kappa = 201.03, mu = 0.0018771, eta = 0.5065 (the printed
#: set uses the rectangular system's values, see ERRATA.md) and nu11 = nu22 = 0.00258812,
#: nu33 = 0.00385715, which are 2.4e-4 and 1.7e-4 below the printed 0.00258875 and
#: 0.00385782 (printed with six digits, they match the geometry to about four).
TABLE_2_1: MappingProxyType = MappingProxyType(_table_2_1())
