"""Periodic steady states of the membrane under periodic voltage (issue 17).

Modules: ``harmonic`` (harmonic
balance with AFT in casadi), ``floquet`` (CVODES monodromy, Magnus, Hill),
``orbit`` (one orbit), ``branch`` and ``doubling`` (continuation, folds, period
doubling, branch switching), ``backbone``, ``boundary`` (AC instability map),
``plot``; ``collocation`` and ``collocation_orbit`` (Gauss collocation in time, the
cross-check of harmonic balance); ``viscous*`` (viscoelastic membranes), ``adaptive``
(harmonics along a branch).  The voltages themselves (``waveform``, ``piecewise``) live in
:mod:`membrane.actuator`, since :func:`membrane.simulate` takes them too.  Users
import from the package (``import membrane as m``); this ``__init__`` re-exports nothing.
"""
