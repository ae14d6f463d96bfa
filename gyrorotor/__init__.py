"""gyrorotor: spinning cantilevered Timoshenko beam with a rigid tip body.

Parameters (:mod:`gyrorotor.params`), discretisations (Galerkin, finite
elements), modes, critical speeds, speed sweeps and python-control export.
Import from the package: ``import gyrorotor as g``.
"""

from .discretisation import Discretisation, as_model, discretise
from .params import ASYMMETRIC, SYMMETRIC, BeamTipBody, PhysicalityWarning, Scales

# isort: split
# --- gyrorotor core (issue 2): Galerkin model, modes, critical speeds ---
from .galerkin import GalerkinModel, galerkin
from .geometry import (
    Circle,
    CircularTube,
    Cylinder,
    Material,
    Prism,
    Rectangle,
    RectangularTube,
    from_geometry,
)
from .modal import (
    classify_stability,
    normalise_modes,
    orbit_direction,
    orbit_ratio,
    select_modes,
    shear_energy_ratio,
)
from .modes import Modes, critical_speeds, modes
from .plotting import modes_plot

# --- end gyrorotor core ---
# isort: split
# --- gyrorotor verification (issue 3): closed form, finite elements ---
from . import closed_form
from .fem import FEModel, fem

# --- end gyrorotor verification ---

# isort: split
# --- python-control export and tuning (issue 6) ---
from .lti import ReducedModelWarning, from_rpm, rpm, statespace_family, to_rpm, to_statespace
from .lti_damping import ModalDamping, Rayleigh, parse_damping
from .lti_reduction import ReductionReport, reduction_error
from .tuning import (
    CriticalSpeedMargin,
    Design,
    FrequencySplit,
    ModeFrequency,
    ModeMatch,
    TuningResult,
    tune,
)

# --- end python-control export and tuning ---

# isort: split
# --- speed sweeps (issue 7): tracked Campbell diagrams, stability regions and maps ---
from .orbits import orbit_spans, orbits_plot, spans_plot
from .plotting import campbell_plot, chi_plot, locus_plot, regions_plot, stability_map_plot
from .stability import StabilityMap, StabilityRegions, stability_map, stability_regions
from .sweep import SpeedSweep, sweep

# --- end speed sweeps ---

__all__ = [
    "ASYMMETRIC",
    "SYMMETRIC",
    "BeamTipBody",
    "Discretisation",
    "PhysicalityWarning",
    "Scales",
    "as_model",
    "discretise",
    # gyrorotor core (issue 2)
    "Circle",
    "CircularTube",
    "Cylinder",
    "Material",
    "Prism",
    "Rectangle",
    "RectangularTube",
    "from_geometry",
    "GalerkinModel",
    "Modes",
    "classify_stability",
    "critical_speeds",
    "galerkin",
    "modes",
    "modes_plot",
    "normalise_modes",
    "orbit_direction",
    "orbit_ratio",
    "select_modes",
    "shear_energy_ratio",
    # gyrorotor verification (issue 3)
    "FEModel",
    "closed_form",
    "fem",
    # python-control export and tuning (issue 6)
    "CriticalSpeedMargin",
    "Design",
    "FrequencySplit",
    "ModalDamping",
    "ModeFrequency",
    "ModeMatch",
    "Rayleigh",
    "ReducedModelWarning",
    "ReductionReport",
    "TuningResult",
    "from_rpm",
    "parse_damping",
    "reduction_error",
    "rpm",
    "statespace_family",
    "to_rpm",
    "to_statespace",
    "tune",
    # speed sweeps (issue 7)
    "SpeedSweep",
    "StabilityMap",
    "StabilityRegions",
    "campbell_plot",
    "chi_plot",
    "locus_plot",
    "orbit_spans",
    "orbits_plot",
    "regions_plot",
    "spans_plot",
    "stability_map",
    "stability_map_plot",
    "stability_regions",
    "sweep",
]
