"""membrane: circular dielectric elastomer membrane actuators (Chapter 5).

Hyperelastic materials in casadi, the nondimensional actuator of Eq. 5.7,
equilibria, folds (snap-through and snap-back), path following, dynamics and
python-control export.  Import from the package: ``import membrane as m``.
"""

# --- membrane core (issue 5) ---
from .actuator import VHB4910, CircularMembrane, Elastomer, MembraneScales
from .continuation import ContinuationFold, ContinuationResult, continuation
from .equilibria import Equilibrium, Fold, equilibria, folds
from .lti import linearize, natural_frequency, to_nlsys
from .materials import (
    ArrudaBoyce,
    Gent,
    GentGent,
    GentThomas,
    LopezPamies,
    Material,
    MooneyRivlin,
    NeoHookean,
    Ogden,
    Yeoh,
    invariants,
)
from .paths import Cusp, EquilibriumPath, FoldCurve, fold_curve, trace
from .simulate import SimulationResult, dynamic_snap_through, simulate

__all__ = [
    "VHB4910",
    "CircularMembrane",
    "Elastomer",
    "Equilibrium",
    "ContinuationFold",
    "ContinuationResult",
    "Cusp",
    "EquilibriumPath",
    "Fold",
    "FoldCurve",
    "SimulationResult",
    "continuation",
    "dynamic_snap_through",
    "linearize",
    "natural_frequency",
    "simulate",
    "to_nlsys",
    "fold_curve",
    "trace",
    "MembraneScales",
    "equilibria",
    "folds",
    "ArrudaBoyce",
    "Gent",
    "GentGent",
    "GentThomas",
    "LopezPamies",
    "Material",
    "MooneyRivlin",
    "NeoHookean",
    "Ogden",
    "Yeoh",
    "invariants",
]
# --- end membrane core ---

# --- membrane hybrid actuator (issue 4) ---
from .hybrid import HybridMembrane  # noqa: E402
from .hybrid_bvp import Annulus, AnnulusFailure  # noqa: E402
from .hybrid_results import (  # noqa: E402
    HybridBranch,
    HybridPoint,
    HybridProfile,
    hybrid_plot,
    hybrid_profile_plot,
)

__all__ += [
    "Annulus",
    "AnnulusFailure",
    "HybridBranch",
    "HybridMembrane",
    "HybridPoint",
    "HybridProfile",
    "hybrid_plot",
    "hybrid_profile_plot",
]
# --- end membrane hybrid actuator ---

# --- membrane studies (issue 8) ---
from .feedback import (  # noqa: E402
    ClosedLoopResult,
    PDController,
    pd_design,
    simulate_closed_loop,
)
from .fitting import FitResult, drucker_check, fit, nominal_stress  # noqa: E402
from .optimal import (  # noqa: E402
    OptimalVoltage,
    equilibrium_voltage,
    naive_step,
    optimal_voltage,
    oscillation_amplitude,
)
from .transcription import DirectCollocation, MultipleShooting  # noqa: E402

__all__ += [
    "ClosedLoopResult",
    "DirectCollocation",
    "FitResult",
    "MultipleShooting",
    "OptimalVoltage",
    "PDController",
    "drucker_check",
    "nominal_stress",
    "equilibrium_voltage",
    "fit",
    "naive_step",
    "optimal_voltage",
    "oscillation_amplitude",
    "pd_design",
    "simulate_closed_loop",
]
# --- end membrane studies ---
