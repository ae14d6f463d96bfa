"""Demo section: the hybrid annulus by Chebyshev collocation against CVODES (issue 14).

The default solver of ``HybridMembrane`` (``method="spectral"``) against the CVODES
shooting reference (``method="shooting"``, the solver before issue 14) on the fold, the
wrinkling onset and a voltage query of both pre-stretches, with the error estimates; and
the figure of the collocation error against the node count, next to its estimate.
"""

from __future__ import annotations

import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import membrane as m  # noqa: E402
from gyromembrane.style import rc as _style  # noqa: E402
from membrane.hybrid.spectral import COLLOCATION_TOL, collocate  # noqa: E402

matplotlib.rcParams.update(_style())  # the toolbox figure style (constrained layout)

TITLE = "membrane hybrid actuator: spectral collocation vs CVODES shooting (issue 14)"

GENT = m.Gent(Jm=138.8)
REF = "CVODES shooting, 1e-12"


def run(out: pathlib.Path) -> list[tuple]:
    rows: list[tuple] = []
    for pre, volts in ((1.2, 10e3), (2.0, 5e3)):
        fast, ref = m.HybridMembrane(GENT, pre), m.HybridMembrane(GENT, pre, method="shooting")
        b, r = fast.branch(), ref.branch()
        for name in ("fold", "wrinkling"):
            p, q = getattr(b, name), getattr(r, name)
            rows.append((f"{name} voltage, pre {pre:g} (V)", REF, q.voltage, p.voltage))
            rows.append((f"{name} active stretch, pre {pre:g}", REF, q.stretch, p.stretch))
        rows.append((f"active stretch at {volts / 1e3:g} kV, pre {pre:g}", REF,
                     ref.active_stretch(voltage=volts), fast.active_stretch(voltage=volts)))
        rows.append((f"largest estimated stretch error on the branch, pre {pre:g}",
                     "error estimate", None, float(b.stretch_error.max())))
        rows.append((f"largest |spectral - CVODES| in the profiles, pre {pre:g}", REF, None,
                     float(abs(b.lam_r - r.lam_r).max())))
    _figure_convergence(out)
    return rows


def _figure_convergence(out: pathlib.Path) -> None:
    length = math.log(60.96 / 12.7)
    orders = list(range(6, 41, 2))
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    styles = (("#0072B2", "o"), ("#D55E00", "s"), ("#009E73", "^"))
    for (color, marker), lam in zip(styles, (2.5, 3.14, 3.5), strict=True):
        ref = collocate(GENT, length, lam, 2.0, orders=(64,)).q
        sols = [collocate(GENT, length, lam, 2.0, orders=(n,)) for n in orders]
        ax.semilogy(orders, [max(abs(s.q - ref), 1e-16) for s in sols], "-", marker=marker,
                    color=color, label=rf"error, $\lambda_a$ = {lam:g}")
        ax.semilogy(orders, [s.error for s in sols], "--", marker=marker, mfc="none",
                    color=color, label=rf"estimate, $\lambda_a$ = {lam:g}")
    ax.axhline(COLLOCATION_TOL, color="0.3", ls=":", label="tolerance 1e-10")
    ax.set_xlabel("polynomial degree $n$ ($n + 1$ Chebyshev nodes)")
    ax.set_ylabel(r"error of $\lambda_r(R_1^+)$ (-)")
    ax.set_title("Annulus collocation, pre-stretch 2: error against the n = 64 solution and "
                 "its estimate\n(below about 1e-11 both show rounding, the reference's included)",
                 fontsize="small")
    ax.legend(ncol=2, fontsize="small")
    fig.savefig(out / "hybrid_collocation_convergence.png", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    target = pathlib.Path("out")
    target.mkdir(exist_ok=True)
    for row in run(target):
        print(row)
