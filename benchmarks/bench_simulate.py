"""m.simulate under DC + AC: sampled voltage (old path) vs the waveform inside the ODE.

Gent membrane (Jm = 138.8, chi = 1, damping 0.05) under phi = 0.2 + 0.01 cos(1.5 tau),
``--periods`` forcing periods from rest (400 by default).

- Sampled: ``phi`` given as samples, ``--per-period`` per forcing period (6400 by
  default, fine enough for about 1e-8: the linear interpolation error falls as h^2);
  casadi holds one piecewise-linear control per output interval and re-initialises
  CVODES at every sample.
- Waveform, same output grid: ``m.simulate(mem, m.Waveform(0.2, 0.01), omega=1.5,
  times=grid)``; one CVODES run, no restart, the voltage exact.
- Waveform, 32 output points per period (what a user would ask for).

Printed: wall and CPU time of each, the ratios, the largest state difference to the
sampled path, and the distance of the last period to m.periodic_orbit's orbit.
All timings side by side in one run.  Run: ``python benchmarks/bench_simulate.py
[--periods 400] [--per-period 6400]``.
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
    parser.add_argument("--per-period", type=int, default=6400,
                        help="voltage samples per period of the sampled path (6400)")
    args = parser.parse_args()
    period = 2 * math.pi / OMEGA
    t_final = args.periods * period
    grid = np.linspace(0.0, t_final, args.periods * args.per_period + 1)
    coarse = np.linspace(0.0, t_final, args.periods * 32 + 1)
    m.simulate(MEM, WAVE, period, omega=OMEGA, n_points=11)  # warm casadi up
    old, old_wall, old_cpu = _timed(lambda: m.simulate(MEM, WAVE.values(OMEGA * grid), t_final))
    new, new_wall, new_cpu = _timed(lambda: m.simulate(MEM, WAVE, t_final, omega=OMEGA,
                                                       times=grid))
    few, few_wall, few_cpu = _timed(lambda: m.simulate(MEM, WAVE, t_final, omega=OMEGA,
                                                       times=coarse))
    diff = float(np.max(np.abs(old.states - new.states)))
    step = args.per_period // 32 if args.per_period % 32 == 0 else None
    print(f"{args.periods} periods of phi = 0.2 + 0.01 cos(1.5 tau), Gent Jm=138.8, damping 0.05")
    print(f"{'path':44s} {'outputs':>9s} {'wall s':>8s} {'CPU s':>8s}")
    label = f"sampled, {args.per_period} samples/period (old)"
    print(f"{label:44s} {grid.size:9d} "
          f"{old_wall:8.3f} {old_cpu:8.3f}")
    print(f"{'waveform in the ODE, same grid':44s} {grid.size:9d} {new_wall:8.3f} {new_cpu:8.3f}")
    print(f"{'waveform in the ODE, 32 outputs/period':44s} {coarse.size:9d} {few_wall:8.3f} "
          f"{few_cpu:8.3f}")
    print(f"speed-up, same grid: wall {old_wall / new_wall:.1f}x, CPU {old_cpu / new_cpu:.1f}x")
    print(f"speed-up, 32 outputs/period: wall {old_wall / few_wall:.1f}x, "
          f"CPU {old_cpu / few_cpu:.1f}x")
    print(f"max |sampled - waveform| over all states and outputs: {diff:.2e}")
    if step is not None:
        gap = float(np.max(np.abs(few.states - new.states[:, ::step])))
        print(f"max |waveform, 32/period - waveform, same grid| at common times: {gap:.2e}")
    orbit = m.periodic_orbit(MEM, WAVE.dc, WAVE.ac, OMEGA)
    last = m.simulate(MEM, WAVE, period, omega=OMEGA, x0=few.states[:, -1],
                      times=orbit.time.tolist() + [period])
    print(f"last period vs m.periodic_orbit (H = {orbit.harmonics}): max |stretch| difference "
          f"{np.max(np.abs(last.stretch[:-1] - orbit.stretch)):.2e}")


if __name__ == "__main__":
    main()
