"""Demo section: periodic response of the viscoelastic VHB 4910 membrane (issue 17, part B).

VHB 4910 with its three Maxwell branches (``m.VHB4910_VISCOELASTIC``), 1 mm
thick, radius 6.35 mm, pre-stretch 2, viscous damping c = 0.05, under
2 kV DC + 0.2 kV AC, against the elastic long-term model (the equilibrium
network alone) at the same damping, and the instantaneous model (branches
frozen at the DC equilibrium).  No published values exist; every row is a
verification against an independent computation or a computed result.
Figure: ``periodic_viscous_frc.png``.
"""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import membrane as m  # noqa: E402
from gyromembrane.units import hz, kilovolts  # noqa: E402
from membrane.periodic.floquet import stroboscopic  # noqa: E402
from membrane.periodic.plot import branch_plot  # noqa: E402

TITLE = "viscoelastic membrane periodic response (VHB 4910, DC + AC)"


def vhb(damping: float = 0.05) -> m.CircularMembrane:
    """The VHB 4910 membrane of Sec. 5.7.1 with its Maxwell branches."""
    return m.CircularMembrane.from_physical(
        m.VHB4910_VISCOELASTIC, m.VHB4910_G_EQ, m.VHB4910.permittivity, m.VHB4910.density,
        thickness=1e-3, radius=6.35e-3, prestretch=2.0, damping=damping)


def curves(dc_kv: float = 2.0, ac_kv: float = 0.2, band_hz: tuple[float, float] = (100, 1000),
           harmonics: int = 12, points: int = 200) -> dict[str, m.ResponseBranch]:
    """Frequency-response curves of the viscoelastic, long-term and instantaneous models."""
    mem = vhb()
    eq = m.equilibria(mem, kilovolts(dc_kv))[0]
    models = {"viscoelastic (3 Maxwell branches)": mem,
              "elastic, instantaneous (branches frozen at DC)": mem.instantaneous(eq.stretch),
              "elastic, long-term (same damping)": mem.long_term()}
    return {name: m.frequency_response(mm, kilovolts(dc_kv), kilovolts(ac_kv),
                                       omega=(hz(band_hz[0]), hz(band_hz[1])),
                                       harmonics=harmonics, points=points)
            for name, mm in models.items()}


def figure(frcs: dict[str, m.ResponseBranch], zoom: dict[str, m.ResponseBranch],
           path: pathlib.Path) -> None:
    """Whole band (left) and the viscoelastic resonance, finer (right); Hz on both."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    names = list(frcs)
    branch_plot([frcs[n] for n in names], ax=a1, units="si", labels=names)
    branch_plot(list(zoom.values()), ax=a2, units="si", labels=list(zoom))
    a1.set_title("(a) 2 kV DC + 0.2 kV AC, c = 0.05")
    a2.set_title("(b) zoom: the viscoelastic resonance")
    a1.set_ylim(top=1.05)  # room for the legend above the long-term peak (0.71)
    a1.legend(fontsize=7, loc="upper right")
    a2.set_ylim(0.0, 0.5)  # room for the legend above the curves
    a2.legend(fontsize=7, loc="upper left")
    fig.suptitle("VHB 4910, 1 mm thick, radius 6.35 mm, pre-stretch 2", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def run(out: pathlib.Path) -> list[tuple]:
    out = pathlib.Path(out)
    mem = vhb()
    scale = 1 / (2 * np.pi * mem.scales.time)  # Hz per unit Omega
    eq = m.equilibria(mem, kilovolts(2))[0]
    rows: list[tuple] = [
        ("natural frequency at 2 kV, viscoelastic (instantaneous) (Hz)", "m.natural_frequency",
         None, m.natural_frequency(mem, eq, unit="Hz")),
        ("natural frequency at 2 kV, long-term elastic (Hz)", "m.natural_frequency", None,
         m.natural_frequency(mem.long_term(), eq, unit="Hz")),
    ]
    frcs = curves()
    for name, frc in frcs.items():
        short = name.split(" ")[0] if name.startswith("visco") else name.split(", ")[1]
        for i, f in enumerate(frc.folds):
            rows.append((f"{short}: fold {i + 1} (Hz)", "Moore-Spence", None, f.value * scale))
        rows.append((f"{short}: peak amplitude (-)", "harmonic balance", None,
                     float(frc.amplitude.max())))
    visco = frcs[next(iter(frcs))]
    peak = visco.orbit(int(np.argmax(visco.amplitude)))
    rows.append(("peak: mean inelastic stretch - DC stretch (creep of the mean)",
                 "harmonic balance", None, float(np.mean(peak.inelastic) - eq.stretch)))
    orb = m.periodic_orbit(mem, kilovolts(2), kilovolts(0.2), hz(640), harmonics=16)
    work, dissipated = orb.energy_balance()
    rows.append(("640 Hz: energy balance |W - D| / W (damping + dashpots)", "Eq. 5.7 x lam'",
                 0.0, abs(work - dissipated) / work))
    t, lam, rate = orb.dense(8 * orb.stretch.size)
    viscous = float(np.mean(mem.damping * rate**2) * orb.period)
    rows.append(("640 Hz: share dissipated by the dashpots", "energy balance", None,
                 (dissipated - viscous) / dissipated))
    x0 = np.concatenate([[orb.stretch[0], orb.rate[0]], orb.inelastic[:, 0]])
    strobe = stroboscopic(mem, orb.waveform, orb.omega, x0, 100)
    rows.append(("640 Hz: orbit vs 100-period CVODES run (all 5 states)", "CVODES", 0.0,
                 float(np.max(np.abs(strobe - x0[:, None])))))
    hill = m.periodic_orbit(mem, kilovolts(2), kilovolts(0.2), hz(640), harmonics=16,
                            floquet="hill").multipliers
    rows.append(("640 Hz: |rho| CVODES monodromy vs Hill (max diff)", "Floquet", 0.0,
                 float(np.max(np.abs(np.sort(np.abs(hill)) - np.sort(np.abs(orb.multipliers)))))))
    zoom = curves(band_hz=(630, 685), points=120)
    zoom.pop(list(zoom)[-1])  # the long-term model has no resonance there
    figure(frcs, zoom, out / "periodic_viscous_frc.png")
    return rows


if __name__ == "__main__":
    import sys

    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
    from demo import print_table

    target = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out")
    target.mkdir(parents=True, exist_ok=True)
    print_table(TITLE, run(target))
