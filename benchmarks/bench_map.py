"""Process-pool speed-up of a stability map (issue 14: >= 1.7x with 2 workers above 10 s).

A map of ``alpha`` over P values (asymmetric preset, n = 12, 40 speeds on 0..40) is run
side by side in one process, interleaved ``REPEAT`` times (best time of each):

- serial;
- one pool task per value (what ``stability_map`` did before; ``--per-value``);
- the chunked pool of ``stability_map`` (``CHUNKS_PER_WORKER`` contiguous blocks per
  worker), in a pool that is already warm and in a fresh pool whose start-up (two
  processes importing gyrorotor and scipy) is timed too.

It prints wall times, the speed-ups, whether the results are identical, and the load
average (a speed-up on 2 shared cores means little when other work runs).

Run: ``OMP_NUM_THREADS=1 python benchmarks/bench_map.py [P ...] [--per-value]``.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time  # noqa: E402
import warnings  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402

import numpy as np  # noqa: E402

from gyrorotor import ASYMMETRIC  # noqa: E402
from gyrorotor.analysis.stability import _one_value, stability_map  # noqa: E402

SPEEDS = np.linspace(0.0, 40.0, 40)
N = 12
WORKERS = 2
REPEAT = 2  # interleaved repetitions; the best time of each variant counts


def _same(a, b) -> bool:
    return all(
        x.regions == y.regions
        and np.array_equal(x.critical_speeds, y.critical_speeds)
        and x.solves == y.solves
        for x, y in zip(a.results, b.results, strict=True)
    )


def _per_value(ex: ProcessPoolExecutor, values: np.ndarray) -> list:
    args = (SPEEDS, "galerkin", N, 60, 20)
    futures = [ex.submit(_one_value, ASYMMETRIC, "alpha", float(v), *args) for v in values]
    return [f.result() for f in futures]


def run(size: int, per_value: bool, repeat: int) -> None:
    """Serial and pooled runs interleaved ``repeat`` times; the best time of each is kept."""
    values = np.linspace(1.0, 3.0, size)
    load0 = os.getloadavg()[0]
    best = {"serial": np.inf, "warm": np.inf, "cold": np.inf, "old": np.inf}
    same = True
    for _ in range(repeat):
        t0 = time.perf_counter()
        serial = stability_map(ASYMMETRIC, "alpha", values, SPEEDS, n=N)
        best["serial"] = min(best["serial"], time.perf_counter() - t0)
        t0 = time.perf_counter()
        with ProcessPoolExecutor(WORKERS) as ex:  # fresh pool: start-up included
            cold = stability_map(ASYMMETRIC, "alpha", values, SPEEDS, n=N, executor=ex)
            best["cold"] = min(best["cold"], time.perf_counter() - t0)
            t0 = time.perf_counter()
            warm = stability_map(ASYMMETRIC, "alpha", values, SPEEDS, n=N, executor=ex)
            best["warm"] = min(best["warm"], time.perf_counter() - t0)
            if per_value:
                t0 = time.perf_counter()
                old = _per_value(ex, values)
                best["old"] = min(best["old"], time.perf_counter() - t0)
                same = same and [r.regions for r in old] == [r.regions for r in serial.results]
        same = same and _same(serial, cold) and _same(serial, warm)
    t = best
    print(f"map of {size:3d} values: serial {t['serial']:6.2f} s | chunked pool warm "
          f"{t['warm']:6.2f} s ({t['serial'] / t['warm']:4.2f}x), fresh pool {t['cold']:6.2f} s "
          f"({t['serial'] / t['cold']:4.2f}x)"
          + (f" | per-value tasks {t['old']:6.2f} s ({t['serial'] / t['old']:4.2f}x)"
             if per_value else "")
          + f" | identical: {same} | load {load0:.1f}-{os.getloadavg()[0]:.1f}", flush=True)


if __name__ == "__main__":
    warnings.simplefilter("ignore")  # n = 12 maps warn about their (true) error estimates
    sizes = [int(a) for a in sys.argv[1:] if not a.startswith("--")] or [2, 8, 24, 40]
    print(f"stability map (alpha, ASYMMETRIC, n = {N}, {SPEEDS.size} speeds), "
          f"{WORKERS} workers on {os.cpu_count()} cores")
    for size in sizes:
        run(size, "--per-value" in sys.argv, REPEAT)
