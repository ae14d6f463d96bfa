"""``gyrorotor solid``: the 3-D rotating-frame model of a Table 2.1 system.

Example::

    gyrorotor solid --preset asymmetric --element-size 1e-3 --speeds 0:60:0.5 \\
        --plot campbell.png --json

Prints the stationary modes (Hz, kinds), the critical speeds and the
divergence, flutter and veering found on the speed grid (nondimensional,
beam scale of Eq. 2.10).  Needs the ``solid`` extra (scikit-fem).
"""

from __future__ import annotations

import argparse

import numpy as np

from gyrorotor.cli.common import _emit, _save, output_options, speeds_option

__all__ = ["register", "run_solid", "system"]


def system(preset: str):
    """Section and tip body of a Table 2.1 system (ERRATA.md), SI units.

    Parameters
    ----------
    preset : {"symmetric", "asymmetric"}
        System.

    Returns
    -------
    (RectangularTube, Prism)

    Examples
    --------
    >>> system("asymmetric")[0].outer2
    0.0125
    """
    from gyrorotor.model.params import table_2_1_geometry

    if preset not in ("symmetric", "asymmetric"):
        raise ValueError(f"preset={preset!r} is unknown; valid: 'symmetric', 'asymmetric'")
    return table_2_1_geometry(preset)


def register(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``solid`` subcommand to ``sub``.

    Parameters
    ----------
    sub : argparse subparsers
        From ``parser.add_subparsers``.

    Returns
    -------
    argparse.ArgumentParser

    Examples
    --------
    >>> from gyrorotor.cli.app import build_parser
    >>> build_parser().parse_args(["solid", "--element-size", "4e-3"]).element_size
    0.004
    """
    p = sub.add_parser("solid", parents=[output_options(), speeds_option("0:60:0.5")],
                       help="3-D rotating-frame solid model (Chapter 4; needs scikit-fem)")
    p.add_argument("--preset", choices=("symmetric", "asymmetric"), default="asymmetric")
    p.add_argument("--element-size", type=float, default=2e-3, help="element size in m")
    p.add_argument("--element", choices=("hex27", "hex20"), default="hex20")
    p.add_argument("--count", type=int, default=8, help="modes and branches (default 8)")
    p.add_argument("--modes", type=int, default=30, help="stationary modes of the reduction")
    p.add_argument("--tip", choices=("rigid", "elastic"), default="rigid",
                   help="rigid tip body tied to the end face, or a stiff elastic block")
    p.add_argument("--solver", choices=("auto", "pardiso", "cholmod", "superlu"), default="auto",
                   help="sparse factorisation of K (auto: PARDISO, CHOLMOD, SuperLU)")
    p.set_defaults(func=run_solid)
    return p


def run_solid(args: argparse.Namespace) -> None:
    """Run the ``solid`` subcommand with parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed by :func:`gyrorotor.cli.app.build_parser`.

    Examples
    --------
    >>> from gyrorotor.cli.app import main
    >>> main(["solid", "--element-size", "8e-3", "--speeds", "0:2:1", "--count", "2",
    ...       "--modes", "10", "--csv"])  # doctest: +ELLIPSIS
    quantity,value
    mode 1 (bending-1) Hz,...
    0
    """
    from gyrorotor.model.geometry import Material
    from gyrorotor.solid.model import SolidModel

    section, body = system(args.preset)
    model = SolidModel.from_geometry(section, 0.08, Material(68.9e9, 26e9, 2710.0), body,
                                     element_size=args.element_size, element=args.element,
                                     tip=args.tip, solver=args.solver)
    modes = model.stationary_modes(args.count)
    crit = model.critical_speeds(args.count, modes=args.modes)
    camp = model.campbell(args.speeds, count=args.count, modes=args.modes)
    s = camp.sweep
    data = {
        "preset": args.preset, "element_size": args.element_size, "ndof": model.matrices.ndof,
        "tip": args.tip, "solver": model.matrices.solver,
        "frequencies_hz": modes.frequencies_hz, "frequencies": modes.frequencies,
        "kinds": list(modes.kinds), "critical_speeds": crit,
        "critical_speeds_hz": crit * model.frequency_scale / (2 * np.pi),
        "divergence": [list(d) for d in s.divergence], "flutter": [list(f) for f in s.flutter],
        "veering": [{"speed": v.speed, "gap": v.gap, "lower": v.lower, "upper": v.upper}
                    for v in s.veering],
    }
    rows = [["quantity", "value"]]
    rows += [[f"mode {k + 1} ({kind}) Hz", f"{f:.6g}"]
             for k, (f, kind) in enumerate(zip(modes.frequencies_hz, modes.kinds, strict=True))]
    rows += [[f"critical speed {k + 1}", f"{c:.6g}"] for k, c in enumerate(crit)]
    rows += [["sparse solver", model.matrices.solver]]
    rows += [["divergence", " ".join(f"{a:.6g}-{b:.6g}" for a, b in s.divergence)],
             ["flutter", " ".join(f"{a:.6g}-{b:.6g}" for a, b in s.flutter)]]
    text = "\n".join(f"{a}: {b}" for a, b in rows[1:]) + "\n"
    if args.plot:
        _save(camp.plot("rotating"), args.plot)
    _emit(args, data, rows, text)
