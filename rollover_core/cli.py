"""The engineer's command line: ``python -m rollover_core bump|sweep|critical``.

Variables are the thesis' tuneable ones (eq. 32–33) as NAME=VALUE in metres and
kilograms; the standard setup fills in the rest.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys

import numpy as np

from .batch import bump_batch, critical_thesis_variable, thesis_arrays
from .bump import FORMULATIONS, bump_response
from .critical import critical_bump_height
from .errors import InputError
from .rigid_unit import THESIS_STANDARD, thesis_unit


class UsageError(Exception):
    """Bad command-line input: reported on one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(message)


def parse_assignments(items: list[str]) -> dict[str, float]:
    """NAME=VALUE pairs of thesis variables, as floats."""
    values = {}
    for item in items:
        name, sep, text = item.partition("=")
        if not sep or not name:
            raise UsageError(f"expected NAME=VALUE, got {item!r}")
        if name not in THESIS_STANDARD:
            raise UsageError(f"unknown variable {name!r}; expected one of {', '.join(THESIS_STANDARD)}")
        try:
            value = float(text)
        except ValueError:
            raise UsageError(f"{name}: {text!r} is not a number") from None
        if not math.isfinite(value):
            raise UsageError(f"{name}: must be a finite number")
        values[name] = value
    return values


def _variables(items: list[str]) -> dict[str, float]:
    return {**THESIS_STANDARD, **parse_assignments(items)}


def _bump_summary(variables: dict, formulation: str) -> dict:
    unit = thesis_unit(**variables)
    result = bump_response(unit, variables["dz"], formulation)
    critical = critical_bump_height(unit, formulation)
    return {
        "phi0_deg": result.phi0_deg,
        "phi1_deg": result.phi1_deg,
        "phi2_deg": result.phi2_deg,
        "rollover": result.rollover,
        "critical_dz_m": critical if math.isfinite(critical) else None,
        "formulation": formulation,
    }


def run_bump(args) -> int:
    summary = _bump_summary(_variables(args.assignments), args.formulation)
    if args.json:
        print(json.dumps(summary))
        return 0
    critical = summary["critical_dz_m"]
    print(f"formulation    {summary['formulation']}")
    print(f"phi0           {summary['phi0_deg']:.3f} deg")
    print(f"phi1           {summary['phi1_deg']:.3f} deg")
    print(f"phi2           {summary['phi2_deg']:.3f} deg")
    print(f"rollover       {'yes' if summary['rollover'] else 'no'}")
    print(f"critical dz    {'none up to 1 m' if critical is None else f'{critical:.4f} m'}")
    return 0


def sweep_table(variable: str, values: np.ndarray, fixed: dict, formulation: str) -> dict:
    """ϕ1 and ϕ2 of the bump against one variable, all in one batch."""
    arrays = thesis_arrays(**{**fixed, variable: values})
    out = bump_batch(**arrays, formulation=formulation)
    return {
        variable: values,
        "phi1_deg": out["phi1_deg"],
        "phi2_deg": out["phi2_deg"],
        "rollover": out["rollover"],
    }


def plot_sweep(table: dict, variable: str, fixed: dict, formulation: str, path: str, extra_curves=()) -> None:
    """Draw ϕ1 and ϕ2 against the variable as the thesis' Figures 3-1 to 3-13 do."""
    import matplotlib

    matplotlib.use("svg" if path.endswith(".svg") else "Agg")
    import matplotlib.pyplot as plt

    x = table[variable]
    figure, axes = plt.subplots(figsize=(7.0, 4.4))
    axes.plot(x, table["phi1_deg"], label=r"$\phi_1$ (after rotation 0–1)", color="#1f77b4", linestyle="--")
    axes.plot(x, table["phi2_deg"], label=rf"$\phi_2$ (analytic, {formulation})", color="#d62728")
    for label, values, style in extra_curves:
        axes.plot(x, values, label=label, **style)
    axes.axhline(90.0, color="black", linewidth=0.8, linestyle=":")
    axes.set_xlabel(variable)
    axes.set_ylabel("tilt angle [deg]")
    others = ", ".join(f"{k}={v:g}" for k, v in fixed.items() if k != variable)
    axes.set_title(f"Tilt against {variable}\n{others}", fontsize=8)
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def run_sweep(args) -> int:
    if args.variable not in THESIS_STANDARD:
        raise UsageError(f"unknown variable {args.variable!r}; expected one of {', '.join(THESIS_STANDARD)}")
    if args.n < 2:
        raise UsageError("N must be at least 2")
    fixed = _variables(args.assignments)
    values = np.linspace(args.start, args.stop, args.n)
    table = sweep_table(args.variable, values, fixed, args.formulation)
    writer = csv.writer(sys.stdout, lineterminator="\n")
    writer.writerow(list(table))
    for row in zip(*table.values()):
        writer.writerow([f"{v:.6g}" if not isinstance(v, (bool, np.bool_)) else str(bool(v)).lower() for v in row])
    if args.svg:
        plot_sweep(table, args.variable, fixed, args.formulation, args.svg)
    return 0


def run_critical(args) -> int:
    fixed = parse_assignments(args.assignments)
    fixed.pop(args.variable, None)
    value = critical_thesis_variable(args.variable, args.lo, args.hi, args.formulation, **fixed)
    if args.json:
        print(json.dumps({"variable": args.variable, "critical_value": value, "formulation": args.formulation}))
    elif value is None:
        print(f"{args.variable}: no rollover between {args.lo:g} and {args.hi:g}")
    else:
        print(f"{args.variable}: rollover from {value:.6g}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m rollover_core", description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def common(sub):
        sub.add_argument("--formulation", choices=FORMULATIONS, default="exact")
        sub.add_argument("--json", action="store_true", help="print JSON")

    bump = commands.add_parser("bump", help="ϕ0, ϕ1, ϕ2, rollover and the critical bump height")
    common(bump)
    bump.add_argument("assignments", nargs="*", metavar="NAME=VALUE")
    bump.set_defaults(run=run_bump)

    sweep = commands.add_parser("sweep", help="CSV of ϕ1 and ϕ2 against one variable")
    sweep.add_argument("--formulation", choices=FORMULATIONS, default="exact")
    sweep.add_argument("variable", metavar="VAR")
    sweep.add_argument("start", type=float, metavar="START")
    sweep.add_argument("stop", type=float, metavar="STOP")
    sweep.add_argument("n", type=int, metavar="N")
    sweep.add_argument("assignments", nargs="*", metavar="NAME=VALUE")
    sweep.add_argument("--svg", metavar="FILE", help="also draw the curves to FILE")
    sweep.set_defaults(run=run_sweep)

    critical = commands.add_parser("critical", help="value of VAR between LO and HI at which the bump rolls it over")
    common(critical)
    critical.add_argument("variable", metavar="VAR", choices=list(THESIS_STANDARD))
    critical.add_argument("lo", type=float, metavar="LO")
    critical.add_argument("hi", type=float, metavar="HI")
    critical.add_argument("assignments", nargs="*", metavar="NAME=VALUE")
    critical.set_defaults(run=run_critical)
    return parser


def main(argv: list[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
        return args.run(args)
    except UsageError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    except InputError as error:
        print(f"error: {error.field}: {error.reason}", file=sys.stderr)
        return 2
