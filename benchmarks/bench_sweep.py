"""Speed-sweep benchmark (issue 7).

1. Stability regions of the asymmetric preset (n = 25) on 0..80, boundaries to 1e-6:
   a 0.5 grid with refinement versus a uniform 1e-3 grid (which only resolves 1e-3).
   The uniform grid's 80001 eigen-solves are counted exactly; its wall time is measured
   on a contiguous block of 2000 speeds and scaled (running all of it takes ~15 min).
2. Process-pool speed-up (2 workers) for a 40-value stability map (alpha, n = 10, 0..40).
3. The README default sweep (asymmetric, 0..60 in 0.5, n = 25) against the bare
   eigenvalue loop over the same grid, with its solve count (issue 14: within 3x).
4. ``--pathological``: solve counts of the two cases of issue 14 (0..1000 in 10;
   kappa = 1e-3 with 81 speeds) at n = 8 and 12, with ``--full`` also at n = 25, printed
   next to the counts before.
5. A ROSS comparison where ROSS is importable (Python >= 3.13), else a message.

Run: ``OMP_NUM_THREADS=1 python benchmarks/bench_sweep.py [--pathological [--full]]``.
The map speed-up with chunked pools is measured by ``benchmarks/bench_map.py``.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402

import numpy as np  # noqa: E402

from gyrorotor import ASYMMETRIC  # noqa: E402
from gyrorotor.analysis._spectrum import eigenvalues, status  # noqa: E402
from gyrorotor.analysis.stability import stability_map, stability_regions  # noqa: E402
from gyrorotor.model.galerkin import galerkin  # noqa: E402


def adaptive_vs_uniform() -> None:
    model = galerkin(ASYMMETRIC, n=25)
    t0 = time.perf_counter()
    r = stability_regions(model, np.arange(0.0, 80.0 + 1e-9, 0.5))
    t_adaptive = time.perf_counter() - t0
    uniform = np.arange(0.0, 80.0 + 1e-9, 1e-3)
    block = uniform[55000:57000]  # across F7
    t0 = time.perf_counter()
    states = [status(eigenvalues(model, w)) for w in block]
    t_block = time.perf_counter() - t0
    t_uniform = t_block * uniform.size / block.size
    # the uniform grid sees F7 to within its step
    onset = block[next(i for i, s in enumerate(states) if s.flutter)]
    f7 = next(f for f in r.flutter if 55 < f[0] < 57)
    print("stability regions of ASYMMETRIC, n = 25, 0..80")
    print(f"  adaptive (0.5 grid + refinement to 1e-6): {r.solves:6d} solves, {t_adaptive:7.1f} s")
    print(f"  uniform 1e-3 grid:                        {uniform.size:6d} solves, "
          f"{t_uniform:7.1f} s (scaled from {block.size} in {t_block:.1f} s)")
    print(f"  ratio uniform/adaptive: solves {uniform.size / r.solves:.0f}x, "
          f"wall time {t_uniform / t_adaptive:.0f}x")
    print(f"  F7 onset: adaptive {f7[0]:.7f}, uniform grid {onset:.3f} (within its 1e-3 step)")
    print(f"  {len(r.divergence)} divergence and {len(r.flutter)} flutter intervals")


def pool_speedup() -> None:
    values = np.linspace(1.0, 3.0, 40)
    speeds = np.arange(0.0, 40.0 + 1e-9, 2.0)
    t0 = time.perf_counter()
    serial = stability_map(ASYMMETRIC, "alpha", values, speeds, n=10)
    t_serial = time.perf_counter() - t0
    with ProcessPoolExecutor(2) as ex:
        ex.submit(int, 0).result()  # start the workers outside the timing
        t0 = time.perf_counter()
        pooled = stability_map(ASYMMETRIC, "alpha", values, speeds, n=10, executor=ex)
        t_pool = time.perf_counter() - t0
    same = serial.divergence == pooled.divergence and serial.flutter == pooled.flutter
    print("stability map, 40 values of alpha, n = 10, speeds 0..40")
    print(f"  serial {t_serial:.1f} s, process pool (2 workers) {t_pool:.1f} s, "
          f"speed-up {t_serial / t_pool:.2f}x on {os.cpu_count()} cores; identical: {same}")


def default_sweep_vs_bare_loop(repeat: int = 3) -> None:
    """The README default sweep against the bare eigenvalue loop, interleaved, CPU time.

    Each of ``repeat`` rounds times the bare loop, the sweep and the bare loop
    again (``time.process_time``, so other processes on the shared machine
    count less); the ratio is that of the best times.
    """
    import warnings

    from gyrorotor.analysis.sweep import sweep

    model = galerkin(ASYMMETRIC, n=25)
    grid = np.arange(0.0, 60.0 + 1e-9, 0.5)

    def bare() -> float:
        t0 = time.process_time()
        for w in grid:
            model.eigenvalues(float(w))
        return time.process_time() - t0

    sweep(model, grid[:3], tol=None)  # warm the caches of the model
    t_bare, t_sweep = [], []
    for _ in range(repeat):
        t_bare.append(bare())
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            t0 = time.process_time()
            s = sweep(model, grid)
            t_sweep.append(time.process_time() - t0)
        t_bare.append(bare())
    per_round = [min(t_bare[2 * k], t_bare[2 * k + 1]) for k in range(repeat)]
    ratios = [b / a for a, b in zip(per_round, t_sweep, strict=True)]
    print("README default sweep: ASYMMETRIC, n = 25, 0..60 in 0.5 (121 speeds), CPU time, "
          f"best of {repeat} interleaved rounds (load {os.getloadavg()[0]:.1f})")
    print(f"  sweep {min(t_sweep):.2f} s: {s.solves} full solves + {s.partial_solves} partial "
          f"solves; bare eigenvalue loop {min(t_bare):.2f} s (121 solves)")
    print(f"  ratio {min(t_sweep) / min(t_bare):.2f}x (rounds: "
          f"{', '.join(f'{r:.2f}' for r in ratios)}; goal 3x; the last stop: 529 solves, 5.6x; "
          "the issue: 861 solves, about 5.5x)")
    print(f"  error estimate {s.error_estimate:.2g}, {len(caught)} warnings, "
          f"{len(s.flutter)} flutter and {len(s.divergence)} divergence intervals, "
          f"{len(s.veering)} veerings")


def pathological() -> None:
    """Solve counts of the two pathological sweeps of issue 14, next to the counts before.

    "before" is the count before issue 14's work (at n = 25 the issue's 15,918 and,
    for kappa = 1e-3, 11,243 measured on main then); "last stop" the full solves of
    the crossing search without partial solves (same session as the issue's second
    stop).  Now the sweep reports full and partial solves separately.
    """
    import warnings
    from dataclasses import replace

    from gyrorotor.analysis.sweep import sweep

    wide = np.arange(0.0, 1000.0 + 1e-9, 10.0)
    soft = replace(ASYMMETRIC, kappa=1e-3)
    kappa_grid = np.linspace(0.0, 40.0, 81)
    cases = [
        ("0..1000 in 10, n = 8", ASYMMETRIC, wide, 8, 2388, 1589),
        ("0..1000 in 10, n = 12", ASYMMETRIC, wide, 12, 4865, 3039),
        ("kappa = 1e-3, 81 speeds, n = 8", soft, kappa_grid, 8, 812, 902),
        ("kappa = 1e-3, 81 speeds, n = 12", soft, kappa_grid, 12, 4475, 2167),
    ]
    if "--full" in sys.argv:  # several minutes each on a quiet machine
        cases += [
            ("0..1000 in 10, n = 25", ASYMMETRIC, wide, 25, 15918, 8556),
            ("kappa = 1e-3, 81 speeds, n = 25", soft, kappa_grid, 25, 11243, 6164),
        ]
    for name, params, grid, n, before, last in cases:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            t0 = time.process_time()
            s = sweep(params, grid, n=n)
            dt = time.process_time() - t0
        print(f"pathological sweep {name}: {s.solves} full + {s.partial_solves} partial solves "
              f"(before {before}, last stop {last}), {dt:.0f} s CPU, {len(s.flutter)} flutter "
              f"intervals, {len(caught)} convergence warnings")


def ross_comparison() -> None:
    """Say whether the ROSS comparison can run (it needs ROSS, i.e. Python >= 3.13)."""
    import importlib.util

    if importlib.util.find_spec("ross") is None:
        print(f"ROSS comparison not run: ross is not importable on Python "
              f"{sys.version_info.major}.{sys.version_info.minor} (ROSS 3.1 needs >= 3.13); "
              "issue 14 quotes 72 s for ROSS against 0.8 s for g.sweep at n = 7")
    else:
        print("ROSS is importable: the ROSS side of the comparison is not part of this "
              "benchmark (see the report of issue 14)")


if __name__ == "__main__":
    default_sweep_vs_bare_loop()
    adaptive_vs_uniform()
    pool_speedup()
    if "--pathological" in sys.argv:
        pathological()
    ross_comparison()
