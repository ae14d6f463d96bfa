"""Periodic steady state of the viscoelastic VHB 4910 membrane: harmonic balance vs CVODES.

VHB 4910 (three Maxwell branches, tau = 0.61, 6.6 and 61 s), 1 mm, radius
6.35 mm, pre-stretch 2, damping 0.05, under 2 kV DC + 0.2 kV AC at 640 Hz.

- Harmonic balance over all five states (H = 16) gives the steady state after
  all creep, with its multipliers (CVODES monodromy of the full state).
- CVODES from the membrane relaxed at the DC equilibrium, ``--periods``
  forcing periods (the stroboscopic map): the distance to the harmonic-balance
  state is printed after the run, and the run time needed to reach 1e-8 is
  extrapolated from the slowest multiplier (the slowest branch creeps over
  tens of seconds, i.e. about 10^5 periods at 640 Hz).
- The whole frequency-response curve (100 to 1000 Hz) of the viscoelastic
  membrane against its long-term elastic model, same H and step: time per point.

All timings are taken side by side in one run (wall and CPU).
Run: ``python benchmarks/bench_periodic_viscous.py [--periods 2000]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import membrane as m  # noqa: E402
from gyromembrane.units import hz, kilovolts  # noqa: E402
from membrane.periodic.floquet import stroboscopic  # noqa: E402

MEM = m.CircularMembrane.from_physical(
    m.VHB4910_VISCOELASTIC, m.VHB4910_G_EQ, m.VHB4910.permittivity, m.VHB4910.density,
    thickness=1e-3, radius=6.35e-3, prestretch=2.0, damping=0.05)


def _timed(fn):
    start, cpu = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - start, time.process_time() - cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=int, default=2000, help="CVODES periods (2000)")
    parser.add_argument("--points", type=int, default=200, help="curve resolution (200)")
    args = parser.parse_args()
    dc, ac, f = kilovolts(2), kilovolts(0.2), hz(640)
    m.periodic_orbit(MEM, dc, ac, hz(600), harmonics=4)  # warm casadi up
    orb, hb_wall, hb_cpu = _timed(lambda: m.periodic_orbit(MEM, dc, ac, f, harmonics=16))
    target = np.concatenate([[orb.stretch[0], orb.rate[0]], orb.inelastic[:, 0]])
    rest = MEM.rest_state(m.equilibria(MEM, dc)[0].stretch)
    strobe, cv_wall, cv_cpu = _timed(
        lambda: stroboscopic(MEM, orb.waveform, orb.omega, rest, args.periods))
    gap0 = float(np.max(np.abs(rest - target)))
    gap = float(np.max(np.abs(strobe[:, -1] - target)))
    slow = float(np.max(np.abs(orb.multipliers)))
    need = args.periods + math.log(1e-8 / gap) / math.log(slow) if gap > 1e-8 else args.periods
    per = cv_cpu / args.periods
    print(f"harmonic balance (H = 16, 5 states): {hb_wall:.3f} s wall, {hb_cpu:.3f} s CPU; "
          f"largest |rho| = {slow:.8f}; energy balance "
          f"{abs(np.subtract(*orb.energy_balance())) / orb.energy_balance()[0]:.1e}")
    print(f"CVODES from rest, {args.periods} periods ({args.periods / 640:.2f} s simulated): "
          f"{cv_wall:.2f} s wall, {cv_cpu:.2f} s CPU; distance to the HB state "
          f"{gap0:.2e} -> {gap:.2e}")
    print(f"  periods to reach 1e-8 (from the slowest multiplier): {need:.3g} "
          f"({need / 640:.0f} s simulated); CPU at {per * 1e3:.2f} ms per period: "
          f"{need * per:.0f} s -> ratio to HB {need * per / hb_cpu:.0f}x (extrapolated)")
    rows = {}
    for name, mem in (("viscoelastic", MEM), ("long-term elastic", MEM.long_term())):
        frc, wall, cpu = _timed(lambda mem=mem: m.frequency_response(
            mem, dc, ac, omega=(hz(100), hz(1000)), harmonics=12, points=args.points))
        rows[name] = cpu / frc.n_points
        print(f"curve 100-1000 Hz, {name}: {frc.n_points} points, {len(frc.folds)} folds, "
              f"{wall:.2f} s wall, {cpu:.2f} s CPU ({1e3 * cpu / frc.n_points:.1f} ms/point)")
    print(f"  CPU per point, viscoelastic / elastic: "
          f"{rows['viscoelastic'] / rows['long-term elastic']:.2f}")


if __name__ == "__main__":
    main()
