"""Demo section: periodic response to DC + AC voltage (issue 17; Sec. 6.3 future work).

No published values exist (the dissertation leaves the nonlinear dynamics open);
every row is a verification against an independent computation.
"""

from __future__ import annotations

import math
import pathlib
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import membrane as m  # noqa: E402
from membrane.periodic.floquet import monodromy, stroboscopic  # noqa: E402
from membrane.periodic.harmonic import harmonic_system  # noqa: E402

TITLE = "membrane periodic response (DC + AC)"


def run(out: pathlib.Path) -> list[tuple]:
    out = pathlib.Path(out)
    gent = m.Gent(Jm=138.8)
    mem = m.CircularMembrane(gent, chi=1.0, damping=0.02)
    w0 = m.natural_frequency(mem, m.equilibria(mem, 0.2)[0])
    rows: list[tuple] = [("natural frequency omega0 at phi_dc = 0.2", "m.natural_frequency",
                          None, w0)]
    small = m.frequency_response(mem, 0.2, 1e-5, omega=(0.95 * w0, 1.05 * w0), harmonics=4,
                                 points=400)
    peak = small.omega[np.argmax(small.amplitude)]
    rows.append(("small-amplitude peak / sqrt(w0^2 - c^2/2)", "linear theory", 1.0,
                 peak / math.sqrt(w0**2 - 0.02**2 / 2)))
    frc = m.frequency_response(mem, 0.2, 0.005, omega=(2.4, 3.0), harmonics=16, points=200)
    for i, f in enumerate(frc.folds):
        rows.append((f"phi_ac = 0.005: fold {i + 1} Omega", "Moore-Spence", None, f.value))
    orb = m.periodic_orbit(mem, 0.2, 0.005, float(frc.folds[0].value) - 0.01, harmonics=24)
    work, dissipated = orb.energy_balance()
    rows.append(("energy balance |W - D| / D", "Eq. 5.7 x lam'", 0.0,
                 abs(work - dissipated) / dissipated))
    x0 = np.array([orb.stretch[0], orb.rate[0]])
    strobe = stroboscopic(mem, orb.waveform, orb.omega, x0, 100)
    rows.append(("stable orbit vs 100-period CVODES run", "CVODES", 0.0,
                 float(np.max(np.abs(strobe - x0[:, None])))))
    flip = m.frequency_response(m.CircularMembrane(gent, chi=1.0, damping=0.05), 0.2, 0.1,
                                omega=(4.6, 5.8), harmonics=8, points=60)
    for p in flip.period_doublings:
        rows.append(("phi_ac = 0.1, c = 0.05: period doubling Omega", "multiplier -1", None,
                     p.value))
    adaptive = m.frequency_response(mem, 0.2, 0.005, omega=(2.5, 2.9), harmonics=8, points=40)
    rows.append((f"H adapted from 8 (up to {adaptive.harmonics.max()}): largest error "
                 "estimate", "tol 1e-6", None, float(adaptive.error.max())))
    mem5 = m.CircularMembrane(gent, chi=1.0, damping=0.05)
    small_pd = m.frequency_response(mem5, 0.2, 0.05, omega=(4.6, 5.8), harmonics=8, points=60)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", m.PeriodicAccuracyWarning)
        sub = small_pd.period_doubled(points=20)
    i = sub.n_points // 3
    orb2 = sub.orbit(i)
    _, defect = monodromy(harmonic_system(mem5, (1.0,), (), orb2.harmonics, 2), (1.0,), (),
                          orb2.samples, np.array([sub.omega[i], 0.2, 0.05]))
    rows.append(("phi_ac = 0.05: switched period-2T orbit, CVODES defect over 2T", "CVODES",
                 0.0, float(defect)))
    ax = frc.plot()
    ax.set_title(r"Gent, $\chi$ = 1, $\phi_{dc}$ = 0.2, $\phi_{ac}$ = 0.005, c = 0.02")
    ax.figure.savefig(out / "periodic_frequency_response.png", dpi=120, bbox_inches="tight")
    plt.close(ax.figure)
    return rows
