"""One periodic orbit by Gauss collocation vs harmonic balance at equal accuracy (issue 17).

Gent membrane, chi = 1, phi = 0.2 + 0.05 shape(1.5 tau), damping 0.05 (smooth) or 0.2
(square wave).  For each method the cheapest discretisation whose stretch error
(max over 64 equally spaced times, against a converged reference) meets the target is
found by refinement, then one orbit is timed with it, side by side in the same run:

- cold: the casadi system is built first (the first orbit of a new discretisation);
- warm: the system is cached (every further orbit, e.g. along a branch).

Each orbit includes its error estimate (collocation: a second solve on the halved mesh;
HB: the harmonic tail) and its Floquet multipliers (collocation: condensed from its
Jacobian; HB: Hill's method, no CVODES run for either).

Smooth ``cos`` forcing: both converge fast (HB exponentially, collocation at order 2d at
the mesh points).  Square wave ``sign(cos)``: collocation puts mesh points at the switches
and keeps its order; HB on the truncated Fourier series converges like 1/H (``phi^2``
loses the tail's mean), so its H for a target is extrapolated where it is out of reach.
Run: ``python benchmarks/bench_collocation.py [--target 1e-8] [--square-target 3e-4]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402

import numpy as np  # noqa: E402

import membrane as m  # noqa: E402
from membrane.periodic import collocation, harmonic  # noqa: E402

DC, AC, OMEGA = 0.2, 0.05, 1.5
warnings.simplefilter("ignore", m.PeriodicAccuracyWarning)


def _clear() -> None:
    harmonic.harmonic_system.cache_clear()
    collocation._cached_system.cache_clear()


def _timed(fn, repeat: int = 3) -> tuple[float, float, object]:
    _clear()
    start = time.perf_counter()
    orbit = fn()
    cold = time.perf_counter() - start
    warm = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        warm.append(time.perf_counter() - start)
    return cold, min(warm), orbit


def _error(orbit, ref, period: float) -> float:
    t = period * np.arange(64) / 64
    return float(np.max(np.abs(orbit_stretch(orbit, t) - orbit_stretch(ref, t))))


def orbit_stretch(orbit, t: np.ndarray) -> np.ndarray:
    if isinstance(orbit, m.CollocationOrbit):
        return orbit.states_at(t)[:, 0]
    _, lam, _ = orbit.dense(64 * 16)  # trigonometric interpolant, exact at these times
    return lam[:: 16]


def cheapest(make, levels, ref, period, target):
    for level in levels:
        orbit = make(level)
        err = _error(orbit, ref, period)
        if err <= target:
            return level, err
    return None, err


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", type=float, default=1e-8)
    parser.add_argument("--square-target", type=float, default=3e-4)
    args = parser.parse_args()
    period = 2 * np.pi / OMEGA
    rows = []

    mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    ref = m.collocation_orbit(mem, DC, AC, OMEGA, mesh=64, degree=8)
    hb_make = lambda h: m.periodic_orbit(mem, DC, AC, OMEGA, harmonics=h, floquet="hill")  # noqa: E731
    co_make = lambda k: m.collocation_orbit(mem, DC, AC, OMEGA, mesh=k, degree=4)  # noqa: E731
    h, eh = cheapest(hb_make, range(4, 41, 2), ref, period, args.target)
    k, ek = cheapest(co_make, (8, 12, 16, 20, 24, 32, 40, 48, 64, 96), ref, period, args.target)
    rows.append(("smooth cos", args.target, f"H={h}", eh, _timed(lambda: hb_make(h)),
                 f"m={k},d=4", ek, _timed(lambda: co_make(k))))

    mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.2)
    square = m.PiecewiseWaveform.square(DC, AC)
    ref = m.collocation_orbit(mem, DC, AC, OMEGA, waveform=square, mesh=80)

    def hb_sq(h):
        w = square.fourier(h)
        return m.periodic_orbit(mem, w.dc, w.ac, OMEGA, waveform=w, harmonics=h, floquet="hill")

    co_sq = lambda k: m.collocation_orbit(mem, DC, AC, OMEGA, waveform=square, mesh=k)  # noqa: E731
    errs = {hh: _error(hb_sq(hh), ref, period) for hh in (10, 20)}
    slope = np.log(errs[10] / errs[20]) / np.log(2)
    h, eh = cheapest(hb_sq, (10, 20, 30, 40, 60, 80), ref, period, args.square_target)
    k, ek = cheapest(co_sq, (4, 6, 8, 10, 12, 16, 20, 24, 32), ref, period, args.square_target)
    rows.append(("square wave", args.square_target, f"H={h}", eh, _timed(lambda: hb_sq(h), 1),
                 f"m={k},d=4", ek, _timed(lambda: co_sq(k))))
    k8, ek8 = cheapest(co_sq, (8, 12, 16, 20, 24, 32), ref, period, 1e-8)
    need = 20 * (errs[20] / 1e-8) ** (1 / slope)

    print(f"{'case':12s} {'target':>8s} | {'HB':>6s} {'error':>8s} {'cold s':>7s} "
          f"{'warm s':>7s} | {'colloc':>9s} {'error':>8s} {'cold s':>7s} {'warm s':>7s} | "
          "HB/colloc cold, warm")
    for case, tgt, hl, he, (hc, hw, _), cl, ce, (cc, cw, _) in rows:
        print(f"{case:12s} {tgt:8.0e} | {hl:>6s} {he:8.1e} {hc:7.3f} {hw:7.3f} | {cl:>9s} "
              f"{ce:8.1e} {cc:7.3f} {cw:7.3f} | {hc / cc:6.1f}x {hw / cw:6.1f}x")
    print(f"square wave, HB error ~ H^-{slope:.2f} (H = 10, 20: {errs[10]:.2e}, {errs[20]:.2e});"
          f" 1e-8 needs H ~ {need:.1e} (extrapolated); collocation reaches it with m = {k8} "
          f"(error {ek8:.1e})")


if __name__ == "__main__":
    main()
