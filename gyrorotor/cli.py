"""Command line interface: ``gyrorotor modes|critical-speeds|campbell|stability-map|statespace``.

Examples (nondimensional units, Eq. 2.10)::

    gyrorotor critical-speeds --preset asymmetric --max-speed 80
    gyrorotor modes --preset symmetric --speed 1.5 --count 4 --json
    gyrorotor campbell --preset asymmetric --speeds 0:60:0.5 --frame inertial --plot c.png
    gyrorotor stability-map --parameter nu11 --values 0.002:0.02:0.002 --speeds 0:80:1 --csv

Every argument error prints one line ``gyrorotor: error: ...`` and exits with
status 2.  Further subcommands reuse the parent parsers :func:`model_options`,
:func:`output_options` and :func:`speeds_option`, register themselves in
:func:`build_parser` with ``set_defaults(func=...)`` and read the system with
:func:`parameters_from_args`.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
import warnings
from collections.abc import Sequence
from dataclasses import fields, replace

import numpy as np

from .params import ASYMMETRIC, SYMMETRIC, BeamTipBody

__all__ = [
    "PRESETS",
    "build_parser",
    "main",
    "model_options",
    "output_options",
    "parameters_from_args",
    "parse_range",
    "speeds_option",
]

PRESETS: dict[str, BeamTipBody] = {"symmetric": SYMMETRIC, "asymmetric": ASYMMETRIC}
_NAMES = tuple(f.name for f in fields(BeamTipBody) if f.name != "scales")


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"gyrorotor: error: {message}\n")


def parse_range(text: str) -> np.ndarray:
    """``"a:b:step"`` (inclusive of b) or ``"v1,v2,..."`` as a float array.

    An argparse ``type``: malformed text raises ``argparse.ArgumentTypeError``.

    Parameters
    ----------
    text : str
        ``start:stop:step`` with ``stop > start`` and ``step > 0``, or a
        comma-separated list of finite values.

    Returns
    -------
    ndarray

    Examples
    --------
    >>> parse_range("0:1:0.25").tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> parse_range("1,2.5").tolist()
    [1.0, 2.5]
    """
    try:
        if ":" in text:
            parts = [float(p) for p in text.split(":")]
            if len(parts) != 3:
                raise ValueError
            a, b, step = parts
            if not (math.isfinite(a) and math.isfinite(b) and step > 0 and b > a):
                raise ValueError
            count = int(math.floor((b - a) / step + 1e-9)) + 1
            return a + step * np.arange(count)
        values = np.array([float(p) for p in text.split(",")])
        if values.size == 0 or not np.all(np.isfinite(values)):
            raise ValueError
        return values
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a range 'start:stop:step' (stop > start, step > 0) "
            "or a list 'v1,v2,...'"
        ) from None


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


def output_options() -> argparse.ArgumentParser:
    """Parent parser: ``--json`` or ``--csv``, ``--out FILE`` and ``--plot FILE.png``.

    Returns
    -------
    argparse.ArgumentParser

    Examples
    --------
    >>> output_options().parse_args(["--json"]).format
    'json'
    """
    p = argparse.ArgumentParser(add_help=False)
    g = p.add_argument_group("output")
    fmt = g.add_mutually_exclusive_group()
    fmt.add_argument("--json", dest="format", action="store_const", const="json",
                     help="JSON output")
    fmt.add_argument("--csv", dest="format", action="store_const", const="csv", help="CSV output")
    g.add_argument("--out", metavar="FILE", help="write the output to FILE instead of stdout")
    g.add_argument("--plot", metavar="FILE.png", help="also save a figure")
    p.set_defaults(format="text")
    return p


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
    p.add_argument("--speeds", type=parse_range, default=parse_range(default),
                   help=f"speed grid start:stop:step or list (default {default})")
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


def _clean(value):
    """JSON-safe copy: NaN/inf -> None, numpy -> Python."""
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.ndarray):
        return _clean(value.tolist())
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value


def _emit(args: argparse.Namespace, data: dict, rows: list[list], text: str) -> None:
    if args.format == "json":
        body = json.dumps(_clean(data), indent=1) + "\n"
    elif args.format == "csv":
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerows(rows)
        body = buf.getvalue()
    else:
        body = text
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(body)
    else:
        sys.stdout.write(body)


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


def _cmd_critical(args: argparse.Namespace) -> None:
    from .discretisation import as_model
    from .modes import critical_speeds

    params = parameters_from_args(args)
    model = as_model(params, method=args.method, n=args.n, elements=args.elements)
    w = critical_speeds(model, max_speed=args.max_speed)
    data = {"critical_speeds": w}
    rows = [["critical_speed"]] + [[f"{v:.10g}"] for v in w]
    if params.scales is not None:
        data["critical_speeds_rpm"] = w * params.scales.frequency * 60 / (2 * np.pi)
    text = "".join(f"{v:.6f}\n" for v in w)
    _emit(args, data, rows, text)
    if args.plot:
        _save(_critical_plot(model, w, args.max_speed), args.plot)


def _critical_plot(model, crit: np.ndarray, max_speed: float):
    """Eigenvalues of ``(K - W^2 C) v = s M v`` versus W; they vanish at the critical speeds."""
    import matplotlib.pyplot as plt
    import scipy.linalg as sla

    speeds = np.linspace(0.0, max_speed, 201)
    count = min(model.ndof, max(4, crit.size + 2))
    s = np.array([sla.eigh(model.K - W * W * model.C, model.M, eigvals_only=True,
                           subset_by_index=[0, count - 1]) for W in speeds])
    _, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    ax.plot(speeds, s, color="tab:blue", lw=1)
    ax.plot(crit, np.zeros_like(crit), "kv", ms=6, label="critical speeds")
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_yscale("symlog", linthresh=1.0)
    ax.set_xlabel("spin speed $\\hat\\Omega$ (-)")
    ax.set_ylabel("eigenvalues of $K - \\hat\\Omega^2 C$ w.r.t. $M$ (-), symlog")
    ax.set_title(f"critical speeds: det(K - W^2 C) = 0 ({crit.size} up to {max_speed:g})")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def _cmd_modes(args: argparse.Namespace) -> None:
    from .modal import inertial_frequency
    from .modes import modes

    if args.count < 1:
        raise ValueError(f"--count={args.count} is invalid: must be >= 1")
    params = parameters_from_args(args)
    m = modes(params, args.speed, n=args.n, method=args.method, elements=args.elements)
    k = min(args.count, m.frequencies.size)
    lam, orbit, chi = m.mode_eigenvalues[:k], m.direction[:k], m.chi[:k]
    stab = m.mode_stability[:k]
    data = {"speed": m.speed, "frame": args.frame, "modes": [
        {"real": z.real, "imag": z.imag, "orbit": o, "chi": c, "stability": s}
        for z, o, c, s in zip(lam, orbit, chi, stab, strict=True)]}
    rows = [["real", "imag", "orbit", "chi", "stability"]] + [
        [f"{z.real:.10g}", f"{z.imag:.10g}", o, f"{c:.6g}", s]
        for z, o, c, s in zip(lam, orbit, chi, stab, strict=True)]
    text = "".join(f"{z.real:12.6f} {z.imag:12.6f}  {o:8s} chi={c:.4f}  {s}\n"
                   for z, o, c, s in zip(lam, orbit, chi, stab, strict=True))
    if args.frame == "inertial":
        # same rule as SpeedSweep.inertial_frequencies: w + W forward, |w - W| backward;
        # undefined (null) for unstable modes and planar or mixed orbits (except at W = 0)
        W = float(m.speed)
        defined = (stab == "stable") & ((orbit != "planar") | (W == 0))
        inertial = np.where(defined, inertial_frequency(lam.imag, W, orbit == "forward"),
                            math.nan).tolist()
        for entry, value in zip(data["modes"], inertial, strict=True):
            entry["inertial"] = value
        rows = [rows[0] + ["inertial"]] + [
            r + [f"{v:.10g}"] for r, v in zip(rows[1:], inertial, strict=True)]
        text = "".join(f"{line}  inertial={v:.6f}\n"
                       for line, v in zip(text.splitlines(), inertial, strict=True))
    _emit(args, data, rows, text)
    if args.plot:
        _save(m.plot(modes=tuple(range(min(k, 2)))), args.plot)


def _cmd_campbell(args: argparse.Namespace) -> None:
    from .sweep import sweep

    params = parameters_from_args(args)
    ex = _executor(args)
    try:
        s = sweep(params, args.speeds, n=args.n, method=args.method, elements=args.elements,
                  branches=args.branches, executor=ex)
    finally:
        if ex is not None:
            ex.shutdown()
    freq = s.frequencies_in(args.frame)
    data = {
        "frame": args.frame, "speeds": s.speeds, "labels": list(s.labels),
        "frequencies": {lab: freq[:, j] for j, lab in enumerate(s.labels)},
        "growth_rates": {lab: s.growth_rates[:, j] for j, lab in enumerate(s.labels)},
        "chi": {lab: s.chi[:, j] for j, lab in enumerate(s.labels)},
        "critical_speeds": s.critical_speeds,
        "divergence": s.divergence, "flutter": s.flutter,
        "veering": [vars(v) for v in s.veering],
        "unusual": [vars(u) for u in s.unusual],
    }
    rows = [["speed"] + list(s.labels)] + [
        [f"{w:.10g}"] + [f"{v:.10g}" for v in row] for w, row in zip(s.speeds, freq, strict=True)]
    text = "".join(
        [f"divergence {a:.6f} {b:.6f}\n" for a, b in s.divergence]
        + [f"flutter    {a:.6f} {b:.6f}\n" for a, b in s.flutter]
        + [f"veering    {v.speed:.6f} gap {v.gap:.4g} {v.lower}/{v.upper}\n" for v in s.veering]
        + [f"unusual    {u.kind} {u.start:.6f} {u.end:.6f}\n" for u in s.unusual])
    _emit(args, data, rows, text)
    if args.plot:
        _save(s.plot(frame=args.frame), args.plot)


def _cmd_map(args: argparse.Namespace) -> None:
    from .stability import stability_map

    params = parameters_from_args(args)
    ex = _executor(args)
    try:
        m = stability_map(params, args.parameter, args.values, args.speeds, n=args.n,
                          method=args.method, elements=args.elements, executor=ex)
    finally:
        if ex is not None:
            ex.shutdown()
    data = {"parameter": m.parameter, "values": m.values,
            "critical_speeds": [r.critical_speeds for r in m.results],
            "divergence": m.divergence, "flutter": m.flutter}
    rows = [["value", "kind", "start", "end"]]
    for v, r in zip(m.values, m.results, strict=True):
        rows += [[f"{v:.10g}", "divergence", f"{a:.10g}", f"{b:.10g}"] for a, b in r.divergence]
        rows += [[f"{v:.10g}", "flutter", f"{a:.10g}", f"{b:.10g}"] for a, b in r.flutter]
    text = "".join(f"{r[0]} {r[1]:10s} {r[2]} {r[3]}\n" for r in rows[1:])
    _emit(args, data, rows, text)
    if args.plot:
        _save(m.plot(), args.plot)


def build_parser() -> argparse.ArgumentParser:
    """The ``gyrorotor`` parser with one subparser per subcommand.

    Returns
    -------
    argparse.ArgumentParser

    Examples
    --------
    >>> build_parser().parse_args(["modes", "--speed", "1.5"]).command
    'modes'
    """
    from .stability import PARAMETERS

    parser = _Parser(prog="gyrorotor", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    common = [model_options(), output_options()]
    p = sub.add_parser("modes", parents=common, help="eigenvalues, orbits and chi at one speed")
    p.add_argument("--speed", type=float, required=True, help="nondimensional spin speed")
    p.add_argument("--count", type=int, default=10, help="number of modes listed (default 10)")
    p.add_argument("--frame", choices=("rotating", "inertial"), default="rotating",
                   help="inertial: also list w + W (forward) or |w - W| (backward)")
    p.set_defaults(func=_cmd_modes)
    p = sub.add_parser("critical-speeds", parents=common, help="speeds where eigenvalues vanish")
    p.add_argument("--max-speed", type=float, default=80.0, help="upper limit (default 80)")
    p.set_defaults(func=_cmd_critical)
    p = sub.add_parser("campbell", parents=common + [speeds_option()],
                       help="tracked Campbell diagram and stability regions")
    p.add_argument("--frame", choices=("rotating", "inertial"), default="rotating")
    p.add_argument("--branches", type=int, default=None,
                   help="tracked branches (default 20, or all degrees of freedom if fewer)")
    p.set_defaults(func=_cmd_campbell)
    p = sub.add_parser("stability-map", parents=common + [speeds_option("0:80:1")],
                       help="stability regions versus one parameter (Figs. 2.10, 2.11)")
    p.add_argument("--parameter", choices=PARAMETERS, required=True)
    p.add_argument("--values", type=parse_range, required=True,
                   help="parameter values start:stop:step or list")
    p.set_defaults(func=_cmd_map)
    from .cli_statespace import register as register_statespace  # issue 6

    register_statespace(sub)
    return parser


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    sys.stderr.write(f"gyrorotor: warning: {message}\n")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit status (0, or 2 after an error message).

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments without the program name (default: ``sys.argv[1:]``).

    Returns
    -------
    int

    Examples
    --------
    >>> main(["critical-speeds", "--preset", "symmetric", "--n", "6", "--max-speed", "2",
    ...       "--json"])  # doctest: +ELLIPSIS
    {...}
    0
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with warnings.catch_warnings():  # one line per distinct warning, no source line
            warnings.simplefilter("default")
            warnings.showwarning = _show_warning
            args.func(args)
    except (ValueError, TypeError, OSError) as exc:
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        sys.stderr.write(f"gyrorotor: error: {message}\n")
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
