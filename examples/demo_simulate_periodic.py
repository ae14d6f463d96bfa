"""Demo section: m.simulate with the periodic voltage inside the ODE (issue 17, part D).

No published values exist; every row checks the long CVODES run of ``m.simulate``
(``m.Waveform`` at ``omega``, one run, no voltage samples) against an independent
computation: the harmonic-balance orbit of ``m.periodic_orbit`` and the sampled path.
"""

from __future__ import annotations

import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import membrane as m  # noqa: E402

TITLE = "membrane simulate under DC + AC (waveform inside the ODE)"


def run(out: pathlib.Path) -> list[tuple]:
    out = pathlib.Path(out)
    mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    omega, periods = 1.5, 400
    orbit = m.periodic_orbit(mem, 0.2, 0.01, omega)
    period = orbit.period
    grid = np.concatenate([np.linspace(0.0, (periods - 1) * period, 32 * (periods - 1) + 1),
                           (periods - 1) * period + orbit.time[1:], [periods * period]])
    res = m.simulate(mem, orbit.waveform, periods * period, omega=omega, times=grid)
    last = slice(32 * (periods - 1), 32 * (periods - 1) + orbit.time.size)
    rows: list[tuple] = [
        ("Gent c = 0.05, 0.2 + 0.01 cos 1.5 tau: 400 periods from rest vs periodic orbit",
         "m.periodic_orbit (H = 20)", 0.0,
         float(np.max(np.abs(res.stretch[last] - orbit.stretch)))),
    ]
    # the sampled path's linear interpolation error falls as h^2 towards the waveform run
    t_final, tight = 10 * period, {"rtol": 1e-12, "atol": 1e-14}
    gaps = []
    for per_period in (200, 400):
        t = np.linspace(0.0, t_final, 10 * per_period + 1)
        sampled = m.simulate(mem, orbit.waveform.values(omega * t), t_final, **tight)
        exact = m.simulate(mem, orbit.waveform, t_final, omega=omega, times=t, **tight)
        gaps.append(float(np.max(np.abs(sampled.states - exact.states))))
    rows.append(("10 periods: sampled voltage (400 per period) vs waveform in the ODE",
                 "m.simulate, rtol 1e-12", None, gaps[1]))
    rows.append(("  its ratio at 200 / 400 samples per period", "h^2 (linear interpolation)",
                 4.0, gaps[0] / gaps[1]))
    visco = m.CircularMembrane(
        m.ViscoelasticMaterial(equilibrium=m.Gent(), branches=[(m.NeoHookean(), 1.0, 5.0)]),
        chi=1.0, damping=0.05)
    vorb = m.periodic_orbit(visco, 0.2, 0.01, omega)
    vgrid = np.concatenate([np.arange(149) * period, 149 * period + vorb.time,
                            [150 * period]])
    vres = m.simulate(visco, vorb.waveform, 150 * period, omega=omega, times=vgrid)
    rows.append(("viscoelastic (1 Maxwell branch): 150 periods from rest vs periodic orbit",
                 "m.periodic_orbit", 0.0,
                 float(np.max(np.abs(vres.stretch[149:149 + vorb.time.size] - vorb.stretch)))))

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.6), width_ratios=[2, 1])
    head = res.t <= 60 * period
    ax1.plot(res.t[head] / period, res.stretch[head], "-", lw=0.8, color="C0",
             label="m.simulate from rest")
    ax1.axhline(orbit.max_stretch, ls="--", color="C1", lw=1, label="orbit max / min")
    ax1.axhline(orbit.min_stretch, ls="--", color="C1", lw=1)
    ax1.set_xlabel(r"time $\tau$ / forcing period (-)")
    ax1.set_ylabel(r"stretch $\lambda$ (-)")
    ax1.set_title("transient, first 60 of 400 periods")
    ax1.legend(loc="lower right", fontsize=8)
    phase = (res.t[last] - res.t[last][0]) / period
    ax2.plot(phase, res.stretch[last], "-", color="C0", label="m.simulate, period 400")
    ax2.plot(orbit.time / period, orbit.stretch, "o", ms=4, mfc="none", color="C1",
             label="periodic orbit nodes")
    ax2.set_xlabel(r"phase $\tau / T$ (-)")
    ax2.set_ylabel(r"stretch $\lambda$ (-)")
    ax2.set_title(f"last period: max diff {rows[0][3]:.1e}")
    ax2.legend(loc="upper center", fontsize=8)
    fig.suptitle(r"Gent $J_m$ = 138.8, $\chi$ = 1, c = 0.05, $\phi$ = 0.2 + 0.01 cos(1.5 $\tau$)",
                 fontsize=10)
    fig.savefig(out / "simulate_periodic.png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    assert math.isfinite(rows[0][3])
    return rows
