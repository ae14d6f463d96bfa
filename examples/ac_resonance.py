"""AC resonance of the dielectric membrane (Sec. 6.3 future work): issue 17.

Gent membrane (Jm = 138.8), chi = 1, phi_dc = 0.2, viscous damping.  Because the
Maxwell stress goes with phi^2, phi_dc + phi_ac cos(Omega tau) forces at Omega
and 2 Omega: superharmonic (Omega ~ omega0/2), primary (Omega ~ omega0) and
parametric (Omega ~ 2 omega0, period doubling) resonances appear.

Figures (``--out DIR``):

- ``ac_primary_resonance.png``: frequency-response curves at three AC levels with
  the backbone curve; stable solid, unstable dashed, folds (jumps) circled;
- ``ac_wide_sweep.png``: Omega from 0.5 to 6 at a larger AC level, with the
  period-doubled branch switched onto at the parametric resonance;
- ``ac_materials.png``: the impact of the hyperelastic model: neo-Hookean, Gent
  and Yeoh/Ogden fitted to Gent data (as README "Fitting"): response curves and
  backbones;
- ``ac_instability_map.png``: the critical AC voltage versus Omega beyond which
  the membrane loses its T-periodic state (jump/snap-through or period doubling),
  with CVODES checks.

Run: ``python examples/ac_resonance.py [--out out]``.
"""

from __future__ import annotations

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import membrane as m  # noqa: E402
from membrane.periodic.plot import backbone_plot, branch_plot  # noqa: E402

GENT = m.Gent(Jm=138.8)
PHI_DC = 0.2


def primary(out: pathlib.Path) -> dict:
    mem = m.CircularMembrane(GENT, chi=1.0, damping=0.02)
    w0 = m.natural_frequency(mem, m.equilibria(mem, PHI_DC)[0])
    levels = (0.002, 0.005, 0.01)
    curves = [m.frequency_response(mem, PHI_DC, ac, omega=(2.2, 3.0), harmonics=16,
                                   points=200) for ac in levels]
    bb = m.backbone(mem, PHI_DC, amplitudes=np.linspace(0.005, 0.6, 40))
    fig, (ax, full) = plt.subplots(1, 2, figsize=(12.0, 4.8))
    labels = [rf"$\phi_{{ac}}$ = {a}" for a in levels]
    branch_plot(curves, ax=ax, labels=labels)
    ax.plot(bb.frequency, bb.amplitude, "k:", lw=1.2, label="backbone (free vibration)")
    ax.axvline(w0, color="0.6", lw=0.8, ls=(0, (1, 3)), label=r"linear $\omega_0$")
    ax.set_ylim(0, 0.7)
    ax.set_title(rf"primary resonance, Gent, $\chi$ = 1, $\phi_{{dc}}$ = {PHI_DC}, c = 0.02")
    ax.legend(fontsize=7, ncol=2)
    # the whole phi_ac = 0.01 curve: H adapts (16 .. 48) past its fold onto the cross-well
    # (snap-through) orbits; the H used is drawn on a second axis
    big = curves[-1]
    branch_plot(curves, ax=full, labels=labels)  # all three: the same styles as on the left
    twin = full.twinx()
    twin.plot(big.omega, big.harmonics, color="0.45", lw=0.9, ls=(0, (4, 2, 1, 2)),
              label=rf"harmonics H used, {labels[-1]} (right axis)")
    twin.set_ylabel("harmonics H (-)")
    twin.set_ylim(0, 1.1 * big.harmonics.max())
    full.set_title(rf"$\phi_{{ac}}$ = 0.01 past its fold: H adapts "
                   rf"{big.harmonics.min()}..{big.harmonics.max()} (ends at the cap)")
    lines = full.get_legend_handles_labels()
    extra = twin.get_legend_handles_labels()
    full.legend(lines[0] + extra[0], lines[1] + extra[1], fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(out / "ac_primary_resonance.png", dpi=130, bbox_inches="tight")
    plt.close(fig)
    return {"w0": w0, "curves": curves}


def wide(out: pathlib.Path) -> dict:
    mem = m.CircularMembrane(GENT, chi=1.0, damping=0.05)
    up = m.frequency_response(mem, PHI_DC, 0.1, omega=(0.5, 3.5), harmonics=24, points=300)
    start = m.periodic_orbit(mem, PHI_DC, 0.1, 6.0, harmonics=16)
    down = m.continue_orbit(start, "omega", (3.5, 6.0), direction=-1, points=300)
    try:
        sub = down.period_doubled(points=100) if down.period_doublings else None
    except ValueError as err:  # branch switching did not converge: say so, draw the rest
        print(err)
        sub = None
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    branch_plot([up, down] + ([sub] if sub else []), ax=ax,
                labels=["from 0.5 up", "from 6 down"] + (["period 2T (switched)"] if sub
                                                         else []))
    ax.set_yscale("log")
    ax.set_title(r"$\phi_{ac}$ = 0.1, c = 0.05: superharmonic, primary, parametric resonance")
    fig.savefig(out / "ac_wide_sweep.png", dpi=130, bbox_inches="tight")
    plt.close(fig)
    return {"branch": down, "up": up, "sub": sub}


def fitted_materials() -> list[tuple[str, m.Material]]:
    lam = np.linspace(1.3, 7.0, 40)  # README "Fitting": the Gent chi = 1 curve
    phi = np.sqrt(m.CircularMembrane(GENT, chi=1.0).phi_squared(lam))
    yeoh = m.fit(m.Yeoh(n_terms=12), phi=phi, stretch=lam, chi=1.0).material
    ogden = m.fit(m.Ogden(n_terms=3), phi=phi, stretch=lam, chi=1.0).material
    return [("neo-Hookean", m.NeoHookean()), ("Gent", GENT), ("Yeoh (12, fitted)", yeoh),
            ("Ogden (3, fitted)", ogden)]


def materials(out: pathlib.Path) -> dict:
    mats = fitted_materials()
    curves, bbs = [], []
    for _, mat in mats:
        mem = m.CircularMembrane(mat, chi=1.0, damping=0.02)
        curves.append(m.frequency_response(mem, PHI_DC, 0.01, omega=(2.0, 3.2), harmonics=16,
                                           points=200))
        bbs.append(m.backbone(mem, PHI_DC, amplitudes=np.linspace(0.005, 0.8, 30)))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12.0, 4.6))
    names = [n for n, _ in mats]
    branch_plot(curves, ax=a1, labels=names)
    a1.set_ylim(0, 1.0)
    a1.set_title(rf"response, $\phi_{{dc}}$ = {PHI_DC}, $\phi_{{ac}}$ = 0.01, c = 0.02")
    backbone_plot(bbs, ax=a2, labels=names)
    a2.set_title("backbone curves (undamped free vibration)")
    fig.savefig(out / "ac_materials.png", dpi=130, bbox_inches="tight")
    plt.close(fig)
    return {"names": names, "curves": curves, "backbones": bbs}


def instability(out: pathlib.Path, n: int) -> m.StabilityBoundary:
    mem = m.CircularMembrane(GENT, chi=1.0, damping=0.05)
    # uniform, refined in the narrow period-doubling tongue near 2 omega0
    omega = np.unique(np.concatenate([np.linspace(0.5, 6.0, n), np.linspace(4.9, 5.4, 6)]))
    verify = [int(np.argmin(np.abs(omega - w))) for w in (1.0, 2.65, 5.2)]
    b = m.ac_stability_boundary(mem, PHI_DC, omega, phi_ac_max=0.25, verify=verify,
                                periods=400)
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    b.plot(ax=ax)
    ax.set_title(rf"AC instability, Gent, $\chi$ = 1, $\phi_{{dc}}$ = {PHI_DC}, c = 0.05")
    fig.savefig(out / "ac_instability_map.png", dpi=130, bbox_inches="tight")
    plt.close(fig)
    return b


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="folder for the figures")
    parser.add_argument("--map-points", type=int, default=25, help="Omega values of the map")
    args = parser.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    p = primary(out)
    for ac, c in zip((0.002, 0.005, 0.01), p["curves"], strict=True):
        print(f"phi_ac={ac}: {c.n_points} orbits, folds at Omega =",
              ", ".join(f"{f.value:.5f}" for f in c.folds) or "-")
    w = wide(out)
    print("wide sweep: period doublings at Omega =",
          ", ".join(f"{q.value:.5f}" for q in w["branch"].period_doublings) or "-")
    mt = materials(out)
    for name, c, bb in zip(mt["names"], mt["curves"], mt["backbones"], strict=True):
        print(f"{name:>18}: peak amplitude {c.amplitude.max():.4f} at Omega "
              f"{c.omega[np.argmax(c.amplitude)]:.4f}; omega0 {bb.frequency[0]:.4f}")
    b = instability(out, args.map_points)
    print("instability map: minimum critical phi_ac", f"{np.nanmin(b.phi_ac):.5f}", "at Omega",
          f"{b.omega[np.nanargmin(b.phi_ac)]:.4f}")
    for c in b.checks:
        print(f"  CVODES at Omega={c.omega:.4f}, phi_ac={c.phi_ac:.5f}: "
              f"{'leaves' if c.left else 'stays on'} the orbit")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
