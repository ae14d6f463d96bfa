"""Benchmark: 3-D rotating-frame solid model (issue 15), measured side by side in one run.

Prints, each line with ``os.getloadavg()`` (the machine is shared, timings are noisy):

1. assembly of the vectorised engine against the scikit-fem forms on a small mesh;
2. **at rest**, both Table 2.1 systems at ``--element-size`` (1e-3 is the dissertation's
   mesh and the issue's goal: under 30 s each), one child process per system so that its
   peak memory is its own: ``SolidModel.from_geometry(...)`` + ``stationary_modes(8)``
   with the phase breakdown (mesh, element integration and sparse pattern, restriction and
   rigid tie, factorisation, static solve, K_sigma, eigen-solve, mode kinds), once with
   ARPACK at ``MODE_TOL`` (the previous path, which ran ARPACK at tol 1e-12, about 40
   solves instead of 33) and once with the default (above ``BLOCK_MIN`` unknowns the
   block Krylov from a coarse model's modes), side by side, with the eigen-solver's block
   solves, columns and largest residual;
3. **before / after** of each change, on the asymmetric system's K and M at the same
   size, in one child process: element integration by einsum loops vs batched matmul,
   COO -> CSR per 3 x 3 block plus Kronecker sums vs one sorted pattern, PARDISO with its
   defaults vs pardisoinit + VBSR, 1 vs 2 MKL threads (factor and one solve),
   ``pypardiso.solve`` vs the direct solve phase, refinement on vs off, 12 single solves
   vs one block of 12, ``eigsh`` at tol 1e-12 (before) vs ``MODE_TOL``, and ARPACK vs the
   block Krylov of :mod:`gyrorotor.solid.eigen`;
4. the time per further speed of the reduced model (3 mm, or ``--element-size`` if
   coarser) against the Galerkin model (n = 25), with their ratio;
5. with ``--solvers``: per sparse solver (PARDISO, CHOLMOD, SuperLU, whichever are
   importable; ``--skip`` leaves some out) the factorisation, static solve and 12 modes.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import resource
import time

import numpy as np

from gyrorotor.model.build import discretise
from gyrorotor.model.geometry import Material, Prism
from gyrorotor.model.params import table_2_1_geometry
from gyrorotor.model.sections import Rectangle
from gyrorotor.solid import model as solid_model
from gyrorotor.solid.assembly import RegionMaterial, assemble
from gyrorotor.solid.mesh import build_mesh
from gyrorotor.solid.model import SolidModel
from gyrorotor.solid.solvers import available

AL = Material(68.9e9, 26e9, 2710.0)
SYSTEMS = {name: table_2_1_geometry(name) for name in ("asymmetric", "symmetric")}
SECTION, BODY = SYSTEMS["asymmetric"]


def _time(fun, repeat=1):
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        out = fun()
        best = min(best, time.perf_counter() - t)
    return best, out


def _peak_gb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024**2


def _load() -> str:
    return "load " + "/".join(f"{x:.1f}" for x in os.getloadavg())


def _child(target, *args):
    queue = mp.get_context("spawn").Queue()
    proc = mp.get_context("spawn").Process(target=target, args=(*args, queue))
    proc.start()
    out = queue.get()
    proc.join()
    return out


def _at_rest(name, h, threads, path, queue):
    """Child: the at-rest cost of one system, phase by phase (``path``: eigen-solver)."""
    from gyrorotor.solid import model as solid_model
    from gyrorotor.solid import solvers
    from gyrorotor.solid.modes import classify

    if threads:
        solvers.default_threads = lambda: threads
    if path == "arpack":  # the previous code path: ARPACK at every size
        solid_model.BLOCK_MIN = 10**12

    section, body = SYSTEMS[name]
    load0 = _load()
    t0 = time.perf_counter()
    tb, m = _time(lambda: SolidModel.from_geometry(section, 0.08, AL, body, element_size=h,
                                                   element="hex20"))
    calls = [0]
    solve = m.matrices.lu.solve

    cols = [0]

    def counted(b):
        calls[0] += 1
        cols[0] += 1 if b.ndim == 1 else b.shape[1]
        return solve(b)

    m.matrices.lu.solve = counted
    t = time.perf_counter()
    modes = m.stationary_modes(8)
    tmodes = time.perf_counter() - t
    total = time.perf_counter() - t0
    # the mode kinds again, alone: stationary_modes classified them once inside tmodes
    tk, _ = _time(lambda: [classify(m, modes.shapes[:, j]) for j in range(8)])
    phases = dict(m.matrices.timings)
    phases["mesh+other"] = tb - sum(m.matrices.timings.values())
    phases["eigen"] = tmodes - tk
    phases["kinds"] = tk
    queue.put((m.matrices.ndof, m.matrices.K.nnz, m.matrices.lu.threads, phases, total,
               (calls[0], cols[0], modes.method, float(modes.residuals.max())),
               modes.frequencies_hz.tolist(), _peak_gb(), load0, _load()))


def _old_element_matrices(b, mat):
    """Before: einsum contractions, COO -> CSR per 3 x 3 block and Kronecker sums (K only)."""
    import scipy.sparse as sp

    from gyrorotor.solid.assembly import _shape_data

    V, G, dx = _shape_data(b)
    nel, nb, _, nq = G.shape
    X = G.reshape(nel, 3 * nb, nq)
    t = time.perf_counter()
    grads = np.einsum("eiq,ejq->eij", X * dx[:, None], X).reshape(nel, nb, 3, nb, 3)
    t_int = time.perf_counter() - t
    t = time.perf_counter()
    edofs, n = b.element_dofs, b.N
    rows = np.repeat(edofs.T, nb, axis=1).ravel()
    cols = np.tile(edofs.T, (1, nb)).ravel()
    K = 0
    for c in range(3):
        for d in range(3):
            data = mat.lam * grads[:, :, c, :, d] + mat.mu * grads[:, :, d, :, c]
            if c == d:
                data = data + mat.mu * sum(grads[:, :, k, :, k] for k in range(3))
            S = sp.coo_matrix((data.ravel(), (rows, cols)), shape=(n, n)).tocsr()
            K = K + sp.kron(S, sp.coo_matrix(([1.0], ([c], [d])), shape=(3, 3)))
    K = K.tocsr()
    return t_int, time.perf_counter() - t, K


def _before_after(h, queue):
    """Child: each change before / after on the asymmetric system's matrices."""
    import scipy.sparse.linalg as spla

    from gyrorotor.solid import assembly, solvers
    from gyrorotor.solid.eigen import block_eigsh
    from gyrorotor.solid.model import MODE_TOL

    out = []
    mesh = build_mesh(SECTION, 0.08, None, h)
    beam = RegionMaterial(68.9e9, 0.325, 2710.0)
    mats = assemble(mesh, beam, None, kind="hex20", rigid=BODY, solver="superlu"
                    if "pardiso" not in available() else "pardiso")
    K, M = mats.K, mats.M
    # element integration and sparse assembly of K
    from skfem import Basis, ElementHexS2

    b = Basis(mesh.to_skfem(), ElementHexS2(), intorder=4)
    t_int_old, t_csr_old, K_old = _old_element_matrices(b, beam)
    t = time.perf_counter()
    _, grads, _ = assembly._scalar_terms(b, beam)
    t_int_new = time.perf_counter() - t
    t = time.perf_counter()
    whole, _, terms, _ = assembly._vectorised(mesh.to_skfem(), mesh, [beam, None], "hex20", 4)
    t_all = time.perf_counter() - t
    same = abs(terms["K"] - K_old).max() / abs(K_old).max()
    out.append(f"element gradients (nel, 60, 60): einsum {t_int_old:.2f} s -> batched matmul "
               f"{t_int_new:.2f} s; K by COO->CSR per block + kron {t_csr_old:.2f} s; all five "
               f"matrices on one pattern {t_all:.2f} s (K differs by {same:.1e}); {_load()}")
    if "pardiso" not in available():
        queue.put(out)
        return
    rng = np.random.default_rng(0)
    b1, b12 = rng.standard_normal(K.shape[0]), rng.standard_normal((K.shape[0], 12))

    def factor(threads, vbsr):
        keep = solvers._pardiso_vbsr
        if not vbsr:
            solvers._pardiso_vbsr = lambda s, m: False
        try:
            return _time(lambda: solvers.factorize(K, "pardiso", refine=False, threads=threads))
        finally:
            solvers._pardiso_vbsr = keep

    t_def, fac_def = factor(2, False)
    ts_def, _ = _time(lambda: fac_def.solve(b1), 3)
    fac_def = None  # one factor alive at a time (peak memory)
    t_vb1, fac1 = factor(1, True)
    ts1, _ = _time(lambda: fac1.solve(b1), 3)
    fac1 = None
    t_vb2, fac = factor(2, True)
    out.append(f"PARDISO factor: defaults (2 threads) {t_def:.2f} s, pardisoinit + VBSR: "
               f"1 thread {t_vb1:.2f} s, 2 threads {t_vb2:.2f} s; {_load()}")
    ts2, x = _time(lambda: fac.solve(b1), 3)
    fac.direct = False
    ts_pub, _ = _time(lambda: fac.solve(b1), 3)
    fac.direct = True
    fac.refine = True
    ts_ref, xr = _time(lambda: fac.solve(b1), 3)
    fac.refine = False
    res = [float(np.linalg.norm(K @ y - b1) / np.linalg.norm(b1)) for y in (x, xr)]
    out.append(f"one solve (best of 3): pypardiso.solve {ts_pub:.3f} s -> direct {ts2:.3f} s "
               f"(2 threads; 1 thread {ts1:.3f} s; defaults, no VBSR {ts_def:.3f} s); refined "
               f"{ts_ref:.3f} s; residual {res[0]:.1e} unrefined, {res[1]:.1e} refined; {_load()}")
    t_single, _ = _time(lambda: [fac.solve(b12[:, j]) for j in range(12)])
    t_block, _ = _time(lambda: fac.solve(b12))
    out.append(f"12 right-hand sides: 12 single solves {t_single:.2f} s, one block {t_block:.2f} s;"
               f" {_load()}")
    calls = [0]

    def counted(v):
        calls[0] += 1
        return fac.solve(v)

    op = spla.LinearOperator(K.shape, matvec=counted, dtype=float)
    ref = None
    for tol in (1e-12, MODE_TOL):
        calls[0] = 0
        te, (vals, vecs) = _time(lambda tol=tol: spla.eigsh(K, k=12, M=M, sigma=0.0, OPinv=op,
                                                              tol=tol))
        vals = np.sort(vals)
        ref = vals if ref is None else ref
        kv = K @ vecs
        w = np.einsum("ij,ij->j", vecs, kv)
        res = np.linalg.norm(kv - (M @ vecs) * w, axis=0) / np.linalg.norm(kv, axis=0)
        res = float(np.max(res))
        out.append(f"12 modes, eigsh tol {tol:g}: {te:.2f} s, {calls[0]} solves, largest "
                   f"residual {res:.1e}, eigenvalues vs tol 1e-12 {np.max(abs(vals / ref - 1)):.1e}"
                   f"; {_load()}")
    calls[0] = 0
    tb, (bvals, _, bres) = _time(lambda: block_eigsh(K, M, counted, 12, tol=1e-6))
    out.append(f"12 modes, block Krylov (block 18, tol 1e-6): {tb:.2f} s, {calls[0]} block solves, "
               f"residual {bres:.1e}, eigenvalues vs eigsh {np.max(abs(bvals / ref - 1)):.1e}; "
               f"{_load()}")
    out.append(f"peak memory (this child) {_peak_gb():.2f} GB")
    queue.put(out)


def _solver_run(name, h, queue):
    """Child: assemble (rigid tip), factorise with ``name``, static solve, 12 modes by eigsh."""
    import scipy.sparse.linalg as spla

    from gyrorotor.solid.model import MODE_TOL
    from gyrorotor.solid.solvers import factorize

    mesh = build_mesh(SECTION, 0.08, None, h)
    mats = assemble(mesh, RegionMaterial(68.9e9, 0.325, 2710.0), None, kind="hex20", rigid=BODY,
                    solver="superlu" if name == "superlu" else name)
    tf, fac = _time(lambda: factorize(mats.K, name, refine=False))
    ts, _ = _time(lambda: fac.solve(mats.f))
    op = spla.LinearOperator(mats.K.shape, matvec=fac.solve, dtype=float)
    te, vals = _time(lambda: spla.eigsh(mats.K, k=12, M=mats.M, sigma=0.0, OPinv=op, tol=MODE_TOL,
                                        return_eigenvectors=False))
    f1 = float(np.sqrt(np.min(vals)) / (2 * np.pi))
    queue.put((mats.ndof, tf, ts, te, f1, _peak_gb()))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--element-size", type=float, default=3e-3)
    parser.add_argument("--solvers", action="store_true", help="compare the sparse solvers")
    parser.add_argument("--skip", nargs="*", default=[], help="solvers to leave out")
    parser.add_argument("--sections", nargs="*", type=int, default=[1, 2, 3, 4, 5],
                        help="sections to run (default all; 5 needs --solvers)")
    parser.add_argument("--threads", nargs="*", type=int, default=[0],
                        help="MKL threads of section 2 (0: by load, default_threads)")
    args = parser.parse_args()
    h = args.element_size
    run = set(args.sections)
    if 1 in run:
        _small()
    if 2 in run:
        _rest(h, args.threads)
    if 3 in run:
        print(f"3. before -> after, asymmetric system at {h * 1e3:g} mm (one child process):")
        for line in _child(_before_after, h):
            print("   " + line)
    if 4 in run:
        _per_speed(h)
    if args.solvers and 5 in run:
        print("5. per solver (rigid tip, child process each): factor / static / 12 modes / peak")
        for name in available():
            if name not in args.skip:
                n, tf, ts, te, f1, peak = _child(_solver_run, name, h)
                print(f"   {name:8s} {n} dofs: {tf:7.2f} s / {ts:6.3f} s / {te:7.2f} s / "
                      f"{peak:.2f} GB, f1 = {f1:.2f} Hz; {_load()}")
    print(f"peak memory (this process) {_peak_gb():.2f} GB")


def _small() -> None:
    mesh = build_mesh(Rectangle(2e-3, 3e-3), 2e-3, Prism(1e-3, 4e-3, 4e-3, 2710.0), 1e-3)
    beam, tip = RegionMaterial(68.9e9, 0.325, 2710.0), RegionMaterial(68.9e12, 0.325, 2710.0)
    print(f"1. small mesh ({mesh.cells.shape[1]} hexahedra), hex20:")
    tv, _ = _time(lambda: assemble(mesh, beam, tip, kind="hex20"))
    tf, _ = _time(lambda: assemble(mesh, beam, tip, kind="hex20", engine="forms"))
    print(f"   vectorised {tv:.2f} s, scikit-fem forms {tf:.2f} s, ratio {tf / tv:.0f}")


def _rest(h: float, threads: list) -> None:
    print(f"2. at rest, element size {h * 1e3:g} mm, hex20, rigid tip: from_geometry + "
          f"stationary_modes(8) (child process each), ARPACK at MODE_TOL and the "
          f"default (block Krylov from a {solid_model.COARSE_FACTOR:g}x coarser model above "
          f"{solid_model.BLOCK_MIN} unknowns) side by side:")
    order = ("mesh+other", "elements", "tie", "factor", "static", "K_sigma", "eigen", "kinds")
    for t in threads:
        for name in SYSTEMS:
            for path in ("arpack", "default"):
                n, nnz, used, ph, total, (solves, cols, method, res), f, peak, l0, l1 = _child(
                    _at_rest, name, h, t, path)
                how = "by load" if not t else "forced"
                print(f"   {name}, {path} ({method}): {n} dofs, nnz(K) {nnz}, MKL threads {used} "
                      f"({how}): TOTAL {total:.1f} s (goal < 30 s), eigen {ph['eigen']:.2f} s, "
                      f"peak {peak:.2f} GB, {l0} -> {l1}")
                print("     " + ", ".join(f"{k} {ph[k]:.2f}" for k in order)
                      + f" s; {solves} solves ({cols} columns), largest residual {res:.1e}")
                print(f"     f1..f8 = {np.round(f, 2).tolist()} Hz")


def _per_speed(h: float) -> None:
    hs = max(h, 3e-3)
    m = SolidModel.from_geometry(SECTION, 0.08, AL, BODY, element_size=hs, element="hex20")
    gal = discretise(m.params, n=25)
    speeds = np.linspace(0.5, 60.0, 40)
    tg, _ = _time(lambda: [gal.eigenvalues(float(W)) for W in speeds], repeat=3)
    tg /= speeds.size
    print(f"4. per further speed, asymmetric, {hs * 1e3:g} mm, 40 speeds, best of 3:")
    for label, red in (("first-order corrections", m.reduced(30, second=0)),
                       ("default (second Krylov block)", m.reduced(30))):
        tr, _ = _time(lambda red=red: [red.eigenvalues(float(W)) for W in speeds], repeat=3)
        tr /= speeds.size
        print(f"   reduced 3-D, {label} ({red.ndof} coordinates) {tr * 1e3:.2f} ms, Galerkin "
              f"({gal.ndof} coordinates) {tg * 1e3:.2f} ms, ratio {tr / tg:.1f}; {_load()}")


if __name__ == "__main__":
    main()
