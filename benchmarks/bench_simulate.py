"""m.simulate under DC + AC: sampled voltage (old path) vs the waveform inside the ODE.

Gent membrane (Jm = 138.8, chi = 1, damping 0.05) under phi = 0.2 + 0.01 cos(1.5 tau),
``--periods`` forcing periods from rest (400 by default).

- Sampled: ``phi`` given as samples, ``--per-period`` per forcing period (3200 by
  default, fine enough for about 1e-8: the linear interpolation error falls as h^2);
  casadi holds one piecewise-linear control per output interval and re-initialises
  CVODES at every sample.
- Waveform, same output grid: ``m.simulate(mem, m.Waveform(0.2, 0.01), omega=1.5,
  times=grid)``; one CVODES run, no restart, the voltage exact.
- Waveform, 32 output points per period (what a user would ask for).

Printed: wall and CPU time of each, the ratios, the largest state difference to the
sampled path, the distance of each to a waveform run at rtol 1e-13 (the CVODES global
error: past about 3200 samples per period the old path's difference is that, not the
sampling), and the distance of the last period to m.periodic_orbit's orbit.
All timings side by side in one run.  Run: ``python benchmarks/bench_simulate.py
[--periods 400] [--per-period 3200]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import membrane as m  # noqa: E402

MEM = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
WAVE, OMEGA = m.Waveform(0.2, 0.01), 1.5


def _timed(fn):
    start, cpu = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - start, time.process_time() - cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=int, default=400, help="forcing periods (400)")
    parser.add_argument("--per-period", type=int, default=3200,
                        help="voltage samples per period of the sampled path (3200, a multiple "
                             "of 32)")
    args = parser.parse_args()
    if args.per_period % 32:
        parser.error("--per-period must be a multiple of 32")
    step = args.per_period // 32
    period = 2 * math.pi / OMEGA
    t_final = args.periods * period
    grid = np.linspace(0.0, t_final, args.periods * args.per_period + 1)
    coarse = grid[::step]  # 32 outputs per period
    m.simulate(MEM, WAVE, period, omega=OMEGA, n_points=11)  # warm casadi up
    ref = m.simulate(MEM, WAVE, t_final, omega=OMEGA, times=coarse, rtol=1e-13, atol=1e-15)
    runs = [(f"sampled, {args.per_period}/period (old), rtol 1e-10", grid,
             lambda: m.simulate(MEM, WAVE.values(OMEGA * grid), t_final))]
    runs.append(("waveform in the ODE, same grid, rtol 1e-10", grid,
                 lambda: m.simulate(MEM, WAVE, t_final, omega=OMEGA, times=grid)))
    for rtol in (1e-10, 1e-11, 1e-12):
        runs.append((f"waveform in the ODE, 32/period, rtol {rtol:.0e}", coarse,
                     lambda rtol=rtol: m.simulate(MEM, WAVE, t_final, omega=OMEGA,
                                                  times=coarse, rtol=rtol, atol=rtol / 100)))
    print(f"{args.periods} periods of phi = 0.2 + 0.01 cos(1.5 tau), Gent Jm=138.8, damping 0.05; "
          "error = max state difference to a waveform run at rtol 1e-13 (32 points/period)")
    print(f"{'path':50s} {'outputs':>9s} {'wall s':>8s} {'CPU s':>8s} {'error':>9s}")
    timings, results = [], []
    for label, times, fn in runs:
        res, wall, cpu = _timed(fn)
        states = res.states[:, ::step] if times is grid else res.states
        err = float(np.max(np.abs(states - ref.states)))
        timings.append((wall, cpu))
        results.append(res)
        print(f"{label:50s} {times.size:9d} {wall:8.3f} {cpu:8.3f} {err:9.2e}")
    w0, c0 = timings[0]
    for (label, _, _), (wall, cpu) in zip(runs[1:], timings[1:], strict=True):
        print(f"speed-up over the sampled path, {label}: wall {w0 / wall:.1f}x, CPU "
              f"{c0 / cpu:.1f}x")
    print(f"max |sampled - waveform| on the same grid, rtol 1e-10: "
          f"{np.max(np.abs(results[0].states - results[1].states)):.2e}")
    orbit = m.periodic_orbit(MEM, WAVE.dc, WAVE.ac, OMEGA)
    last = m.simulate(MEM, WAVE, period, omega=OMEGA, x0=results[2].states[:, -1],
                      times=orbit.time.tolist() + [period])
    print(f"last period vs m.periodic_orbit (H = {orbit.harmonics}): max |stretch| difference "
          f"{np.max(np.abs(last.stretch[:-1] - orbit.stretch)):.2e}")


if __name__ == "__main__":
    main()
