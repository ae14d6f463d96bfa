"""gyrorotor: spinning cantilevered Timoshenko beam with a rigid tip body.

Parameters (:mod:`gyrorotor.params`), discretisations (Galerkin, finite
elements), modes, critical speeds, speed sweeps and python-control export.
Import from the package: ``import gyrorotor as g``.
"""

from .discretisation import Discretisation, as_model, discretise
from .params import ASYMMETRIC, SYMMETRIC, BeamTipBody, PhysicalityWarning, Scales

__all__ = [
    "ASYMMETRIC",
    "SYMMETRIC",
    "BeamTipBody",
    "Discretisation",
    "PhysicalityWarning",
    "Scales",
    "as_model",
    "discretise",
]
