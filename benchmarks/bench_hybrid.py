"""Benchmark: hybrid actuator, spectral collocation against CVODES shooting and felupe.

Prints, measured side by side in one run:

1. the membrane BVP with its two annulus solvers, ``method="spectral"`` (Chebyshev
   collocation, the default) and ``method="shooting"`` (CVODES at 1e-12, the solver of
   main before issue 14): CPU (``time.process_time``) and wall time per 55-point
   branch (cold: a new membrane, the casadi Functions already built once in the
   process; and the first branch of the process), per branch point and per voltage
   query, with their ratios and the largest difference of the results;
2. why collocation: one Newton evaluation of the collocation residual against one
   shooting evaluation with a compiled fixed-step RK6 (casadi SX ``mapaccum``, with
   the variational equations) at the step count that gives the same accuracy;
3. with ``--main DIR``: the same branch and queries timed with the code of another
   checkout (e.g. ``/work/main``, before issue 14) in a subprocess, alternated with this
   checkout's, so that both see the same machine load;
4. the felupe axisymmetric solid per voltage point and per query (``--no-fe`` skips it).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time

import casadi as ca
import numpy as np

import membrane as m
import membrane.hybrid.model as _model
from membrane._fastcall import fast
from membrane.hybrid.spectral import _evaluate, annulus_functions, chebyshev_grid, collocate

GENT = m.Gent(Jm=138.8)
RATIO = 60.96 / 12.7


def _timed(fun, repeat=3):
    """Best (CPU, wall) seconds of ``repeat`` runs and the last result."""
    best_cpu = best_wall = math.inf
    for _ in range(repeat):
        c, w = time.process_time(), time.perf_counter()
        out = fun()
        best_cpu = min(best_cpu, time.process_time() - c)
        best_wall = min(best_wall, time.perf_counter() - w)
    return best_cpu, best_wall, out


def _forget():
    """Clear the caches that equal membranes share: branches, and annuli with their states."""
    m.HybridMembrane.branch.cache_clear()
    _model._shared_annulus.cache_clear()


def _fresh_branch(pre, method):
    _forget()
    return m.HybridMembrane(GENT, pre, method=method).branch()


def solvers() -> None:
    print("1. annulus solvers: spectral (new default) vs CVODES shooting (main), ms")
    print(f"{'pre':>4} {'quantity':<30} {'CPU spec':>9} {'CPU shoot':>10} {'ratio':>6} "
          f"{'wall spec':>10} {'wall shoot':>11} {'ratio':>6}")
    for pre, volts in ((2.0, np.linspace(300.0, 6.4e3, 12)), (1.2, np.linspace(500, 12e3, 12))):
        rows, res = {}, {}
        for method in ("spectral", "shooting"):
            first = _timed(lambda p=pre, k=method: _fresh_branch(p, k), repeat=1)
            cpu, wall, b = _timed(lambda p=pre, k=method: _fresh_branch(p, k))
            q_cpu = q_wall = math.inf
            for _ in range(3):  # a new membrane each time: no solutions cached from before
                _forget()
                h = m.HybridMembrane(GENT, pre, method=method)
                h.branch()
                c, w, st = _timed(lambda h=h, vs=volts: [h.active_stretch(voltage=v)
                                                        for v in vs], repeat=1)
                q_cpu, q_wall = min(q_cpu, c), min(q_wall, w)
            n = b.stretch.size
            rows[method] = {"branch, first in process": first[:2], f"branch ({n} points)":
                            (cpu, wall), "per branch point": (cpu / n, wall / n),
                            "per voltage query": (q_cpu / volts.size, q_wall / volts.size)}
            res[method] = (b, np.array(st))
        for key in rows["spectral"]:
            (cs, ws), (cc, wc) = rows["spectral"][key], rows["shooting"][key]
            print(f"{pre:4.1f} {key:<30} {cs * 1e3:9.2f} {cc * 1e3:10.2f} {cc / cs:6.1f} "
                  f"{ws * 1e3:10.2f} {wc * 1e3:11.2f} {wc / ws:6.1f}")
        (bs, ss), (bc, sc) = res["spectral"], res["shooting"]
        print(f"{pre:4.1f} max |spectral - shooting|: voltage "
              f"{np.max(np.abs(bs.voltage - bc.voltage)):.2e} V, stretch "
              f"{np.max(np.abs(bs.lam_r - bc.lam_r)):.2e}, queried stretch "
              f"{np.max(np.abs(ss - sc)):.2e}; largest estimate {bs.stretch_error.max():.1e}")


_RK6_A = [[], [1 / 3], [0, 2 / 3], [1 / 12, 1 / 3, -1 / 12], [-1 / 16, 9 / 8, -3 / 16, -3 / 8],
          [0, 9 / 8, -3 / 8, -3 / 4, 1 / 2], [9 / 44, -9 / 11, 63 / 44, 18 / 11, 0, -16 / 11]]
_RK6_B = [11 / 120, 0, 27 / 40, 27 / 40, -4 / 15, -4 / 15, 11 / 120]  # Butcher's 7-stage RK6


def _rk6_shooting(steps: int) -> ca.Function:
    """Fixed-step RK6 over the annulus: y(0) -> (y(L), dy(L)/dy(0)), as a casadi mapaccum."""
    lr, lt = ca.SX.sym("lr"), ca.SX.sym("lt")
    w = GENT.energy(lr, lt)
    w1, w2 = ca.gradient(w, lr), ca.gradient(w, lt)
    w11, w12 = ca.gradient(w1, lr), ca.gradient(w1, lt)
    y = ca.vertcat(lt, lr)
    f = ca.Function("f", [y], [ca.vertcat(lr - lt, (w2 - w1 - w12 * (lr - lt)) / w11)])
    h = math.log(RATIO) / steps
    y0, sens = ca.SX.sym("y", 2), ca.SX.sym("Y", 2, 2)
    k = []
    for row in _RK6_A:
        k.append(f(y0 + h * sum((a * k[j] for j, a in enumerate(row) if a), ca.SX.zeros(2))))
    y1 = y0 + h * sum(b * kk for b, kk in zip(_RK6_B, k, strict=True) if b)
    step = ca.Function("step", [ca.vertcat(y0, ca.vec(sens))],
                       [ca.vertcat(y1, ca.vec(ca.mtimes(ca.jacobian(y1, y0), sens)))])
    x0 = ca.MX.sym("x0", 2)
    out = step.mapaccum(steps)(ca.vertcat(x0, ca.DM([1.0, 0.0, 0.0, 1.0])))[:, -1]
    return ca.Function("rk6", [x0], [out[:2], ca.reshape(out[2:], 2, 2)])


def why_collocation() -> None:
    print("\n2. one Newton evaluation at the fold region (lam_a = 3.14, pre 2), us per call")
    length = math.log(RATIO)
    ref = collocate(GENT, length, 3.14, 2.0, orders=(64,))
    start = np.array([3.14, ref.q])
    end_ref = fast(m.Annulus(GENT, RATIO)._fun["end"])(start)[0].ravel()
    for steps in (30, 60):
        f = fast(_rk6_shooting(steps))
        f(start)
        cpu, _, out = _timed(lambda f=f: [f(start) for _ in range(50)])
        err = abs(out[-1][0].ravel()[0] - end_ref[0])
        print(f"   RK6 shooting, {steps:3d} steps + variational eqs: {cpu / 50 * 1e6:8.1f} us, "
              f"|lam_t(L) - CVODES| {err:.1e}")
    cpu, _, _ = _timed(lambda: [fast(m.Annulus(GENT, RATIO)._fun["end"])(start)
                                for _ in range(10)])
    print(f"   CVODES shooting at 1e-12 (main):             {cpu / 10 * 1e6:8.1f} us")
    annulus_functions(GENT)
    for n in (24, 32):
        grid = chebyshev_grid(length, n)
        y = collocate(GENT, length, 3.14, 2.0, orders=(n,)).y

        def newton_step(grid=grid, y=y):
            res, jac = _evaluate(GENT, grid, y, 3.14, 2.0)
            return np.linalg.solve(jac, np.column_stack([-res, np.eye(grid.n + 1)[0]]))

        cpu, _, _ = _timed(lambda f=newton_step: [f() for _ in range(50)])
        err = abs(collocate(GENT, length, 3.14, 2.0, orders=(n,)).q - ref.q)
        print(f"   collocation, n = {n} (residual, Jacobian, solve): {cpu / 50 * 1e6:8.1f} us, "
              f"|lam_r(0) - n=64| {err:.1e}")


_SNIPPET = """
import json, time, numpy as np, membrane as m, membrane.hybrid.model as model
G = m.Gent(Jm=138.8)
shared = getattr(model, "_shared_annulus", None)  # not in checkouts before issue 14
out = {}
for pre, volts in ((2.0, np.linspace(300.0, 6.4e3, 12)), (1.2, np.linspace(500, 12e3, 12))):
    best = [1e9, 1e9, 0]
    for _ in range(3):
        m.HybridMembrane.branch.cache_clear()
        if shared is not None:
            shared.cache_clear()
        c, w = time.process_time(), time.perf_counter()
        b = m.HybridMembrane(G, pre).branch()
        best = [min(best[0], time.process_time() - c), min(best[1], time.perf_counter() - w),
                int(b.stretch.size)]
    h = m.HybridMembrane(G, pre)
    h.branch()
    c, w = time.process_time(), time.perf_counter()
    for v in volts:
        h.active_stretch(voltage=v)
    out[str(pre)] = best + [(time.process_time() - c) / volts.size,
                            (time.perf_counter() - w) / volts.size]
print(json.dumps(out))
"""


def _run_checkout(path: str) -> dict:
    env = {**os.environ, "PYTHONPATH": path}
    done = subprocess.run([sys.executable, "-c", _SNIPPET], env=env, capture_output=True,
                          text=True, check=True, cwd=path)
    return json.loads(done.stdout.splitlines()[-1])


def against_checkout(path: str) -> None:
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    print(f"\n3. default HybridMembrane: this checkout vs {path} (subprocesses, alternated), ms")
    runs = {"this": [], "other": []}
    for _ in range(2):
        runs["other"].append(_run_checkout(path))
        runs["this"].append(_run_checkout(here))
    print(f"{'pre':>4} {'quantity':<22} {'CPU this':>9} {'CPU other':>10} {'ratio':>6} "
          f"{'wall this':>10} {'wall other':>11} {'ratio':>6}")
    for pre in ("2.0", "1.2"):
        t = np.min([r[pre] for r in runs["this"]], axis=0)
        o = np.min([r[pre] for r in runs["other"]], axis=0)
        n = int(t[2])
        for name, (ct, wt, co, wo) in ((f"branch ({n} points)", (t[0], t[1], o[0], o[1])),
                                       ("per branch point", (t[0] / n, t[1] / n, o[0] / n,
                                                             o[1] / n)),
                                       ("per voltage query", (t[3], t[4], o[3], o[4]))):
            print(f"{pre:>4} {name:<22} {ct * 1e3:9.2f} {co * 1e3:10.2f} {co / ct:6.1f} "
                  f"{wt * 1e3:10.2f} {wo * 1e3:11.2f} {wo / wt:6.1f}")


def felupe() -> None:
    from membrane.hybrid.fe import fe_voltage_sweep

    print(f"\n4. {'pre':>4} {'quantity':<34} {'BVP (ms)':>10} {'felupe (ms)':>12} "
          f"{'felupe/BVP':>11}")
    for pre, volts in ((1.2, np.linspace(0, 11.5e3, 12)), (2.0, np.linspace(0, 6e3, 13))):
        _, t_branch, b = _timed(lambda pre=pre: _fresh_branch(pre, "spectral"), repeat=1)
        n = b.stretch.size
        queries = volts[1:]
        _forget()
        h = m.HybridMembrane(GENT, pre)
        h.branch()  # queries on a new membrane: no solutions at these voltages yet
        _, t_query, _ = _timed(lambda h=h, q=queries: [h.active_stretch(voltage=v) for v in q],
                               repeat=1)
        _, t_sweep, fe = _timed(lambda pre=pre, v=volts: fe_voltage_sweep(GENT, v, prestretch=pre),
                                repeat=1)
        _, t_fe_q, _ = _timed(lambda pre=pre, v=volts[-1]: fe_voltage_sweep(
            GENT, [0.0, v], prestretch=pre), repeat=1)
        per_pt, per_q = t_branch / n * 1e3, t_query / queries.size * 1e3
        fe_pt = t_sweep / volts.size * 1e3
        print(f"   {pre:4.1f} {'per branch point (BVP) / FE point':<34} {per_pt:10.2f} "
              f"{fe_pt:12.1f} {fe_pt / per_pt:11.1f}")
        print(f"   {pre:4.1f} {'per voltage query':<34} {per_q:10.2f} {t_fe_q * 1e3:12.1f} "
              f"{t_fe_q * 1e3 / per_q:11.1f}")
        err = np.max(np.abs(fe.active_stretch - [h.active_stretch(voltage=v) for v in volts]))
        print(f"   {pre:4.1f} {'(whole BVP branch, points)':<34} {t_branch * 1e3:10.1f} "
              f"{n:12d}   max |FE - BVP| stretch {err:.4f}")


def main() -> None:
    args = sys.argv[1:]
    solvers()
    why_collocation()
    if "--main" in args:
        against_checkout(args[args.index("--main") + 1])
    if "--no-fe" not in args:
        felupe()


if __name__ == "__main__":
    main()
