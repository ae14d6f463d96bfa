"""The single-active actuator of Eq. 5.7: the membrane, its equilibria and
folds, path following (generic pseudo-arclength continuation), voltage programs
(``waveform``: DC + AC and any Fourier series; ``piecewise``: square and pulse
voltages), simulation and the linearised (python-control) model.

Users import from the package (``import membrane as m``); the modules
here are where readers find the code.  This ``__init__`` re-exports nothing,
so every module path imports the module (``membrane.actuator.<module>``)
and no function shadows a module of the same name.
"""
