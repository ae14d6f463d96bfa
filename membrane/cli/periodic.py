"""``membrane frequency-response``: the periodic response to DC + AC voltage (issue 17).

Example::

    membrane frequency-response --chi 1 --phi-dc 0.2 --phi-ac 0.01 --omega 0.2:3:0.01 \
        --damping 0.05 --plot frc.png --csv

``--omega START:STOP:STEP`` gives the range and the resolution (the largest
continuation step is STEP); the curve is followed through its folds, so its
points are not on the grid.  With ``--physical`` (a membrane with SI scales)
the same can be given in engineering units: ``--frequency-hz START:STOP:STEP``
instead of ``--omega`` and ``--dc-kv``/``--ac-kv`` instead of
``--phi-dc``/``--phi-ac``; they are converted through the membrane's scales
(``gyromembrane.units.hz`` and ``kilovolts``), exactly as the library does.
Each row is one orbit: omega, amplitude, min/max stretch, stability, largest
multiplier modulus, the error estimate and the harmonics H used (and the
frequency in Hz with ``--physical``).  Folds and period doublings are
rows of their own (``point`` column).
"""

from __future__ import annotations

import argparse
import math

__all__ = ["register", "run_frequency_response"]


def _range(text: str, flag: str = "--omega") -> tuple[float, float, float]:
    parts = text.split(":")
    if len(parts) != 3:
        raise ValueError(f"{flag} must be START:STOP:STEP, got {text!r}")
    try:
        lo, hi, step = (float(p) for p in parts)
    except ValueError:
        raise ValueError(f"{flag} must be three numbers START:STOP:STEP, got {text!r}") from None
    if not (0 < lo < hi and 0 < step <= hi - lo and all(map(math.isfinite, (lo, hi, step)))):
        raise ValueError(f"{flag} needs 0 < START < STOP and 0 < STEP <= STOP - START, got "
                         f"{text!r}")
    return lo, hi, step


def _physical(args: argparse.Namespace, mem) -> tuple[object, object, tuple[object, object],
                                                       int]:
    """phi_dc, phi_ac, the Omega range and the points from the flags.

    kV and Hz become ``gyromembrane.units`` Quantities, converted by the library
    through ``mem.scales``."""
    from gyromembrane.cli import CliError
    from gyromembrane.units import hz, kilovolts

    si = [f for f, v in (("--dc-kv", args.dc_kv), ("--ac-kv", args.ac_kv),
                         ("--frequency-hz", args.frequency_hz)) if v is not None]
    if si and mem.scales is None:
        raise CliError(f"{', '.join(si)} need --physical (a nondimensional membrane has no "
                       "voltage or time scale); use --phi-dc/--phi-ac/--omega")
    phi_dc = args.phi_dc if args.dc_kv is None else kilovolts(args.dc_kv)
    phi_ac = args.phi_ac if args.ac_kv is None else kilovolts(args.ac_kv)
    if args.frequency_hz is None:
        lo, hi, step = _range(args.omega or "0.2:3:0.01")
        omega = (lo, hi)
    else:
        lo, hi, step = _range(args.frequency_hz, "--frequency-hz")
        omega = (hz(lo), hz(hi))
    return phi_dc, phi_ac, omega, max(10, int(math.ceil((hi - lo) / step)))


def register(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``frequency-response`` subcommand to the ``membrane`` parser.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``membrane`` parser's subparsers.

    Returns
    -------
    argparse.ArgumentParser

    Examples
    --------
    >>> from membrane.cli.app import build_parser
    >>> args = build_parser().parse_args(["frequency-response", "--phi-dc", "0.2",
    ...                                   "--phi-ac", "0.01"])
    >>> args.omega, args.frequency_hz, args.func.__name__
    (None, None, '_cmd_frequency_response')
    """
    from gyromembrane.cli import add_output_options
    from membrane.cli.common import model_options

    text = "periodic response to phi_dc + phi_ac cos(Omega tau): frequency-response curve"
    p = sub.add_parser("frequency-response", help=text, description=text)
    model_options(p)
    dc = p.add_mutually_exclusive_group(required=True)
    dc.add_argument("--phi-dc", type=float, help="DC voltage (nondimensional)")
    dc.add_argument("--dc-kv", type=float, help="DC voltage in kV (with --physical)")
    ac = p.add_mutually_exclusive_group(required=True)
    ac.add_argument("--phi-ac", type=float, help="AC amplitude (nondimensional)")
    ac.add_argument("--ac-kv", type=float, help="AC amplitude in kV (with --physical)")
    om = p.add_mutually_exclusive_group()
    om.add_argument("--omega", default=None,
                    help="START:STOP:STEP of Omega, rad per unit tau (default 0.2:3:0.01)")
    om.add_argument("--frequency-hz", default=None,
                    help="START:STOP:STEP of the forcing frequency in Hz (with --physical)")
    p.add_argument("--harmonics", type=int, default=20, help="harmonics H at the start "
                   "(default 20; raised along the curve where needed, up to 3x)")
    add_output_options(p, "figure: the frequency-response curve")
    p.set_defaults(func=_cmd_frequency_response)
    return p


def _cmd_frequency_response(args: argparse.Namespace):
    from membrane.cli.common import _meta, _table, membrane_from_args

    mem = membrane_from_args(args)
    rows, ax = run_frequency_response(args, mem)
    return _table(rows, _meta(args, mem)), ax


def run_frequency_response(args: argparse.Namespace, mem) -> tuple[list[dict], object]:
    """Compute the curve for parsed ``args`` on ``mem``; returns (rows, axes or None).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``phi_dc``, ``phi_ac``, ``omega``, ``harmonics``, ``plot``).
    mem : CircularMembrane
        The membrane built from the model options.

    Examples
    --------
    >>> import argparse, membrane as m
    >>> args = argparse.Namespace(phi_dc=0.2, phi_ac=0.01, omega="1:1.5:0.05", harmonics=6,
    ...                           plot=None, dc_kv=None, ac_kv=None, frequency_hz=None)
    >>> rows, _ = run_frequency_response(args, m.CircularMembrane(m.Gent(), 1.0, damping=0.05))
    >>> rows[0]["point"], rows[0]["stable"]
    ('orbit', True)
    """
    from membrane.periodic.branch import frequency_response

    phi_dc, phi_ac, omega, points = _physical(args, mem)
    if args.harmonics < 1:
        raise ValueError(f"--harmonics must be >= 1, got {args.harmonics}")
    if mem.damping <= 0:  # undamped, the curve runs into a resonance and never ends
        raise ValueError("frequency-response needs --damping > 0 (e.g. --damping 0.02): "
                         "undamped, the amplitude grows without bound at the resonances")
    frc = frequency_response(mem, phi_dc, phi_ac, omega=omega,
                             harmonics=args.harmonics, points=points)
    hz = None
    if mem.scales is not None:
        hz = 1.0 / (2 * math.pi * mem.scales.time)
    rows = []
    rho = abs(frc.multipliers).max(axis=1)
    for i in range(frc.n_points):
        row = {"point": "orbit", "omega": float(frc.omega[i]),
               "amplitude": float(frc.amplitude[i]), "min_stretch": float(frc.min_stretch[i]),
               "max_stretch": float(frc.max_stretch[i]), "stable": bool(frc.stable[i]),
               "max_multiplier": float(rho[i]), "error": float(frc.error[i]),
               "harmonics": int(frc.harmonics[i])}
        if hz is not None:
            row["frequency_hz"] = row["omega"] * hz
        rows.append(row)
    for pt in (*frc.folds, *frc.period_doublings):
        row = {"point": pt.kind, "omega": pt.value, "amplitude": pt.amplitude}
        if hz is not None:
            row["frequency_hz"] = pt.value * hz
        rows.append(row)
    return rows, frc.plot() if args.plot else None
