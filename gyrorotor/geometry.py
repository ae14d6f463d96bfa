"""Physical data of the beam and tip body, and Eq. 2.10 from them.

Cross-sections (sizes along E1 and E2, in m), a material, and tip bodies.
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
from dataclasses import dataclass, fields

from .params import BeamTipBody, Scales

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


def _positive(obj: object, allow_zero: tuple[str, ...] = ()) -> None:
    cls = type(obj).__name__
    for f in fields(obj):
        value = getattr(obj, f.name)
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise TypeError(f"{cls}.{f.name} must be a real number, got {value!r}")
        if not math.isfinite(value):
            raise ValueError(f"{cls}.{f.name}={value!r} is invalid: must be finite")
        if value < 0 or (value == 0 and f.name not in allow_zero):
            rule = ">= 0" if f.name in allow_zero else "> 0"
            raise ValueError(f"{cls}.{f.name}={value!r} is invalid: must be {rule}")


def cowper_box(depth: float, width: float, web: float, flange: float, poisson: float) -> float:
    """Cowper's shear factor of a thin-walled box section.

    Parameters
    ----------
    depth, width : float
        Midline dimensions parallel (h) and normal (b) to the shear force, in m.
    web, flange : float
        Thickness t of the two walls parallel to the force, and t1 of the two
        walls normal to it, in m.
    poisson : float
        Poisson's ratio.

    Returns
    -------
    float
        ``10 (1+nu)(1+3m)^2 / [12+72m+150m^2+90m^3 + nu(11+66m+135m^2+90m^3)
        + 10 n^2 ((3+nu) m + 3 m^2)]`` with ``m = b t1 / (h t)``, ``n = b / h``.

    Examples
    --------
    >>> round(cowper_box(1.0, 1.0, 0.1, 0.1, 0.3), 4)  # 160 (1.3) / (384 + 93.6)
    0.4355
    """
    m = width * flange / (depth * web)
    n = width / depth
    num = 10 * (1 + poisson) * (1 + 3 * m) ** 2
    den = (
        12 + 72 * m + 150 * m**2 + 90 * m**3
        + poisson * (11 + 66 * m + 135 * m**2 + 90 * m**3)
        + 10 * n**2 * ((3 + poisson) * m + 3 * m**2)
    )
    return num / den


def cowper_hollow_circle(ratio: float, poisson: float) -> float:
    """Cowper's shear factor of a hollow circle with radius ratio ``b/a``.

    ``6 (1+nu)(1+m^2)^2 / [(7+6nu)(1+m^2)^2 + (20+12nu) m^2]``; ``m = 0`` is the
    solid circle ``6 (1+nu) / (7+6nu)``.

    Parameters
    ----------
    ratio : float
        Inner over outer radius, in [0, 1).
    poisson : float
        Poisson's ratio.

    Returns
    -------
    float

    Examples
    --------
    >>> round(cowper_hollow_circle(0.5, 0.325), 4)  # 12 mm / 6 mm tube
    0.6224
    """
    m2 = ratio * ratio
    return 6 * (1 + poisson) * (1 + m2) ** 2 / (
        (7 + 6 * poisson) * (1 + m2) ** 2 + (20 + 12 * poisson) * m2
    )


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
        _positive(self, allow_zero=("poisson",))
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
class RectangularTube:
    """Rectangular tube; outer and inner sizes along E1 and E2 in m.

    Examples
    --------
    >>> t = RectangularTube(10e-3, 12.5e-3, 6e-3, 8.5e-3)  # asymmetric system
    >>> round(t.I22 / t.I11, 3)
    1.486
    """

    outer1: float
    outer2: float
    inner1: float
    inner2: float

    def __post_init__(self) -> None:
        _positive(self)
        for i in ("1", "2"):
            if not getattr(self, "inner" + i) < getattr(self, "outer" + i):
                raise ValueError(
                    f"RectangularTube.inner{i}={getattr(self, 'inner' + i)!r} is invalid: "
                    f"must be < outer{i}={getattr(self, 'outer' + i)!r}"
                )

    @property
    def area(self) -> float:
        """Area in m^2."""
        return self.outer1 * self.outer2 - self.inner1 * self.inner2

    @property
    def I11(self) -> float:
        """``int X1^2 dA`` in m^4."""
        return (self.outer2 * self.outer1**3 - self.inner2 * self.inner1**3) / 12

    @property
    def I22(self) -> float:
        """``int X2^2 dA`` in m^4."""
        return (self.outer1 * self.outer2**3 - self.inner1 * self.inner2**3) / 12

    def shear_factors(self, poisson: float) -> tuple[float, float]:
        """Cowper's thin-walled box factors ``(k13, k23)`` (midline dimensions)."""
        h1, h2 = (self.outer1 + self.inner1) / 2, (self.outer2 + self.inner2) / 2
        t1, t2 = (self.outer1 - self.inner1) / 2, (self.outer2 - self.inner2) / 2
        # shear along E1: webs are the walls at +-X2 (thickness t2), flanges at +-X1
        return cowper_box(h1, h2, t2, t1, poisson), cowper_box(h2, h1, t1, t2, poisson)


@dataclass(frozen=True)
class Rectangle:
    """Solid rectangle; sizes along E1 and E2 in m.

    Examples
    --------
    >>> round(Rectangle(0.01, 0.02).shear_factors(0.3)[0], 4)  # 10(1+nu)/(12+11nu)
    0.8497
    """

    size1: float
    size2: float

    def __post_init__(self) -> None:
        _positive(self)

    @property
    def area(self) -> float:
        """Area in m^2."""
        return self.size1 * self.size2

    @property
    def I11(self) -> float:
        """``int X1^2 dA`` in m^4."""
        return self.size2 * self.size1**3 / 12

    @property
    def I22(self) -> float:
        """``int X2^2 dA`` in m^4."""
        return self.size1 * self.size2**3 / 12

    def shear_factors(self, poisson: float) -> tuple[float, float]:
        """Cowper's rectangle factor ``10 (1+nu) / (12 + 11 nu)`` for both directions."""
        k = 10 * (1 + poisson) / (12 + 11 * poisson)
        return k, k


@dataclass(frozen=True)
class CircularTube:
    """Circular tube; outer and inner diameters in m.

    Examples
    --------
    >>> round(CircularTube(12e-3, 6e-3).shear_factors(0.325)[0], 4)
    0.6224
    """

    outer_diameter: float
    inner_diameter: float

    def __post_init__(self) -> None:
        _positive(self)
        if not self.inner_diameter < self.outer_diameter:
            raise ValueError(
                f"CircularTube.inner_diameter={self.inner_diameter!r} is invalid: "
                f"must be < outer_diameter={self.outer_diameter!r}"
            )

    @property
    def area(self) -> float:
        """Area in m^2."""
        return math.pi / 4 * (self.outer_diameter**2 - self.inner_diameter**2)

    @property
    def I11(self) -> float:
        """``int X1^2 dA`` in m^4."""
        return math.pi / 64 * (self.outer_diameter**4 - self.inner_diameter**4)

    @property
    def I22(self) -> float:
        """``int X2^2 dA`` in m^4 (= I11)."""
        return self.I11

    def shear_factors(self, poisson: float) -> tuple[float, float]:
        """Cowper's hollow-circle factor for both directions."""
        k = cowper_hollow_circle(self.inner_diameter / self.outer_diameter, poisson)
        return k, k


@dataclass(frozen=True)
class Circle:
    """Solid circle; diameter in m.

    Examples
    --------
    >>> round(Circle(0.01).shear_factors(0.3)[0], 4)  # 6(1+nu)/(7+6nu)
    0.8864
    """

    diameter: float

    def __post_init__(self) -> None:
        _positive(self)

    @property
    def area(self) -> float:
        """Area in m^2."""
        return math.pi / 4 * self.diameter**2

    @property
    def I11(self) -> float:
        """``int X1^2 dA`` in m^4."""
        return math.pi / 64 * self.diameter**4

    @property
    def I22(self) -> float:
        """``int X2^2 dA`` in m^4 (= I11)."""
        return self.I11

    def shear_factors(self, poisson: float) -> tuple[float, float]:
        """Cowper's solid-circle factor for both directions."""
        k = cowper_hollow_circle(0.0, poisson)
        return k, k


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
        _positive(self)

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
        _positive(self)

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


Section = RectangularTube | Rectangle | CircularTube | Circle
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
