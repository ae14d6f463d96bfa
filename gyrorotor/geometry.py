"""Physical data of the beam and tip body, and Eq. 2.10 from them.

Cross-sections (:mod:`gyrorotor.sections`, sizes along E1 and E2 in m), a
material, and tip bodies.
:func:`from_geometry` (also ``BeamTipBody.from_geometry``) turns them into the
nondimensional parameters of Eq. 2.10 with the SI :class:`~gyrorotor.params.Scales`.

Area moments follow the dissertation: ``I11 = int X1^2 dA`` (bending in the
(1, 3) plane, displacement u1) and ``I22 = int X2^2 dA``.  Shear correction
factors are Cowper's (J. Appl. Mech. 33, 1966, Table 1): ``k13`` for shear
along E1, ``k23`` along E2.  For the rectangular tube the thin-walled box
formula is used with midline dimensions; it gives
``160 (1 + nu) / (384 + 312 nu)`` for a square box (ERRATA.md).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

from .params import BeamTipBody, Scales
from .sections import (
    Circle,
    CircularTube,
    Rectangle,
    RectangularTube,
    Section,
    check_positive,
    cowper_box,
    cowper_hollow_circle,
)

__all__ = [
    "Circle",
    "CircularTube",
    "Cylinder",
    "Material",
    "Prism",
    "Rectangle",
    "RectangularTube",
    "Section",
    "TipBody",
    "cowper_box",
    "cowper_hollow_circle",
    "from_geometry",
]


@dataclass(frozen=True)
class Material:
    """Isotropic beam material (SI units).

    Parameters
    ----------
    E : float
        Young's modulus in Pa, > 0.
    G : float
        Shear modulus in Pa, > 0.
    density : float
        Mass density in kg/m^3, > 0.
    poisson : float, optional
        Poisson's ratio in (-1, 0.5] for the shear factors; defaults to
        ``E / (2 G) - 1``.

    Examples
    --------
    >>> round(Material(68.9e9, 26e9, 2710).nu, 3)
    0.325
    """

    E: float
    G: float
    density: float
    poisson: float | None = None

    def __post_init__(self) -> None:
        check_positive(self, allow_zero=("poisson",))
        if self.poisson is None:
            nu = self.E / (2 * self.G) - 1
            if not -1 < nu <= 0.5:
                raise ValueError(
                    f"E={self.E!r} and G={self.G!r} imply poisson={nu:.4g}, outside (-1, 0.5]; "
                    "give poisson explicitly"
                )
        elif not self.poisson <= 0.5:
            raise ValueError(f"Material.poisson={self.poisson!r} is invalid: must be in [0, 0.5]")

    @property
    def nu(self) -> float:
        """Poisson's ratio used for the shear factors."""
        return self.E / (2 * self.G) - 1 if self.poisson is None else float(self.poisson)


@dataclass(frozen=True)
class Prism:
    """Homogeneous rectangular prism at the tip (SI units).

    Parameters
    ----------
    length : float
        Size along the beam axis E3, m.
    size1, size2 : float
        Sizes along E1 and E2, m.
    density : float
        kg/m^3.

    Examples
    --------
    >>> p = Prism(10e-3, 17.1e-3, 17.1e-3, 2710.0)
    >>> round(p.mass * 1e3, 3)  # g
    7.924
    """

    length: float
    size1: float
    size2: float
    density: float

    def __post_init__(self) -> None:
        check_positive(self)

    @property
    def mass(self) -> float:
        """Mass in kg."""
        return self.density * self.length * self.size1 * self.size2

    @property
    def inertia(self) -> tuple[float, float, float]:
        """Principal inertias ``(J11, J22, J33)`` about the mass centre, kg m^2."""
        m, a, b, c = self.mass, self.size1, self.size2, self.length
        return m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12


@dataclass(frozen=True)
class Cylinder:
    """Homogeneous circular cylinder at the tip, coaxial with the beam (SI units).

    Parameters
    ----------
    length : float
        Size along the beam axis E3, m.
    diameter : float
        m.
    density : float
        kg/m^3.

    Examples
    --------
    >>> c = Cylinder(0.01, 0.02, 1000.0)
    >>> round(c.inertia[2] / (c.mass * 0.01**2), 3)  # J33 = M R^2 / 2
    0.5
    """

    length: float
    diameter: float
    density: float

    def __post_init__(self) -> None:
        check_positive(self)

    @property
    def mass(self) -> float:
        """Mass in kg."""
        return self.density * math.pi / 4 * self.diameter**2 * self.length

    @property
    def inertia(self) -> tuple[float, float, float]:
        """Principal inertias ``(J11, J22, J33)`` about the mass centre, kg m^2."""
        m, r, c = self.mass, self.diameter / 2, self.length
        j = m * (3 * r * r + c * c) / 12
        return j, j, m * r * r / 2


TipBody = Prism | Cylinder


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
    >>> from gyrorotor.geometry import Material, Prism, RectangularTube, from_geometry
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
    return BeamTipBody(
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
