"""Frequency-response curve by harmonic balance + continuation vs a brute-force sweep (issue 17).

Gent membrane, chi = 1, phi_dc = 0.2, phi_ac = 0.005, damping 0.02, Omega in
[2.5, 2.9]: a hardening S-curve with two folds.

- Harmonic balance (H = 12) with pseudo-arclength continuation: the whole curve
  (>= 200 points, stable and unstable, both folds located, Floquet multipliers of
  every point).
- Brute force: an up-sweep and a down-sweep over ``--grid`` values of Omega; at
  each, CVODES integrates from the previous steady state, period by period,
  until the stroboscopic map converges (1e-8), and the amplitude is read from
  one more period.  The sweeps find the two stable branches and the jumps.

Both are timed in the same run; the script prints the times, their ratio and
checks that the sweeps land on the stable branches of the curve.
One BLAS thread (the problems are tiny).  Run: ``python benchmarks/bench_periodic.py``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402

import membrane as m  # noqa: E402

MEM = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.02)
DC, AC, LOW, HIGH = 0.2, 0.005, 2.5, 2.9


def harmonic_balance(points: int) -> tuple[m.ResponseBranch, float, float]:
    start, cpu = time.perf_counter(), time.process_time()
    frc = m.frequency_response(MEM, DC, AC, omega=(LOW, HIGH), harmonics=12, points=points)
    return frc, time.perf_counter() - start, time.process_time() - cpu


def _integrator() -> ca.Function:
    # one forcing period in the phase s = Omega tau, dense output for the amplitude
    x, q, s = ca.SX.sym("x", 2), ca.SX.sym("q"), ca.SX.sym("s")
    ode = MEM.ode(x, DC + AC * ca.cos(s)) / q
    grid = list(np.linspace(0, 2 * math.pi, 65)[1:])
    return ca.integrator("sweep", "cvodes", {"x": x, "p": q, "t": s, "ode": ode}, 0.0, grid,
                         {"abstol": 1e-11, "reltol": 1e-9})


def brute_force(grid: np.ndarray, max_periods: int = 3000) -> tuple[np.ndarray, float, float,
                                                                    int]:
    integ = _integrator()
    x = np.array([m.equilibria(MEM, DC)[0].stretch, 0.0])
    amps = np.empty(grid.size)
    periods = 0
    start, cpu = time.perf_counter(), time.process_time()
    for i, om in enumerate(grid):
        for _ in range(max_periods):
            out = np.asarray(integ(x0=x, p=om)["xf"])
            periods += 1
            done = np.max(np.abs(out[:, -1] - x)) < 1e-8
            x = out[:, -1]
            if done:
                break
        amps[i] = 0.5 * (out[0].max() - out[0].min())
    return amps, time.perf_counter() - start, time.process_time() - cpu, periods


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=80,
                        help="HB resolution: largest step = range / points (default 80: ~240 "
                        "points on this curve)")
    parser.add_argument("--grid", type=int, default=40, help="Omega values of each sweep")
    args = parser.parse_args(argv)
    m.frequency_response(MEM, DC, AC, omega=(LOW, LOW + 0.01), harmonics=12, points=10)  # warm
    # first curve: the fold derivatives (and the systems at the raised H) are built on the way;
    # the second reuses them from the continuation cache (membrane.actuator.continuation)
    frc, t_first, c_first = harmonic_balance(args.points)
    frc, t_hb, c_hb = harmonic_balance(args.points)
    grid = np.linspace(LOW, HIGH, args.grid)
    up, t_up, c_up, n_up = brute_force(grid)
    down, t_down, c_down, n_down = brute_force(grid[::-1])
    down = down[::-1]
    t_bf, c_bf = t_up + t_down, c_up + c_down
    print(f"harmonic balance: {frc.n_points} points, {len(frc.folds)} folds at Omega = "
          + ", ".join(f"{f.value:.5f}" for f in frc.folds)
          + f", {int(frc.stable.sum())} stable / {int((~frc.stable).sum())} unstable, H "
          f"{frc.harmonics.min()}..{frc.harmonics.max()}: first curve {t_first:.2f} s wall, "
          f"{c_first:.2f} s CPU; repeated {t_hb:.2f} s wall, {c_hb:.2f} s CPU")
    print(f"brute force: up {n_up} + down {n_down} periods over 2 x {grid.size} Omega: "
          f"{t_bf:.2f} s wall, {c_bf:.2f} s CPU")
    print(f"ratio brute force / harmonic balance, first curve: {t_bf / t_first:.0f}x wall, "
          f"{c_bf / c_first:.0f}x CPU; repeated: {t_bf / t_hb:.0f}x wall, {c_bf / c_hb:.0f}x "
          f"CPU (per curve point: {c_bf / (2 * grid.size) / (c_hb / frc.n_points):.0f}x CPU)")
    # the sweeps land on the stable branches of the curve
    worst = 0.0
    for om, a_up, a_down in zip(grid, up, down, strict=True):
        near = np.abs(frc.omega - om) < 2e-3
        cands = frc.amplitude[near & frc.stable]
        if cands.size:
            worst = max(worst, min(np.min(np.abs(cands - a_up)), np.min(np.abs(cands - a_down))))
    jump_up = grid[np.argmax(np.diff(up) < -0.05)]
    jump_down = grid[::-1][np.argmax(np.diff(down[::-1]) > 0.05)]
    print(f"sweep jumps: up at Omega ~ {jump_up:.4f}, down at ~ {jump_down:.4f} "
          f"(folds {max(f.value for f in frc.folds):.4f}, {min(f.value for f in frc.folds):.4f})")
    print(f"largest distance of a sweep amplitude from the nearest stable HB point: {worst:.1e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
