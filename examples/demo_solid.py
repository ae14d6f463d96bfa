"""Demo section: Chapter 4 with the open 3-D model in the rotating frame (issue 15).

Rows: Tables 4.1 and 4.2 (ANSYS, 3-D solid, Galerkin beam), the rotating-frame
critical speeds against Table 4.3, and the flutter/veering answer for the
asymmetric system.  Figures: mode shapes (Figs. 4.2-4.3 style), the 3-D
Campbell diagram in both frames and the 3-D/beam comparison (Fig. 4.6 style).
The mesh is 3 mm serendipity hexahedra with the rigid tip (the 1 mm mesh takes minutes per
system on this shared machine; the slow tests check it against Tables 4.1/4.2).
"""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from gyrorotor.analysis.sweep import sweep  # noqa: E402
from gyrorotor.model.geometry import Material  # noqa: E402
from gyrorotor.model.params import table_2_1_geometry  # noqa: E402
from gyrorotor.solid.campbell import comparison_plot  # noqa: E402
from gyrorotor.solid.model import SolidModel  # noqa: E402

TITLE = "gyrorotor.solid: Chapter 4 in the rotating frame (3-D, 3 mm hex20)"
AL = Material(68.9e9, 26e9, 2710.0)
SYSTEMS = {name: table_2_1_geometry(name) for name in ("symmetric", "asymmetric")}
ANSYS = {  # Tables 4.1 and 4.2, Hz
    "symmetric": [809.3, 809.4, 4758.3, 5708.5, 5708.7, 10795.0, 14886.6, 14886.6],
    "asymmetric": [807.3, 980.0, 4910.5, 5647.0, 6670.5, 10795.0, 14604.9, 16848.9],
}
TABLE_4_3 = {"symmetric": [1.8485, 1.8761, 12.2239, 14.2114, 30.2182, 40.4178],
             "asymmetric": [1.8530, 2.2616, 12.5429, 15.9423, 31.2908, 42.9525]}


def run(out: pathlib.Path, element_size: float = 3e-3) -> list[tuple]:
    rows = []
    for name, (section, body) in SYSTEMS.items():
        model = SolidModel.from_geometry(section, 0.08, AL, body, element_size=element_size,
                                         element="hex20")
        modes = model.stationary_modes(8)
        beam = sweep(model.params, np.array([0.0, 0.01]), n=25, branches=6)
        beam_f = beam.frequencies[0] * model.frequency_scale / (2 * np.pi)
        b = iter(beam_f)
        for k, (pub, f3, kind) in enumerate(zip(ANSYS[name], modes.frequencies_hz, modes.kinds,
                                                strict=True)):
            table = "Table 4.1" if name == "symmetric" else "Table 4.2"
            rows.append((f"{name} mode {k + 1} ({kind}) Hz", table, pub, round(float(f3), 1)))
            if kind.startswith("bending"):
                rows.append(("  beam (Galerkin, same geometry) Hz", "Sec. 2.3", None,
                             round(float(next(b)), 1)))
        crit = model.critical_speeds(6)
        for k, c in enumerate(crit):
            rows.append((f"{name} rotating-frame critical speed {k + 1}", "Table 4.3 (FE pair)",
                         TABLE_4_3[name][k], round(float(c), 4)))
        speeds = np.arange(0.0, 60.01, 1.0)  # boundaries are refined to 1e-6 anyway
        camp = model.campbell(speeds, count=10)
        rows.append((f"{name} 3-D divergence intervals", "-", None,
                     "; ".join(f"{a:.3f}-{b:.3f}" for a, b in camp.sweep.divergence)))
        rows.append((f"{name} 3-D flutter intervals", "-", None,
                     "; ".join(f"{a:.3f}-{b:.3f}" for a, b in camp.sweep.flutter) or "none"))
        rows.append((f"{name} 3-D veering", "-", None,
                     "; ".join(f"{v.lower}/{v.upper} at {v.speed:.2f} gap {v.gap:.3f}"
                               for v in camp.sweep.veering) or "none"))
        for label, kind, s in camp.crossings():
            rows.append((f"{name} inertial crossing w = W, {label} ({kind})", "-", None,
                         round(s, 4)))
        axes = camp.plot("rotating")
        axes[0].figure.savefig(out / f"solid_campbell_{name}.png", dpi=110)
        plt.close(axes[0].figure)
        beam_sweep = sweep(model.params, speeds, n=16, branches=8)
        ax = comparison_plot(camp, beam_sweep, frame="inertial")
        ax.set_title(f"{name}: 3-D (rotating frame, reduced) vs beam, inertial frame (Fig. 4.6)")
        ax.figure.savefig(out / f"solid_fig4_6_{name}.png", dpi=110)
        plt.close(ax.figure)
        if name == "asymmetric":
            fig = plt.figure(figsize=(11, 5), layout="constrained")
            for j, idx in enumerate((3, 5, 2, 6)):
                modes.plot(idx, ax=fig.add_subplot(1, 4, j + 1, projection="3d"))
            fig.savefig(out / "solid_modes.png", dpi=110)
            plt.close(fig)
    return rows


if __name__ == "__main__":
    import sys

    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out")
    out.mkdir(exist_ok=True)
    for r in run(out):
        print(*r, sep=" | ")
