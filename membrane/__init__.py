"""membrane: circular dielectric elastomer membrane actuators (Chapter 5).

Hyperelastic materials in casadi, the nondimensional actuator of Eq. 5.7,
equilibria, folds (snap-through and snap-back), path following, dynamics and
python-control export.  Import from the package: ``import membrane as m``.
"""

from __future__ import annotations

import importlib
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("gyromembrane")
except PackageNotFoundError:  # pragma: no cover - a source tree that is not installed
    __version__ = "0+unknown"

#: Module -> the public names it defines.  Modules load on first use, so
#: ``import membrane`` stays cheap (no python-control, matplotlib or felupe).
_PUBLIC: dict[str, tuple[str, ...]] = {
    "membrane.actuator.continuation": (
        "ContinuationFold", "ContinuationResult", "continuation",
    ),
    "membrane.actuator.equilibria": (
        "Equilibrium", "Fold", "equilibria", "folds",
    ),
    "membrane.actuator.lti": (
        "linearize", "natural_frequency", "to_nlsys",
    ),
    "membrane.actuator.membrane": (
        "CircularMembrane",
    ),
    "membrane.actuator.scales": (
        "Elastomer", "MembraneScales", "VHB4910",
    ),
    "membrane.actuator.paths": (
        "Cusp", "EquilibriumPath", "FoldCurve", "fold_curve", "trace",
    ),
    "membrane.actuator.simulate": (
        "SimulationError", "SimulationResult", "dynamic_snap_through", "simulate",
    ),
    "membrane.control.feedback": (
        "ClosedLoopResult", "PDController", "pd_design", "simulate_closed_loop",
    ),
    "membrane.control.moves": (
        "equilibrium_voltage", "naive_step", "oscillation_amplitude",
    ),
    "membrane.control.optimal": (
        "OptimalVoltage", "optimal_voltage",
    ),
    "membrane.control.transcription": (
        "DirectCollocation", "MultipleShooting",
    ),
    "membrane.fitting.branches": (
        "BranchFit", "fit_creep", "fit_relaxation", "relaxation_stress",
    ),
    "membrane.fitting.fit": (
        "FitResult", "drucker_check", "fit", "nominal_stress",
    ),
    "membrane.hybrid.bvp": (
        "Annulus", "AnnulusFailure",
    ),
    "membrane.hybrid.model": (
        "HybridMembrane",
    ),
    "membrane.hybrid.spectral": (
        "HybridAccuracyWarning",
    ),
    "membrane.hybrid.results": (
        "HybridBranch", "HybridPoint", "HybridProfile", "hybrid_plot",
        "hybrid_profile_plot",
    ),
    "membrane.periodic.adaptive": ("BranchStopWarning",),
    "membrane.periodic.backbone": (
        "Backbone", "backbone",
    ),
    "membrane.periodic.boundary": (
        "StabilityBoundary", "ac_stability_boundary",
    ),
    "membrane.periodic.branch": (
        "BranchPoint", "ResponseBranch", "continue_orbit", "frequency_response",
    ),
    "membrane.periodic.collocation_orbit": (
        "CollocationOrbit", "collocation_orbit",
    ),
    "membrane.periodic.orbit": (
        "PeriodicAccuracyWarning", "PeriodicOrbit", "periodic_orbit",
    ),
    "membrane.actuator.piecewise": (
        "PiecewiseWaveform",
    ),
    "membrane.actuator.waveform": (
        "Waveform",
    ),
    "membrane.materials.hyperelastic": (
        "Material", "invariants",
    ),
    "membrane.materials.models": (
        "Gent", "GentGent", "GentThomas", "MooneyRivlin", "NeoHookean",
    ),
    "membrane.materials.series": (
        "ArrudaBoyce", "LopezPamies", "Ogden", "Yeoh",
    ),
    "membrane.materials.viscoelastic": (
        "InstantaneousMaterial", "MaxwellBranch", "VHB4910_G_EQ", "VHB4910_VISCOELASTIC",
        "ViscoelasticMaterial",
    ),
}
#: Public names that are modules themselves.
_MODULES: dict[str, str] = {
    "fe": "membrane.hybrid.fe",
}
_EXPORTS: dict[str, str] = {name: mod for mod, names in _PUBLIC.items() for name in names}

__all__ = sorted([*_EXPORTS, *_MODULES])


def __getattr__(name: str) -> object:
    """Import the module behind a public name on first use (PEP 562)."""
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
    elif name in _MODULES:
        value = importlib.import_module(_MODULES[name])
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # later look-ups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
