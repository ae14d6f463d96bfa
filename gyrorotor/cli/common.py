"""Shared pieces of the ``gyrorotor`` subcommands: parent parsers, ranges, output.

Subcommands reuse the parent parsers :func:`model_options`, :func:`output_options`
and :func:`speeds_option`, read the system with :func:`parameters_from_args` and
write tables, JSON or CSV with :func:`_emit`.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import fields, replace

import numpy as np

from gyromembrane.cli import CliError, Table, range_type
from gyromembrane.cli import output_options as _output_options
from gyrorotor.model.params import ASYMMETRIC, SYMMETRIC, BeamTipBody

__all__ = [
    "CLI_MAX_SPEED",
    "PRESETS",
    "check_size",
    "model_options",
    "output_options",
    "parameters_from_args",
    "parse_range",
    "speed_type",
    "speeds_option",
    "speeds_type",
]

PRESETS: dict[str, BeamTipBody] = {"symmetric": SYMMETRIC, "asymmetric": ASYMMETRIC}
_NAMES = tuple(f.name for f in fields(BeamTipBody) if f.name != "scales")

parse_range = range_type("range")
parse_range.__doc__ = """``"start:stop:step"`` (inclusive) or ``"v1,v2,..."``, as an argparse type.

See :func:`gyromembrane.cli.parse_range`.

Examples
--------
>>> parse_range("0:1:0.25").tolist()
[0.0, 0.25, 0.5, 0.75, 1.0]
"""

#: Largest |spin speed| the CLI accepts: W^2 K must stay far from overflow and the
#: eigenvalues (of the order of W) far from the round-off of the stiffness terms.
CLI_MAX_SPEED = 1e6  # stricter than gyrorotor._checks.MAX_SPEED (1e50): CLI speeds are user input
#: Largest Galerkin ``--n`` / FEM ``--elements`` (the eigen-solve is O(n^3) in time).
MAX_N, MAX_ELEMENTS = 400, 2000


def speed_type(flag: str):
    """An argparse ``type``: a finite speed with ``|W| <= CLI_MAX_SPEED``, named ``flag``.

    Parameters
    ----------
    flag : str
        Flag name used in messages.

    Returns
    -------
    callable

    Examples
    --------
    >>> speed_type("--speed")("1.5")
    1.5
    """

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(value) or abs(value) > CLI_MAX_SPEED:
            raise argparse.ArgumentTypeError(
                f"{text} is out of range: |speed| <= {CLI_MAX_SPEED:g} (nondimensional)")
        return value

    parse.__name__ = "speed"
    return parse


def speeds_type(flag: str):
    """An argparse ``type``: a :func:`parse_range` speed grid within ``CLI_MAX_SPEED``.

    Parameters
    ----------
    flag : str
        Flag name used in messages.

    Returns
    -------
    callable

    Examples
    --------
    >>> speeds_type("--speeds")("0:1:0.5").tolist()
    [0.0, 0.5, 1.0]
    """
    grid = range_type(flag)

    def parse(text: str) -> np.ndarray:
        values = grid(text)
        if np.abs(values).max() > CLI_MAX_SPEED:
            raise argparse.ArgumentTypeError(
                f"{text} is out of range: |speed| <= {CLI_MAX_SPEED:g} (nondimensional)")
        return values

    parse.__name__ = "range"
    return parse


def check_size(args: argparse.Namespace) -> None:
    """Reject ``--n``/``--elements`` beyond what memory and time allow, naming the flag.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed :func:`model_options`.

    Raises
    ------
    CliError

    Examples
    --------
    >>> check_size(model_options().parse_args(["--n", "8"]))
    """
    fem = getattr(args, "method", "galerkin") == "fem"
    flag, value, limit = (("--elements", args.elements, MAX_ELEMENTS) if fem
                          else ("--n", args.n, MAX_N))
    if value < 1:
        raise CliError(f"{flag.lstrip('-')}={value} is invalid: must be >= 1")
    if value > limit:
        states = 8 * value if not fem else 20 * value  # 2 x (4 n or 10 elements) dofs
        gib = 4 * 16 * states**2 / 2**30  # about four complex state-size matrices
        raise CliError(f"{flag}={value} is too large: at most {limit} (the eigen-solve of "
                       f"{states} states would need about {gib:.3g} GiB)")


def _assignment(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep:
        raise argparse.ArgumentTypeError(f"{text!r} is not of the form name=value")
    if name not in _NAMES:
        raise argparse.ArgumentTypeError(
            f"unknown parameter {name!r}; valid names: {', '.join(_NAMES)}"
        )
    try:
        return name, float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: value {value!r} is not a number") from None


def model_options() -> argparse.ArgumentParser:
    """Parent parser: ``--preset``, repeatable ``--set name=value``, ``--n``, ``--method``,
    ``--elements``.

    Returns
    -------
    argparse.ArgumentParser

    Examples
    --------
    >>> model_options().parse_args(["--set", "nu11=0.014"]).assignments
    [('nu11', 0.014)]
    """
    p = argparse.ArgumentParser(add_help=False)
    g = p.add_argument_group("system")
    g.add_argument("--preset", choices=sorted(PRESETS), default="asymmetric",
                   help="parameter set of Sec. 2.3 (default: asymmetric)")
    g.add_argument("--set", dest="assignments", action="append", type=_assignment, default=[],
                   metavar="NAME=VALUE", help="override a parameter, e.g. nu11=0.014 (repeatable)")
    g.add_argument("--n", type=int, default=25, help="Galerkin functions per field (default 25)")
    g.add_argument("--method", choices=("galerkin", "fem"), default="galerkin")
    g.add_argument("--elements", type=int, default=60, help="finite elements (--method fem)")
    return p


def output_options(plot: str = "also save a figure (format from the extension)"
                   ) -> argparse.ArgumentParser:
    """Parent parser: ``--json`` or ``--csv``, ``--out FILE`` and ``--plot FILE.png``.

    The shared :func:`gyromembrane.cli.output_options`.

    Parameters
    ----------
    plot : str
        Help text of ``--plot``.

    Returns
    -------
    argparse.ArgumentParser

    Examples
    --------
    >>> output_options().parse_args(["--json"]).format
    'json'
    """
    return _output_options(plot)


def speeds_option(default: str = "0:80:0.5") -> argparse.ArgumentParser:
    """Parent parser: ``--speeds start:stop:step`` (nondimensional) and ``--workers``.

    Parameters
    ----------
    default : str
        Default speed grid, in :func:`parse_range` syntax.

    Returns
    -------
    argparse.ArgumentParser

    Examples
    --------
    >>> speeds_option("0:1:0.5").parse_args([]).speeds.tolist()
    [0.0, 0.5, 1.0]
    """
    p = argparse.ArgumentParser(add_help=False)
    p.add_argument("--speeds", type=speeds_type("--speeds"), default=parse_range(default),
                   help=f"nondimensional speed grid start:stop:step or list v1,v2,... "
                   f"(default {default})")
    p.add_argument("--workers", type=int, default=0,
                   help="process-pool workers (default 0: serial)")
    return p


def parameters_from_args(args: argparse.Namespace) -> BeamTipBody:
    """The system of ``args``: ``PRESETS[args.preset]`` with every ``--set`` applied.

    Raises ValueError (from :class:`BeamTipBody` validation) for invalid values.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``preset`` and ``assignments`` (:func:`model_options`).

    Returns
    -------
    BeamTipBody

    Examples
    --------
    >>> args = model_options().parse_args(["--preset", "symmetric", "--set", "d=0"])
    >>> parameters_from_args(args).d
    0.0
    """
    params = PRESETS[args.preset]
    for name, value in args.assignments:
        params = replace(params, **{name: value})
    return params


def _emit(args: argparse.Namespace, data: dict, rows: list[list], text: str) -> None:
    """Write ``data`` (JSON), ``rows`` (CSV, first row the header) or ``text`` now.

    Kept for subcommands written before :class:`gyromembrane.cli.Table`; new
    subcommands return a ``Table`` from ``run(args)`` instead.  The output is
    written by :func:`gyromembrane.cli.run_command` once the computation is done
    (native output is kept off the terminal until then).
    """
    args._table = Table(list(rows[0]) if rows else [], [list(r) for r in rows[1:]], data=data,
                        text=text)


def _executor(args: argparse.Namespace):
    if args.workers < 0:
        raise ValueError(f"--workers={args.workers} is invalid: must be >= 0")
    if args.workers == 0:
        return None
    from concurrent.futures import ProcessPoolExecutor

    return ProcessPoolExecutor(max_workers=args.workers)


def _save(fig_or_ax, path: str) -> None:
    ax = np.asarray(fig_or_ax, dtype=object).ravel()[0]
    ax.figure.savefig(path, dpi=120)
