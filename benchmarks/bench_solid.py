"""Benchmark: 3-D rotating-frame solid model (issue 15), measured side by side in one run.

Prints (i) assembly time of the vectorised engine against the scikit-fem forms on a
small mesh, (ii) for the asymmetric Table 2.1 system at ``--element-size`` (default 3 mm;
1e-3 is the dissertation's mesh): assembly with the rigid and the stiff-elastic tip, then
per sparse solver (PARDISO, CHOLMOD, SuperLU, whichever are importable) the factorisation,
the static solve, the 12 lowest modes by ARPACK shift-invert Lanczos (``eigsh`` with an
OPinv from the factorisation) and by the block shift-invert Krylov of
:mod:`gyrorotor.solid.eigen`, each solver in its own child process so that its peak memory
is its own, (iii) the time per further speed of the reduced model against the Galerkin
model (n = 25) with their ratio.  ``--skip`` leaves solvers out (SuperLU at 1 mm needs
many GB).
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import resource
import time

import numpy as np

from gyrorotor.model.build import discretise
from gyrorotor.model.geometry import Material, Prism
from gyrorotor.model.sections import Rectangle, RectangularTube
from gyrorotor.solid.assembly import RegionMaterial, assemble
from gyrorotor.solid.mesh import build_mesh
from gyrorotor.solid.model import SolidModel
from gyrorotor.solid.solvers import available

AL = Material(68.9e9, 26e9, 2710.0)
SECTION = RectangularTube(10e-3, 12.5e-3, 6e-3, 8.5e-3)
BODY = Prism(10e-3, 15e-3, 20e-3, 2710.0)


def _time(fun, repeat=1):
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        out = fun()
        best = min(best, time.perf_counter() - t)
    return best, out


def _peak_gb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024**2


def _solver_run(name, h, queue):
    """Child process: assemble (rigid tip), factorise with ``name``, static solve, eigen-solves."""
    import scipy.sparse.linalg as spla

    from gyrorotor.solid.eigen import block_eigsh
    from gyrorotor.solid.solvers import factorize

    mesh = build_mesh(SECTION, 0.08, None, h)
    mats = assemble(mesh, RegionMaterial(68.9e9, 0.325, 2710.0), None, kind="hex20", rigid=BODY,
                    solver="superlu" if name == "superlu" else name)
    tf, fac = _time(lambda: factorize(mats.K, name, refine=False))
    ts, _ = _time(lambda: fac.solve(mats.f))
    op = spla.LinearOperator(mats.K.shape, matvec=fac.solve, dtype=float)
    te, vals = _time(lambda: spla.eigsh(mats.K, k=12, M=mats.M, sigma=0.0, OPinv=op, tol=1e-12,
                                        return_eigenvectors=False))
    tb, (bvals, _, _) = _time(lambda: block_eigsh(mats.K, mats.M, fac.solve, 12))
    f1 = float(np.sqrt(np.min(vals)) / (2 * np.pi))
    queue.put((mats.ndof, tf, ts, te, tb, f1, float(np.sqrt(bvals[0]) / (2 * np.pi)), _peak_gb()))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--element-size", type=float, default=3e-3)
    parser.add_argument("--skip", nargs="*", default=[], help="solvers to leave out")
    args = parser.parse_args()
    mesh = build_mesh(Rectangle(2e-3, 3e-3), 2e-3, Prism(1e-3, 4e-3, 4e-3, 2710.0), 1e-3)
    beam, tip = RegionMaterial(68.9e9, 0.325, 2710.0), RegionMaterial(68.9e12, 0.325, 2710.0)
    print(f"small mesh ({mesh.cells.shape[1]} hexahedra), hex20:")
    tv, _ = _time(lambda: assemble(mesh, beam, tip, kind="hex20"))
    tf, _ = _time(lambda: assemble(mesh, beam, tip, kind="hex20", engine="forms"))
    print(f"  vectorised {tv:.2f} s, scikit-fem forms {tf:.2f} s, ratio {tf / tv:.0f}")
    h = args.element_size
    print(f"asymmetric system, element size {h * 1e3:g} mm, hex20, quadrature degree 4:")
    models = {}
    for kind in ("rigid", "elastic"):
        t, m = _time(lambda kind=kind: SolidModel.from_geometry(
            SECTION, 0.08, AL, BODY, element_size=h, element="hex20", tip=kind))
        ts, modes = _time(lambda m=m: m.stationary_modes(8))
        models[kind] = m
        print(f"  tip={kind}: {m.matrices.ndof} dofs, assembly+static {t:.2f} s "
              f"({m.matrices.solver}), 8 modes {ts:.2f} s, "
              f"f1..f8 = {np.round(modes.frequencies_hz, 1).tolist()}")
    print("  per solver (rigid tip; child process each; factor / static solve / 12 modes by "
          "eigsh / by block Krylov / peak):")
    ctx = mp.get_context("spawn")
    for name in available():
        if name in args.skip:
            continue
        queue = ctx.Queue()
        proc = ctx.Process(target=_solver_run, args=(name, h, queue))
        proc.start()
        n, tf, ts, te, tb, f1, fb, peak = queue.get()
        proc.join()
        print(f"    {name:8s} {n} dofs: {tf:7.2f} s / {ts:6.3f} s / {te:7.2f} s / {tb:7.2f} s / "
              f"{peak:.2f} GB (process), f1 = {f1:.2f} / {fb:.2f} Hz")
    m = models["rigid"]
    gal = discretise(m.params, n=25)
    speeds = np.linspace(0.5, 60.0, 40)
    tg, _ = _time(lambda: [gal.eigenvalues(float(W)) for W in speeds], repeat=3)
    tg /= speeds.size
    for label, red in (("first-order corrections", m.reduced(30, second=0)),
                       ("default (second Krylov block)", m.reduced(30))):
        tr, _ = _time(lambda red=red: [red.eigenvalues(float(W)) for W in speeds], repeat=3)
        tr /= speeds.size
        print(f"per speed: reduced 3-D, {label} ({red.ndof} coordinates) {tr * 1e3:.2f} ms, "
              f"Galerkin ({gal.ndof} coordinates) {tg * 1e3:.2f} ms, ratio {tr / tg:.1f}")
    print(f"peak memory (this process) {_peak_gb():.2f} GB")


if __name__ == "__main__":
    main()
