"""Viscoelastic membrane materials: an equilibrium network plus Maxwell branches.

The rheological model of Zhao, Koh and Suo (2011) and Hong (2011): the free
energy density is that of an equilibrium (long-term) network plus one
Maxwell branch per relaxation process::

    u(lam, xi) = u_eq(lam, lam) + sum_b m_b u_b(lam / xi_b, lam / xi_b)

(over the equilibrium shear modulus mu), where ``xi_b`` is the equibiaxial
inelastic (dashpot) stretch of branch ``b`` and ``m_b = mu_b / mu`` its
modulus ratio.  Each branch has its own evolution law, derived from its
energy by casadi AD: a Newtonian dashpot of viscosity ``eta_b = mu_b tau_b``
driven by the thermodynamic force ``-du_b/dxi_b``::

    dxi_b/dtau = -(xi_b^2 / (12 tau_b)) d u_b(lam/xi_b) / d xi_b

For neo-Hookean branches this is exactly the law of Zhao, Koh and Suo (2011),
``dxi/dt = xi/(6 tau) ((lam/xi)^2 - (xi/lam)^4)``; at small strain it relaxes
the branch stress with the time constant ``tau_b``.  The dissipation rate
``-m_b (du_b/dxi_b) xi_b' = 12 m_b tau_b (xi_b'/xi_b)^2`` is non-negative
(second law).

A ``ViscoelasticMaterial`` is a :class:`~membrane.materials.hyperelastic.Material`
whose (equilibrium) energy is the long-term network: every elastic analysis
(equilibria, folds, paths) of a membrane made of it is the long-term one.
:meth:`ViscoelasticMaterial.instantaneous` freezes the inelastic stretches and
gives the instantaneous (glassy) elastic material.  The dynamics with the
inelastic stretches as extra states live in
:class:`~membrane.actuator.membrane.CircularMembrane`.

Relaxation times are nondimensional (plain floats, in units of the membrane
time scale ``R0 sqrt(rho/mu)``) or physical (``gyromembrane.units.seconds``),
converted by a membrane built with ``from_physical``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from gyromembrane.units import is_quantity, nondimensional
from membrane._checks import is_real, real
from membrane.materials.hyperelastic import Material
from membrane.materials.models import NeoHookean
from membrane.materials.series import ArrudaBoyce

__all__ = ["VHB4910_VISCOELASTIC", "MaxwellBranch", "ViscoelasticMaterial"]


@dataclass(frozen=True)
class MaxwellBranch:
    """One Maxwell branch: a hyperelastic spring in series with a Newtonian dashpot.

    Parameters
    ----------
    material : Material
        Energy of the spring (normalised by its own modulus; no lock-up).
    modulus : float
        Branch shear modulus over the equilibrium network's mu (>= 0).
    time : float or Quantity
        Relaxation time ``eta_b / mu_b``: nondimensional (> 0, ``math.inf`` for a
        branch that never relaxes) or ``seconds(...)``.

    Examples
    --------
    >>> import membrane as m
    >>> from gyromembrane.units import seconds
    >>> b = MaxwellBranch(m.NeoHookean(), 1.7, seconds(0.6))
    >>> b.modulus, b.time
    (1.7, 0.6 s)
    """

    material: Material
    modulus: float
    time: Any

    def __post_init__(self) -> None:
        if not isinstance(self.material, Material) or isinstance(self.material,
                                                                 ViscoelasticMaterial):
            raise TypeError(f"MaxwellBranch: material must be an elastic membrane.Material, "
                            f"got {self.material!r}")
        if math.isfinite(self.material.max_stretch):
            raise ValueError(f"MaxwellBranch: the branch material must have no lock-up (its "
                             f"elastic stretch is not checked), got {self.material!r}")
        object.__setattr__(self, "modulus", real("MaxwellBranch", "modulus", self.modulus,
                                                  nonnegative=True))
        if is_quantity(self.time):
            si = nondimensional(self.time, "time", 1.0, "MaxwellBranch.time")
            if not (si > 0 and math.isfinite(si)):
                raise ValueError(f"MaxwellBranch: time must be positive, got {self.time!r}")
        else:
            if not is_real(self.time):
                raise TypeError(f"MaxwellBranch: time must be a real number or seconds(...), "
                                f"got {self.time!r}")
            t = float(self.time)
            if not t > 0:  # NaN fails too
                raise ValueError(f"MaxwellBranch: time must be positive (math.inf: never "
                                 f"relaxes), got {self.time!r}")
            object.__setattr__(self, "time", t)

    def __hash__(self) -> int:  # a Quantity time is unhashable; hash its SI value
        t = self.time
        key = (t.kind, float(t.si)) if is_quantity(t) and hasattr(t, "si") else t
        return hash((self.material, self.modulus, key))

    def nondimensional_time(self, time_scale: float | None) -> float:
        """Relaxation time in units of ``time_scale`` (s); raises for seconds without one.

        Parameters
        ----------
        time_scale : float or None
            The membrane time scale ``R0 sqrt(rho/mu)`` in s, or None (nondimensional).

        Examples
        --------
        >>> import membrane as m
        >>> from gyromembrane.units import seconds
        >>> MaxwellBranch(m.NeoHookean(), 1.0, seconds(2.0)).nondimensional_time(1e-3)
        2000.0
        """
        return float(nondimensional(self.time, "time", time_scale, "relaxation time"))


def _branch(item: Any, index: int) -> MaxwellBranch:
    if isinstance(item, MaxwellBranch):
        return item
    if isinstance(item, (tuple, list)) and len(item) == 2:
        material, time = item
        if not isinstance(material, Material):
            raise TypeError(f"ViscoelasticMaterial: branches[{index}][0] must be a Material, "
                            f"got {material!r}")
        return MaxwellBranch(material, material.shear_ratio, time)
    if isinstance(item, (tuple, list)) and len(item) == 3:
        return MaxwellBranch(*item)
    raise TypeError(f"ViscoelasticMaterial: branches[{index}] must be (material, tau), "
                    f"(material, modulus, tau) or a MaxwellBranch, got {item!r}")


@dataclass(frozen=True)
class ViscoelasticMaterial(Material):
    """Equilibrium network plus Maxwell branches (Zhao, Koh & Suo 2011; Hong 2011).

    Parameters
    ----------
    equilibrium : Material
        The long-term network (normalised by mu, the membrane's shear modulus).
    branches : sequence
        Each ``(material, tau)`` (branch modulus = the material's implied shear
        ratio, 1 for a consistent material), ``(material, modulus, tau)`` with
        ``modulus = mu_b / mu``, or a :class:`MaxwellBranch`.
    strict : bool
        Keyword only: check the equilibrium network's consistency (default True).

    Examples
    --------
    >>> import membrane as m
    >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(Jm=138.8),
    ...                            branches=[(m.NeoHookean(), 2.0, 50.0)])
    >>> v.n_branches, v.instantaneous_modulus
    (1, 3.0)
    >>> round(float(v.material_function(2.0)), 6) == round(float(m.Gent(Jm=138.8)
    ...     .material_function(2.0)), 6)  # the long-term network
    True
    """

    equilibrium: Material = field(default_factory=NeoHookean)
    branches: tuple = ()

    def _validate(self) -> None:
        if not isinstance(self.equilibrium, Material) or isinstance(self.equilibrium,
                                                                    ViscoelasticMaterial):
            raise TypeError(f"ViscoelasticMaterial: equilibrium must be an elastic "
                            f"membrane.Material, got {self.equilibrium!r}")
        if isinstance(self.branches, (str, bytes)) or not hasattr(self.branches, "__iter__"):
            raise TypeError(f"ViscoelasticMaterial: branches must be a sequence, got "
                            f"{self.branches!r}")
        object.__setattr__(self, "branches",
                           tuple(_branch(b, i) for i, b in enumerate(self.branches)))

    # ------------------------------------------------------- Material contract
    def energy(self, lam1: Any, lam2: Any) -> Any:
        """Long-term energy: the equilibrium network's (branches relaxed, ``xi = lam``).

        Parameters
        ----------
        lam1, lam2 : float or casadi SX/MX
            In-plane principal stretches.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(), branches=[])
        >>> float(v.energy(1.0, 1.0))
        0.0
        """
        return self.equilibrium.energy(lam1, lam2)

    def consistency(self) -> tuple[str, float, float]:
        """The equilibrium network's consistency condition.

        Examples
        --------
        >>> import membrane as m
        >>> m.VHB4910_VISCOELASTIC.consistency()[1:]
        (1.0, 1.0)
        """
        return self.equilibrium.consistency()

    def _rescaled(self, factor: float) -> ViscoelasticMaterial:
        return ViscoelasticMaterial(
            equilibrium=self.equilibrium._rescaled(factor),
            branches=[MaxwellBranch(b.material, b.modulus / factor, b.time)
                      for b in self.branches], strict=self.strict)

    @property
    def parameters(self) -> dict[str, float]:
        """The equilibrium network's coefficients (the branches are in :attr:`branches`)."""
        return self.equilibrium.parameters

    @classmethod
    def _fields(cls, values: dict[str, Any]) -> dict[str, Any]:
        raise TypeError("ViscoelasticMaterial: use with_parameters on an instance")

    def with_parameters(self, *, strict: bool = True, **values: float) -> ViscoelasticMaterial:
        """Copy with some equilibrium-network coefficients replaced (branches kept).

        Parameters
        ----------
        strict : bool
            Check the consistency condition of the result.
        **values : float
            Coefficients by the names of :attr:`parameters`.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(Jm=100.0), branches=[])
        >>> v.with_parameters(Jm=138.8).equilibrium
        Gent(Jm=138.8)
        """
        eq = self.equilibrium.with_parameters(strict=strict, **values)
        return ViscoelasticMaterial(equilibrium=eq, branches=self.branches, strict=strict)

    def parametric_energy(self, lam1: Any, lam2: Any, parameters: dict[str, Any]) -> Any:
        """The equilibrium network's :meth:`Material.parametric_energy`.

        Parameters
        ----------
        lam1, lam2 : float or casadi SX/MX
            In-plane principal stretches.
        parameters : dict
            Equilibrium-network coefficients by name (possibly casadi symbols).

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.Gent(), branches=[])
        >>> round(float(v.parametric_energy(2.0, 2.0, {"Jm": 50.0})), 6) == round(
        ...     float(m.Gent(Jm=50.0).strain_energy(2.0)), 6)
        True
        """
        return self.equilibrium.parametric_energy(lam1, lam2, parameters)

    @property
    def lockup_invariant(self) -> float:
        """The equilibrium network's lock-up ``I1 - 3``."""
        return self.equilibrium.lockup_invariant

    # ------------------------------------------------------------- viscoelastic
    @property
    def n_branches(self) -> int:
        """Number of Maxwell branches (inelastic stretches)."""
        return len(self.branches)

    @property
    def moduli(self) -> tuple[float, ...]:
        """Branch moduli ``mu_b / mu``."""
        return tuple(b.modulus for b in self.branches)

    @property
    def instantaneous_modulus(self) -> float:
        """Small-strain instantaneous shear modulus over mu: ``1 + sum_b m_b``."""
        return self.shear_ratio + sum(b.modulus * b.material.shear_ratio for b in self.branches)

    def total_energy(self, lam: Any, inelastic: Any) -> Any:
        """Equibiaxial free energy ``u_eq(lam) + sum_b m_b u_b(lam/xi_b)`` (casadi or float).

        Parameters
        ----------
        lam : float or casadi SX/MX
            Equibiaxial stretch.
        inelastic : sequence of float or casadi SX/MX
            One inelastic stretch per branch.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
        ...                            branches=[(m.NeoHookean(), 2.0, 1.0)])
        >>> float(v.total_energy(1.5, [1.5])) == float(m.NeoHookean().strain_energy(1.5))
        True
        """
        u = self.equilibrium.energy(lam, lam)
        for i, b in enumerate(self.branches):
            if b.modulus != 0:  # a zero branch adds nothing, exactly
                e = lam / inelastic[i]
                u = u + b.modulus * b.material.energy(e, e)
        return u

    def flow_rates(self, lam: Any, inelastic: Any, times: Any) -> list[Any]:
        """Evolution laws ``dxi_b/dtau = -(xi_b^2 / (12 tau_b)) du_b/dxi_b`` (casadi SX).

        Parameters
        ----------
        lam : casadi SX
            Equibiaxial stretch.
        inelastic : casadi SX
            Vector of the inelastic stretches (one per branch).
        times : sequence of float
            Nondimensional relaxation times (``math.inf``: frozen).

        Examples
        --------
        >>> import casadi as ca, membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
        ...                            branches=[(m.NeoHookean(), 1.0, 2.0)])
        >>> lam, xi = ca.SX.sym("lam"), ca.SX.sym("xi", 1)
        >>> f = ca.Function("f", [lam, xi], [v.flow_rates(lam, xi, [2.0])[0]])
        >>> round(float(f(1.0 + 1e-6, 1.0)) / 1e-6, 4)  # (lam - xi)/tau at small strain
        0.5
        """
        import casadi as ca

        out = []
        for i, (b, tau) in enumerate(zip(self.branches, times, strict=True)):
            if math.isinf(tau):
                out.append(ca.SX(0))
                continue
            xi = inelastic[i]
            e = lam / xi
            ub = b.material.energy(e, e)
            out.append(-(xi**2) / (12 * tau) * ca.gradient(ub, xi))
        return out

    def instantaneous(self, inelastic: Any = None) -> InstantaneousMaterial:
        """Elastic material with the inelastic stretches frozen (default: all 1, virgin).

        Parameters
        ----------
        inelastic : float or sequence of float, optional
            The frozen inelastic stretches (one per branch, or one for all; > 0).

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
        ...                            branches=[(m.NeoHookean(), 2.0, 1.0)])
        >>> round(float(v.instantaneous().material_stiffness(1.0)) / 12, 12)  # 1 + 2
        3.0
        """
        if inelastic is None:
            inelastic = 1.0
        if not hasattr(inelastic, "__len__"):
            inelastic = [inelastic] * self.n_branches
        if len(inelastic) != self.n_branches:
            raise ValueError(f"ViscoelasticMaterial.instantaneous: inelastic needs "
                             f"{self.n_branches} values (one per branch), got {inelastic!r}")
        xi = tuple(real("ViscoelasticMaterial.instantaneous", "inelastic", x, positive=True)
                   for x in inelastic)
        return InstantaneousMaterial(self, xi, strict=False)


@dataclass(frozen=True)
class InstantaneousMaterial(Material):
    """A viscoelastic material with frozen inelastic stretches: an elastic material.

    Parameters
    ----------
    viscoelastic : ViscoelasticMaterial
        The material.
    inelastic : tuple of float
        The frozen inelastic stretches (one per branch).
    strict : bool
        Keyword only; ignored (the energy is not zero-based when ``xi != 1``).

    Examples
    --------
    >>> import membrane as m
    >>> v = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
    ...                            branches=[(m.NeoHookean(), 2.0, 1.0)])
    >>> round(float(v.instantaneous(1.0).material_function(1.5)), 9) == round(
    ...     3 * float(m.NeoHookean().material_function(1.5)), 9)
    True
    """

    viscoelastic: ViscoelasticMaterial = field(default_factory=ViscoelasticMaterial)
    inelastic: tuple = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "strict", False)
        if not isinstance(self.viscoelastic, ViscoelasticMaterial):
            raise TypeError(f"InstantaneousMaterial: viscoelastic must be a "
                            f"ViscoelasticMaterial, got {self.viscoelastic!r}")
        v = self.viscoelastic
        if not hasattr(self.inelastic, "__len__") or len(self.inelastic) != v.n_branches:
            raise ValueError(f"InstantaneousMaterial: inelastic needs {v.n_branches} values "
                             f"(one per branch), got {self.inelastic!r}")
        xi = tuple(real("InstantaneousMaterial", "inelastic", x, positive=True)
                   for x in self.inelastic)
        object.__setattr__(self, "inelastic", xi)
        super().__post_init__()

    def energy(self, lam1: Any, lam2: Any) -> Any:
        """``u_eq(lam1, lam2) + sum_b m_b u_b(lam1/xi_b, lam2/xi_b)``.

        Parameters
        ----------
        lam1, lam2 : float or casadi SX/MX
            In-plane principal stretches.

        Examples
        --------
        >>> import membrane as m
        >>> v = m.ViscoelasticMaterial(equilibrium=m.NeoHookean(),
        ...                            branches=[(m.NeoHookean(), 2.0, 1.0)])
        >>> float(v.instantaneous(1.0).energy(1.0, 1.0))
        0.0
        """
        v = self.viscoelastic
        u = v.equilibrium.energy(lam1, lam2)
        for b, xi in zip(v.branches, self.inelastic, strict=True):
            if b.modulus != 0:
                u = u + b.modulus * b.material.energy(lam1 / xi, lam2 / xi)
        return u

    def consistency(self) -> tuple[str, float, float]:
        """Not normalised: the implied shear ratio is reported as it is.

        Examples
        --------
        >>> import membrane as m
        >>> round(m.VHB4910_VISCOELASTIC.instantaneous().consistency()[1], 4)
        5.1289
        """
        r = self.shear_ratio
        return ("instantaneous shear ratio", r, r)

    def _rescaled(self, factor: float) -> InstantaneousMaterial:
        return InstantaneousMaterial(self.viscoelastic._rescaled(factor), self.inelastic)

    @property
    def parameters(self) -> dict[str, float]:
        """No free coefficients."""
        return {}

    @classmethod
    def _fields(cls, values: dict[str, Any]) -> dict[str, Any]:
        raise TypeError("InstantaneousMaterial has no free coefficients")

    @property
    def lockup_invariant(self) -> float:
        """The equilibrium network's lock-up ``I1 - 3``."""
        return self.viscoelastic.lockup_invariant


#: VHB 4910 (Wang, Decker, Henann & Chester, J. Mech. Phys. Solids 95 (2016) 213-229):
#: Arruda-Boyce equilibrium network, G_eq = 15.36 kPa, locking stretch 5.99 (N = 5.99^2),
#: and three neo-Hookean Maxwell branches G = 26.06, 26.53, 10.83 kPa with
#: tau = 0.6074, 6.56, 61.25 s.  Values as transcribed in E. M. Stewart and L. Anand's
#: open FEniCS code (2023) "VHB material properties taken from Wang et al., JMPS (2016)";
#: not checked against the paper itself.  Their branches use a linear evolution of
#: ``A = C_v^-1``; here the Zhao-Koh-Suo law (same small-strain relaxation times).
#: Moduli are relative to G_eq: build the membrane with shear_modulus=VHB4910_G_EQ.
VHB4910_G_EQ: float = 15.36e3


def _vhb() -> ViscoelasticMaterial:
    from gyromembrane.units import seconds

    g = VHB4910_G_EQ
    return ViscoelasticMaterial(
        equilibrium=ArrudaBoyce(N=5.99**2),
        branches=[(NeoHookean(), 26.06e3 / g, seconds(0.6074)),
                  (NeoHookean(), 26.53e3 / g, seconds(6.56)),
                  (NeoHookean(), 10.83e3 / g, seconds(61.25))])


VHB4910_VISCOELASTIC: ViscoelasticMaterial = _vhb()
