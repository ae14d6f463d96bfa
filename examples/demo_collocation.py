"""Demo section: periodic orbits by Gauss collocation in time, against harmonic balance (#17).

Gent membrane (Jm = 138.8), chi = 1, phi = 0.2 + 0.05 shape(1.5 tau).  Smooth ``cos``
forcing (damping 0.05): collocation and harmonic balance agree to round-off level, the
mesh-point error falls at order 2d.  Square wave ``sign(cos)`` (damping 0.2): collocation
with mesh points at the switches matches a long CVODES run; a uniform mesh that misses
the switches and harmonic balance on the truncated Fourier series converge at first order.
No published values exist; every row is a cross-check or a computed result.
Figure: ``collocation_convergence.png``.
"""

from __future__ import annotations

import math
import pathlib
import warnings

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import casadi as ca  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import membrane as m  # noqa: E402

TITLE = "periodic orbits: Gauss collocation vs harmonic balance"
DC, AC, OMEGA = 0.2, 0.05, 1.5


def square_reference(mem: m.CircularMembrane, periods: int = 70) -> np.ndarray:
    """State at tau = 0 after a long CVODES run from rest, restarted at every switch."""
    x, p = ca.SX.sym("x", 2), ca.SX.sym("p", 2)
    integ = ca.integrator("square_run", "cvodes", {"x": x, "p": p, "ode": p[1] * mem.ode(x, p[0])},
                          0.0, 1.0, {"abstol": 1e-14, "reltol": 1e-12})
    state = mem.rest_state(m.equilibria(mem, DC)[0].stretch)
    for _ in range(periods):
        for length, level in [(0.5 * math.pi, 1.0), (math.pi, -1.0), (0.5 * math.pi, 1.0)]:
            state = np.asarray(integ(x0=state, p=[DC + AC * level, length / OMEGA])["xf"]).ravel()
    return state


def _balance(orbit: m.CollocationOrbit) -> float:
    work, dissipated = orbit.energy_balance()
    return abs(work - dissipated) / dissipated


def run(out: pathlib.Path) -> list[tuple]:
    out = pathlib.Path(out)
    warnings.simplefilter("ignore", m.PeriodicAccuracyWarning)
    rows: list[tuple] = []
    mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.05)
    hb = m.periodic_orbit(mem, DC, AC, OMEGA, harmonics=30)
    co = m.collocation_orbit(mem, DC, AC, OMEGA, mesh=40, degree=6)
    rows += [
        ("smooth: |amplitude collocation - HB|", "m=40, d=6 vs H=30", None,
         abs(co.amplitude - hb.amplitude)),
        ("smooth: max |stretch collocation - HB| at the HB nodes", "61 nodes", None,
         float(np.max(np.abs(co.states_at(hb.time)[:, 0] - hb.stretch)))),
        ("smooth: max |multipliers (collocation Jacobian) - CVODES monodromy|", "", None,
         float(np.max(np.abs(co.multipliers - hb.multipliers)))),
    ]
    ref = m.collocation_orbit(mem, DC, AC, OMEGA, mesh=64, degree=8)
    smooth = {}
    smooth_mesh = {2: (8, 16, 32), 4: (4, 8, 16)}  # d = 4 at m = 32 is at round-off
    for d, ks in smooth_mesh.items():
        err = []
        for k in ks:
            orb = m.collocation_orbit(mem, DC, AC, OMEGA, mesh=k, degree=d)
            err.append(float(np.max(np.abs(ref.states_at(orb.mesh_time)[:, 0]
                                           - orb.mesh_states[:, 0]))))
        smooth[d] = err
        rows.append((f"smooth: observed order at the mesh points, d = {d} (expected {2 * d})",
                     f"m = {ks[1]} -> {ks[2]}", None, math.log2(err[1] / err[2])))

    mem = m.CircularMembrane(m.Gent(Jm=138.8), chi=1.0, damping=0.2)
    square = m.PiecewiseWaveform.square(DC, AC)
    x_ref = square_reference(mem)
    meshes = (4, 8, 16, 32)
    aligned = [float(abs(m.collocation_orbit(mem, DC, AC, OMEGA, waveform=square, mesh=k)
                   .states_at(0.0)[0, 0] - x_ref[0])) for k in meshes]
    uniform = [float(abs(m.collocation_orbit(mem, DC, AC, OMEGA, waveform=square, mesh=k + 1,
                                             align=False).states_at(0.0)[0, 0] - x_ref[0]))
               for k in meshes]
    harmonics = (5, 10, 20, 30)
    hbe = []
    for h in harmonics:
        w = square.fourier(h)
        orb = m.periodic_orbit(mem, w.dc, w.ac, OMEGA, waveform=w, harmonics=h, floquet="hill")
        hbe.append(float(abs(orb.stretch[0] - x_ref[0])))
    rows += [
        ("square: |stretch(0) collocation - long CVODES run|, m = 20 at the switches", "", None,
         float(abs(m.collocation_orbit(mem, DC, AC, OMEGA, waveform=square, mesh=20)
                   .states_at(0.0)[0, 0] - x_ref[0]))),
        ("square: same, uniform mesh of 33 missing the switches", "", None, uniform[-1]),
        ("square: energy balance |input work - dissipated| / dissipated, m = 20", "", None,
         _balance(m.collocation_orbit(mem, DC, AC, OMEGA, waveform=square, mesh=20))),
        ("square: HB error at H = 30 (truncated Fourier series)", "", None, hbe[-1]),
        ("square: HB observed order in H", "H = 10 -> 20", None, math.log2(hbe[1] / hbe[2])),
    ]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    h = np.array(meshes)
    a1.axhline(1e-8, color="gray", lw=0.8, ls=(0, (1, 3)), label="1e-8")
    a1.loglog(smooth_mesh[2], smooth[2], "o-", label="smooth cos, d = 2")
    a1.loglog(smooth_mesh[4], smooth[4], "s--", label="smooth cos, d = 4")
    a1.loglog(h, aligned, "^-", label="square wave, mesh at the switches, d = 4")
    a1.loglog(h + 1, uniform, "v:", label="square wave, uniform mesh (misses them), d = 4")
    a1.set_xlabel("mesh intervals m (-)")
    a1.set_ylabel(r"stretch error at mesh points (-)")
    a1.set_title("(a) collocation")
    a1.set_ylim(1e-16, 1e-1)  # room for the legend below the data
    a1.legend(fontsize=7, loc="lower left")
    a2.loglog(harmonics, hbe, "d-.", color="tab:red", label="square wave, harmonic balance")
    a2.loglog(harmonics, hbe[0] * harmonics[0] / np.array(harmonics), ":", color="gray",
              label=r"slope $H^{-1}$")
    a2.set_xlabel("harmonics H (-)")
    a2.set_ylabel(r"stretch error at $\tau$ = 0 (-)")
    a2.set_title("(b) harmonic balance, square wave")
    a2.legend(fontsize=7)
    for ax, ticks in ((a1, (4, 8, 16, 32)), (a2, harmonics)):
        ax.set_xticks(ticks, [str(t) for t in ticks])
        ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    fig.suptitle(r"Gent membrane, $\phi = 0.2 + 0.05\,$shape$(1.5\,\tau)$: stretch error "
                 "against a converged reference", fontsize=11)
    fig.tight_layout()
    fig.savefig(out / "collocation_convergence.png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    return rows
