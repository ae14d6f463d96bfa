"""ROSS comparison (issue 14): a 200-speed Campbell diagram at equal accuracy.

The system is the axisymmetric aluminium tube of the demo (outer/inner diameter
12/6 mm, L = 80 mm, clamped) with a rigid tip disk (diameter 30 mm, 10 mm long).
Both tools compute the six lowest inertial-frame frequencies at 200 speeds up to
60,000 rpm, each at the smallest resolution that meets 1e-4 on them (ROSS: the
number of shaft elements; gyrorotor: ``n="auto"`` with ``tol=1e-4``).  Printed:
the time of each (ROSS's import and first-call JIT separately), their ratio, and
the largest relative difference between the two answers.

ROSS runs in its own interpreter, because ROSS 3.x needs Python >= 3.13 while this
project runs on 3.11 (ROSS 2.3 installs on 3.11 only with ``plotly<6``).  Pass it
with ``--ross-python PATH``; without one, or if ``import ross`` fails there, the
comparison is skipped with a message.

ROSS's bearings have no rotational stiffness, so the clamp is two very stiff
bearings at the ends of a 0.1 mm stub of the tube before the root; the disk sits at
its mass centre at the end of a massless, 1000 times stiffer stub of the disk's
length/2, with its mass and inertias about that centre (the rigid body of this
project's model).

Run: ``OMP_NUM_THREADS=1 python benchmarks/bench_ross.py --ross-python /path/to/python``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

E, G, RHO, NU = 68.9e9, 26e9, 2710.0, 0.325
OUTER, INNER, LENGTH = 12e-3, 6e-3, 0.08
DISK_D, DISK_L = 30e-3, 10e-3
SPEEDS_RPM = np.linspace(0.0, 60000.0, 200)
COUNT = 6
TOL = 1e-4


def _child(spec: dict) -> None:
    """Run inside ROSS's interpreter: time ROSS and print JSON (no project imports)."""
    t0 = time.perf_counter()
    import warnings

    warnings.filterwarnings("ignore")
    import ross as rs

    t_import = time.perf_counter() - t0
    steel_like = rs.Material(name="tube", rho=spec["rho"], E=spec["E"], G_s=spec["G"])
    stiff = rs.Material(name="stub", rho=1e-6, E=1e3 * spec["E"], G_s=1e3 * spec["G"])
    m, Id, Ip = spec["disk"]

    def rotor(elements: int) -> rs.Rotor:
        h = spec["length"] / elements
        shaft = [rs.ShaftElement(L=1e-4, idl=spec["inner"], odl=spec["outer"], material=stiff,
                                 shear_method_calc="cowper")]
        shaft += [rs.ShaftElement(L=h, idl=spec["inner"], odl=spec["outer"], material=steel_like,
                                  shear_method_calc="cowper") for _ in range(elements)]
        shaft.append(rs.ShaftElement(L=0.5 * spec["disk_l"], idl=0.0, odl=spec["disk_d"],
                                     material=stiff, shear_method_calc="cowper"))
        disk = rs.DiskElement(n=elements + 2, m=m, Id=Id, Ip=Ip)
        k = 1e14
        bearings = [rs.BearingElement(n=0, kxx=k, kyy=k, cxx=0.0),
                    rs.BearingElement(n=1, kxx=k, kyy=k, cxx=0.0)]
        return rs.Rotor(shaft, [disk], bearings)

    speeds = np.asarray(spec["speeds"])
    t0 = time.perf_counter()
    rotor(4).run_campbell(speeds[:2], frequencies=spec["count"])  # JIT and caches
    t_first = time.perf_counter() - t0

    extra = spec["count"] + 6  # ROSS's axial and torsional modes come too: dropped below

    def bending(camp) -> np.ndarray:
        """The lowest bending (whirling) frequencies per speed; whirl is NaN for the others."""
        wd, whirl = np.asarray(camp.wd), np.asarray(camp.whirl_values, dtype=float)
        out = np.full((wd.shape[0], spec["count"]), np.nan)
        for i in range(wd.shape[0]):
            w = np.sort(wd[i][np.isfinite(whirl[i])])[: spec["count"]]
            out[i, : w.size] = w
        return out

    def lowest(r, w) -> np.ndarray:
        return bending(r.run_campbell(np.atleast_1d(w), frequencies=extra))[0]

    probe = [0.0, float(speeds[-1])]
    ref = {w: lowest(rotor(80), w) for w in probe}  # the reference resolution
    chosen = None
    for elements in (10, 15, 20, 30, 40, 60):
        r = rotor(elements)
        err = max(float(np.max(np.abs(lowest(r, w) / ref[w] - 1.0))) for w in probe)
        if err <= spec["tol"]:
            chosen = elements
            break
    chosen = chosen or 60
    r = rotor(chosen)
    t0 = time.perf_counter()
    camp = r.run_campbell(speeds, frequencies=extra)
    t_campbell = time.perf_counter() - t0
    print(json.dumps({"import": t_import, "first": t_first, "elements": chosen,
                      "error": err, "campbell": t_campbell, "wd": bending(camp).tolist(),
                      "all": np.asarray(camp.wd).tolist(), "version": rs.__version__}))


def _gyrorotor() -> tuple[float, np.ndarray, str]:
    """Time ``g.sweep`` on the same system; the six lowest inertial frequencies in rad/s."""
    import warnings

    import gyrorotor as g

    params = g.BeamTipBody.from_geometry(
        g.CircularTube(OUTER, INNER), LENGTH, g.Material(E, G, RHO, poisson=NU),
        g.Cylinder(DISK_L, DISK_D, RHO),
    )
    g.sweep(params, g.rpm(SPEEDS_RPM[:3]), n=6, tol=None)  # warm imports and caches
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t0 = time.perf_counter()
        s = g.sweep(params, g.rpm(SPEEDS_RPM), n="auto", tol=TOL, branches=COUNT + 4)
        t = time.perf_counter() - t0
    w = s.inertial_frequencies * params.scales.frequency
    return t, np.sort(w, axis=1)[:, :COUNT], s.resolution


def _disk() -> tuple[float, float, float]:
    import gyrorotor as g

    body = g.Cylinder(DISK_L, DISK_D, RHO)
    j11, _, j33 = body.inertia
    return body.mass, j11, j33


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ross-python", help="interpreter with ross importable")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    parser.add_argument("--cache", help="JSON file keeping ROSS's result (reused if present)")
    args = parser.parse_args()
    if args.child:
        _child(json.loads(args.child))
        return
    t_g, w_g, resolution = _gyrorotor()
    print(f"gyrorotor: 200-speed Campbell diagram (g.sweep, n='auto' at tol={TOL:g} -> "
          f"{resolution}) in {t_g:.2f} s")
    if not args.ross_python:
        print("ROSS comparison not run: pass --ross-python PATH (an interpreter where ross is "
              "importable; ROSS 3.x needs Python >= 3.13)")
        return
    spec = {"rho": RHO, "E": E, "G": G, "outer": OUTER, "inner": INNER, "length": LENGTH,
            "disk_d": DISK_D, "disk_l": DISK_L, "disk": _disk(),
            "speeds": (SPEEDS_RPM * np.pi / 30).tolist(), "count": COUNT, "tol": TOL}
    if args.cache and os.path.exists(args.cache):
        with open(args.cache) as f:
            r = json.load(f)
    else:
        proc = subprocess.run([args.ross_python, __file__, "--child", json.dumps(spec)],
                              capture_output=True, text=True, check=False)
        lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("{")]
        if proc.returncode != 0 or not lines:
            err = proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else "no output"
            print(f"ROSS comparison not run: the ROSS interpreter failed ({err})")
            return
        r = json.loads(lines[-1])
        if args.cache:
            with open(args.cache, "w") as f:
                json.dump(r, f)
    # ROSS marks some bending modes at some speeds as non-whirling (NaN): compare each of
    # this project's frequencies with the nearest of all ROSS frequencies at that speed
    w_all = np.asarray(r["all"])
    rel = np.min(np.abs(w_g[:, :, None] / w_all[:, None, :] - 1.0), axis=2)
    diff = float(np.nanmax(rel))
    k, j = np.unravel_index(int(np.nanargmax(rel)), rel.shape)
    print(f"  largest difference at {SPEEDS_RPM[k]:.0f} rpm, mode {j + 1}: gyrorotor "
          f"{w_g[k].round(1).tolist()} rad/s, ROSS {np.sort(w_all[k]).round(1).tolist()} rad/s")
    rest = np.asarray(r["wd"])[0].round(1).tolist()
    print(f"  at rest: gyrorotor {w_g[0].round(1).tolist()}, ROSS {rest} rad/s")
    met = "meet" if r["error"] <= TOL else "do not yet meet"
    print(f"ROSS {r['version']}: {r['elements']} shaft elements {met} {TOL:g} against 80 "
          f"(error {r['error']:.1e}); import {r['import']:.1f} s, first call {r['first']:.1f} s, "
          f"Campbell diagram {r['campbell']:.1f} s")
    print(f"  ratio ROSS / gyrorotor: {r['campbell'] / t_g:.0f}x (Campbell diagrams alone); "
          f"largest relative difference of a gyrorotor frequency from the nearest ROSS one "
          f"(over the six frequencies and 200 speeds) {diff:.1e}")


if __name__ == "__main__":
    sys.exit(main())
