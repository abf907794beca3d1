"""The engineer's command line: ``python -m rollover_core bump|sweep|critical|uncertainty|simulate|drive|critical-speed``.

Variables are the thesis' tuneable ones (eq. 32–33) as NAME=VALUE in metres and
kilograms; the standard setup fills in the rest. The operating conditions are variables
too: heel_deg (+: B lower), slope_deg (+: front higher) and lat_g (total lateral
acceleration toward B), all 0 by default. ``simulate``, ``sweep --simulate``, ``drive``
and ``critical-speed`` also take the tyre contact as k=N/m and c=N·s/m, or k with
zeta_eff (eq. 34–36).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys

import numpy as np

from .batch import CONDITION_VARIABLES, bump_batch, condition_field, critical_thesis_variable, thesis_arrays
from .bump import DEFAULT_FORMULATION, FORMULATIONS, bump_response
from .conditions import mirrored_field
from .critical import critical_bump_height
from .errors import InputError
from .rigid_unit import THESIS_STANDARD, thesis_unit
from .uncertainty import DEFAULT_SAMPLES, DEFAULT_SEED, Tolerances, thesis_uncertainty

CONTACT_NAMES = ("k", "c", "zeta_eff")
"""Contact assignments of ``simulate`` and ``sweep --simulate``: stiffness [N/m], damping
[N·s/m] or the effective damping ratio [-] (eq. 36)."""


class UsageError(Exception):
    """Bad command-line input: reported on one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(message)


def parse_value(name: str, text: str) -> float:
    """The VALUE of one NAME=VALUE, a finite float."""
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"{name}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise UsageError(f"{name}: must be a finite number")
    return value


VARIABLES = (*THESIS_STANDARD, *CONDITION_VARIABLES)
"""Every NAME of a NAME=VALUE: the thesis' variables, then the operating conditions."""


def parse_assignments(items: list[str]) -> dict[str, float]:
    """NAME=VALUE pairs of thesis and condition variables, as floats."""
    values = {}
    for item in items:
        name, sep, text = item.partition("=")
        if not sep or not name:
            raise UsageError(f"expected NAME=VALUE, got {item!r}")
        if name not in VARIABLES:
            raise UsageError(f"unknown variable {name!r}; expected one of {', '.join(VARIABLES)}")
        values[name] = parse_value(name, text)
    return values


def _variables(items: list[str]) -> dict[str, float]:
    return {**THESIS_STANDARD, **CONDITION_VARIABLES, **parse_assignments(items)}


def unit_and_field(variables: dict, side: str = "B"):
    """The thesis unit and the effective field [m/s²] of the variables, oriented so that
    the ground drops under B: for ``side`` A the mirrored unit in the mirrored field."""
    thesis = {k: v for k, v in variables.items() if k not in CONDITION_VARIABLES}
    conditions = {k: v for k, v in variables.items() if k in CONDITION_VARIABLES}
    unit = thesis_unit(**thesis)
    field = tuple(float(c) for c in condition_field(**conditions))
    return (unit, field) if side == "B" else (unit.mirrored(), mirrored_field(field))


def _bump_summary(variables: dict, formulation: str, side: str = "B") -> dict:
    unit, field = unit_and_field(variables, side)
    result = bump_response(unit, variables["dz"], formulation, field=field)
    critical = critical_bump_height(unit, formulation, field=field)
    return {
        "phi0_deg": result.phi0_deg,
        "phi1_deg": result.phi1_deg,
        "phi2_deg": result.phi2_deg,
        "rollover": result.rollover,
        "critical_dz_m": critical if math.isfinite(critical) else None,
        "formulation": formulation,
    }


def run_bump(args) -> int:
    summary = _bump_summary(_variables(args.assignments), args.formulation, args.side)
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


AXES = {
    "wheelbase_w": ("pivot track w", "m"),
    "rC_y": ("coupling ahead of the pivots rC_y", "m"),
    "rC_z": ("coupling height rC_z", "m"),
    "Gdisp_x": ("lateral CG offset Gdisp_x", "m"),
    "rG_y": ("CG ahead of the pivots rG_y", "m"),
    "rG_z": ("CG height rG_z", "m"),
    "sup_m": ("running-gear set mass sup_m", "kg"),
    "load_m": ("load mass load_m", "kg"),
    "load_w": ("load width load_w", "m"),
    "load_d": ("load length load_d", "m"),
    "load_h": ("load height load_h", "m"),
    "dz": ("drop height d", "m"),
    "heel_deg": ("heel toward B β", "°"),
    "slope_deg": ("slope α (front higher)", "°"),
    "lat_g": ("lateral acceleration toward B", "g"),
}
"""Each variable as a plot axis names it: (quantity, unit)."""


def plot_sweep(table: dict, variable: str, fixed: dict, formulation: str, path: str, extra_curves=()) -> None:
    """Draw ϕ1 and ϕ2 against the variable as the thesis' Figures 3-1 to 3-13 do, as SVG.

    ``extra_curves`` are (label, values [°]) pairs, drawn as points."""
    # The charts package (and with it matplotlib) loads only when a plot is asked for.
    from charts import write
    from charts.sweep import Series, Sweep, sweep_chart

    quantity, _ = AXES[variable]
    series = [Series("ϕ1 (after the first rotation)", table["phi1_deg"], "dashed"),
              Series(f"ϕ2 (analytic, {formulation})", table["phi2_deg"])]
    series += [Series(label, values, "points") for label, values in extra_curves]
    others = ", ".join(f"{k} = {v:g}" for k, v in fixed.items()
                       if k != variable and not (k in CONDITION_VARIABLES and v == 0.0))
    write(sweep_chart(Sweep(variable=AXES[variable], values=table[variable], series=series,
                            title=f"Tilt against the {quantity}", note=others)), path)


def run_sweep(args) -> int:
    if args.variable not in VARIABLES:
        raise UsageError(f"unknown variable {args.variable!r}; expected one of {', '.join(VARIABLES)}")
    if args.n < 2:
        raise UsageError("N must be at least 2")
    assignments, contact = split_contact(args.assignments)
    if contact and not args.simulate:
        raise UsageError(f"{', '.join(contact)}: contact values need --simulate")
    fixed = _variables(assignments)
    values = np.linspace(args.start, args.stop, args.n)
    table = sweep_table(args.variable, values, fixed, args.formulation)
    extra_curves = ()
    if args.simulate:
        simulated, law = simulation_sweep(args.variable, values, fixed, contact, args.side, args.run_length)
        table["phi2_sim_deg"] = simulated["phi2_deg"]
        table["rollover_sim"] = simulated["rollover"]
        extra_curves = ((f"ϕ2 (simulation, {law})", simulated["phi2_deg"]),)
    writer = csv.writer(sys.stdout, lineterminator="\n")
    writer.writerow(list(table))
    for row in zip(*table.values()):
        writer.writerow([f"{v:.6g}" if not isinstance(v, (bool, np.bool_)) else str(bool(v)).lower() for v in row])
    if args.svg:
        plot_sweep(table, args.variable, fixed, args.formulation, args.svg, extra_curves)
    return 0


def split_contact(items: list[str]) -> tuple[list[str], dict[str, float]]:
    """Separate the contact assignments (k, c, zeta_eff) from the thesis variables."""
    rest, contact = [], {}
    for item in items:
        name, sep, text = item.partition("=")
        if sep and name in CONTACT_NAMES:
            contact[name] = parse_value(name, text)
        else:
            rest.append(item)
    if "c" in contact and "zeta_eff" in contact:
        raise UsageError("give c or zeta_eff, not both")
    return rest, contact


def contact_law(unit, contact: dict, field=None):
    """The ContactLaw of k/c/zeta_eff assignments; the thesis' eq. 34 for what is missing.

    zeta_eff sets c for this unit by eq. 36, with the static normal force N_B on the set
    under B in the effective field ``field`` [m/s²] (None: level ground).
    """
    from .simulation import ContactLaw

    stiffness = contact.get("k", ContactLaw().stiffness_n_per_m)
    if "zeta_eff" in contact:
        return ContactLaw.with_damping_ratio(unit, contact["zeta_eff"], stiffness, field=field)
    try:
        return ContactLaw(stiffness_n_per_m=stiffness, damping_ns_per_m=contact.get("c", ContactLaw().damping_ns_per_m))
    except InputError as error:
        # Report the command line's names, not the library's.
        field = {"stiffness_n_per_m": "k", "damping_ns_per_m": "c"}.get(error.field, error.field)
        raise InputError(field, error.reason) from None


def _simulate_summary(variables: dict, contact: dict, side: str, run_length_s: float) -> dict:
    from .simulation import simulate_bump

    unit, field = unit_and_field(variables, side)
    law = contact_law(unit, contact, field)
    result = simulate_bump(unit, variables["dz"], contact=law, run_length_s=run_length_s, field=field)
    summary = result.summary()
    return {key: summary[key] for key in ("phi2_deg", "t_peak_s", "rollover", "k", "c", "zeta_eff")}


def simulation_sweep(variable: str, values: np.ndarray, fixed: dict, contact: dict, side: str,
                     run_length_s: float) -> tuple[dict, str]:
    """ϕ2 of the multibody simulation at every value of the swept variable.

    Returns the columns and a short description of the contact law for the legend.
    """
    phi2, rollover, laws = [], [], set()
    for value in values:
        summary = _simulate_summary({**fixed, variable: float(value)}, contact, side, run_length_s)
        phi2.append(summary["phi2_deg"])
        rollover.append(summary["rollover"])
        laws.add((summary["k"], round(summary["c"], 1), round(summary["zeta_eff"], 2)))
    if len(laws) == 1:
        k, c, zeta = laws.pop()
        label = f"k = {k:g}, c = {c:g}, ζ_eff = {zeta:.2f}"
    else:
        label = f"k = {contact.get('k', 3e5):g}, ζ_eff = {contact['zeta_eff']:g}" if "zeta_eff" in contact \
            else f"k = {contact.get('k', 3e5):g}, c = {contact.get('c', 5477):g}"
    return {"phi2_deg": np.array(phi2), "rollover": np.array(rollover)}, label


def run_simulate(args) -> int:
    assignments, contact = split_contact(args.assignments)
    summary = _simulate_summary(_variables(assignments), contact, args.side, args.run_length)
    if args.json:
        print(json.dumps(summary))
        return 0
    print(f"phi2           {summary['phi2_deg']:.3f} deg (largest over {args.run_length:g} s)")
    print(f"t_peak         {summary['t_peak_s']:.3f} s")
    print(f"rollover       {'yes' if summary['rollover'] else 'no'}")
    print(f"k              {summary['k']:g} N/m")
    print(f"c              {summary['c']:.1f} N·s/m")
    print(f"zeta_eff       {summary['zeta_eff']:.3f}")
    return 0


TOLERANCE_NAMES = {"tol_rG_z": "cg_height_m", "tol_Gdisp_x": "cg_lateral_m", "tol_rG_y": "cg_along_m",
                   "tol_load_m_frac": "mass_fraction"}
"""Tolerance assignments of ``uncertainty``: ± on rG_z, Gdisp_x, rG_y [m] and on load_m as a
fraction [-]."""


def run_uncertainty(args) -> int:
    assignments, tolerances = [], {}
    for item in args.assignments:
        name, sep, text = item.partition("=")
        if sep and name in TOLERANCE_NAMES:
            tolerances[TOLERANCE_NAMES[name]] = parse_value(name, text)
        else:
            assignments.append(item)
    try:
        tolerance = Tolerances(**tolerances)
    except InputError as error:
        name = {v: k for k, v in TOLERANCE_NAMES.items()}.get(error.field, error.field)
        raise InputError(name, error.reason) from None
    variables = parse_assignments(assignments)
    result = thesis_uncertainty(variables, tolerance, args.safety_margin_deg, args.formulation,
                                samples=args.samples, seed=args.seed)
    summary = {
        "worst_phi2_deg": result.worst_phi2_deg,
        "worst_rollover": result.worst_rollover,
        "worst_critical_dz_m": result.worst_critical_bump_height_m,
        "p_rollover": result.p_rollover,
        "p_below_margin": result.p_below_margin,
        "samples": result.samples,
        "seed": result.seed,
        "safety_margin_deg": result.safety_margin_deg,
    }
    if args.json:
        print(json.dumps(summary))
        return 0
    worst = dict(zip(TOLERANCE_NAMES, result.worst_offsets))
    critical = result.worst_critical_bump_height_m
    print(f"worst case     {', '.join(f'{k[4:]} {v:+g}' for k, v in worst.items() if v)  or 'as declared'}")
    print(f"worst phi2     {result.worst_phi2_deg:.3f} deg{' (rolls over)' if result.worst_rollover else ''}")
    print(f"worst crit dz  {'none up to 1 m' if critical is None else f'{critical:.4f} m'}")
    print(f"P(rollover)    {result.p_rollover:.4f}")
    print(f"P(margin < {result.safety_margin_deg:g}°) {result.p_below_margin:.4f}")
    print(f"samples        {result.samples} (seed {result.seed})")
    return 0


def _whole_number(minimum: int):
    """An argparse type: a whole number of at least ``minimum``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}")
        return value

    return parse


def _margin_degrees(text: str) -> float:
    value = parse_value("--safety-margin-deg", text)
    if not 0.0 <= value < 90.0:
        raise argparse.ArgumentTypeError("must be at least 0 and below 90")
    return value


KMH = 3.6
"""km/h per m/s."""


def parse_profile(option: str, text: str):
    """A road profile "x0:z0,x1:z1,…" (distance travelled [m] : height [m])."""
    from .simulation import RoadProfile

    points = []
    for item in text.split(","):
        x, sep, z = item.partition(":")
        if not sep:
            raise UsageError(f"{option}: expected x:z pairs separated by commas, got {item.strip()!r}")
        points.append((parse_value(option, x.strip()), parse_value(option, z.strip())))
    try:
        return RoadProfile(tuple(x for x, _ in points), tuple(z for _, z in points))
    except InputError as error:
        raise UsageError(f"{option}: {error.reason}") from None


def parse_speed_grid(text: str) -> np.ndarray:
    """START:STOP:N towing speeds [km/h]: N evenly spaced, both ends included."""
    parts = text.split(":")
    if len(parts) != 3:
        raise UsageError(f"--speeds-kmh: expected START:STOP:N, got {text!r}")
    start, stop = (parse_value("--speeds-kmh", part) for part in parts[:2])
    try:
        n = int(parts[2])
    except ValueError:
        raise UsageError(f"--speeds-kmh: N must be a whole number, got {parts[2]!r}") from None
    if n < 1:
        raise UsageError("--speeds-kmh: N must be at least 1")
    if not (start > 0.0 and stop > 0.0):
        raise UsageError("--speeds-kmh: speeds must be greater than 0")
    return np.linspace(start, stop, n)


def _towing_setup(args):
    """The unit, field, contact law and the two road profiles of ``drive`` and ``critical-speed``."""
    assignments, contact = split_contact(args.assignments)
    unit, field = unit_and_field(_variables(assignments))
    law = contact_law(unit, contact, field)
    if args.profile_a is None and args.profile_b is None:
        raise UsageError("give --profile-a or --profile-b (or both); the other side is level")
    profile_a = parse_profile("--profile-a", args.profile_a) if args.profile_a is not None else None
    profile_b = parse_profile("--profile-b", args.profile_b) if args.profile_b is not None else None
    return unit, field, law, profile_a, profile_b


def run_drive(args) -> int:
    from .simulation import roll_mode, towing_run

    if not (math.isfinite(args.speed_kmh) and args.speed_kmh > 0.0):
        raise UsageError("--speed-kmh: must be greater than 0")
    unit, field, law, profile_a, profile_b = _towing_setup(args)
    run = towing_run(unit, profile_a, profile_b, args.speed_kmh / KMH, law, field=field, duration_s=args.duration_s)
    summary = {"phi_max_deg": run.phi_max_deg, "rollover": run.rollover, "t_peak_s": run.t_peak_s,
               "speed_kmh": args.speed_kmh}
    if args.json:
        print(json.dumps(summary))
        return 0
    mode = roll_mode(unit, law, field)
    print(f"phi_max        {run.phi_max_deg:.3f} deg (largest over {run.time_s[-1]:g} s)")
    print(f"rollover       {'yes' if run.rollover else 'no'}")
    print(f"t_peak         {run.t_peak_s:.3f} s")
    print(f"speed          {args.speed_kmh:g} km/h")
    print(f"roll period    {mode.period_s:.3f} s (damping ratio {mode.damping_ratio:.3f})")
    return 0


def run_critical_speed(args) -> int:
    from .simulation import critical_towing_speed, roll_mode

    speeds_kmh = parse_speed_grid(args.speeds_kmh)
    unit, field, law, profile_a, profile_b = _towing_setup(args)
    sweep = critical_towing_speed(unit, profile_a, profile_b, speeds_kmh / KMH, law, field=field,
                                  duration_s=args.duration_s)
    critical = None if sweep.critical_speed_m_per_s is None else float(speeds_kmh[np.argmax(sweep.rollover)])
    if args.json:
        print(json.dumps({"critical_speed_kmh": critical, "speeds_kmh": speeds_kmh.tolist(),
                          "phi_max_deg": sweep.phi_max_deg.tolist()}))
        return 0
    print("speed_kmh,phi_max_deg,rollover")
    for speed, phi, rolls in zip(speeds_kmh, sweep.phi_max_deg, sweep.rollover):
        print(f"{speed:.6g},{phi:.6g},{str(bool(rolls)).lower()}")
    mode = roll_mode(unit, law, field)
    print(f"critical speed {'none in the grid' if critical is None else f'{critical:g} km/h'}")
    print(f"roll period    {mode.period_s:.3f} s (damping ratio {mode.damping_ratio:.3f})")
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
        sub.add_argument("--formulation", choices=FORMULATIONS, default=DEFAULT_FORMULATION)
        sub.add_argument("--json", action="store_true", help="print JSON")

    bump = commands.add_parser("bump", help="ϕ0, ϕ1, ϕ2, rollover and the critical bump height")
    common(bump)
    bump.add_argument("--side", choices=("A", "B"), default="B", help="the set whose ground drops by dz")
    bump.add_argument("assignments", nargs="*", metavar="NAME=VALUE")
    bump.set_defaults(run=run_bump)

    sweep = commands.add_parser("sweep", help="CSV of ϕ1 and ϕ2 against one variable")
    sweep.add_argument("--formulation", choices=FORMULATIONS, default=DEFAULT_FORMULATION)
    sweep.add_argument("variable", metavar="VAR")
    sweep.add_argument("start", type=float, metavar="START")
    sweep.add_argument("stop", type=float, metavar="STOP")
    sweep.add_argument("n", type=int, metavar="N")
    sweep.add_argument("assignments", nargs="*", metavar="NAME=VALUE")
    sweep.add_argument("--svg", metavar="FILE", help="also draw the curves to FILE, an SVG")
    sweep.add_argument("--simulate", action="store_true",
                       help="add the multibody simulation's ϕ2 (columns phi2_sim_deg, rollover_sim); "
                            "takes k=, c=, zeta_eff= among the assignments")
    simulation_options(sweep)
    sweep.set_defaults(run=run_sweep)

    critical = commands.add_parser("critical", help="value of VAR between LO and HI at which the bump rolls it over")
    common(critical)
    critical.add_argument("variable", metavar="VAR", choices=list(VARIABLES))
    critical.add_argument("lo", type=float, metavar="LO")
    critical.add_argument("hi", type=float, metavar="HI")
    critical.add_argument("assignments", nargs="*", metavar="NAME=VALUE")
    critical.set_defaults(run=run_critical)

    uncertainty = commands.add_parser(
        "uncertainty", help="worst case and probabilities of rollover under CG tolerances, the bump dz under B")
    common(uncertainty)
    uncertainty.add_argument("assignments", nargs="*", metavar="NAME=VALUE",
                             help="thesis and condition variables, and tol_rG_z=, tol_Gdisp_x=, tol_rG_y= [m], "
                                  "tol_load_m_frac= [-]")
    uncertainty.add_argument("--samples", type=_whole_number(1), default=DEFAULT_SAMPLES, metavar="N")
    uncertainty.add_argument("--seed", type=_whole_number(0), default=DEFAULT_SEED, metavar="S")
    uncertainty.add_argument("--safety-margin-deg", type=_margin_degrees, default=5.0, metavar="M")
    uncertainty.set_defaults(run=run_uncertainty)

    simulate = commands.add_parser(
        "simulate", help="largest ϕ, its time and rollover from the multibody simulation of the bump")
    simulate.add_argument("--json", action="store_true", help="print JSON")
    simulation_options(simulate)
    simulate.add_argument("assignments", nargs="*", metavar="NAME=VALUE",
                          help="thesis variables, and k=N/m, c=N·s/m or zeta_eff=")
    simulate.set_defaults(run=run_simulate)

    def towing(sub):
        sub.add_argument("--json", action="store_true", help="print JSON")
        sub.add_argument("--profile-b", metavar="X:Z,…",
                         help="ground under B: distance travelled [m] : height [m] pairs, first height 0 "
                              "(default level)")
        sub.add_argument("--profile-a", metavar="X:Z,…", help="ground under A, the same way (default level)")
        sub.add_argument("--duration-s", type=_positive_seconds, metavar="T",
                         help="simulated time [s] (default: to the profiles' end plus 3 s)")
        sub.add_argument("assignments", nargs="*", metavar="NAME=VALUE",
                         help="thesis and condition variables, and k=N/m, c=N·s/m or zeta_eff=")

    drive = commands.add_parser("drive", help="largest tilt towing over road profiles at one speed")
    drive.add_argument("--speed-kmh", type=float, required=True, metavar="V", help="towing speed [km/h]")
    towing(drive)
    drive.set_defaults(run=run_drive)

    critical_speed = commands.add_parser(
        "critical-speed", help="lowest towing speed of a grid that rolls the unit over the road profiles")
    critical_speed.add_argument("--speeds-kmh", required=True, metavar="START:STOP:N",
                                help="N evenly spaced towing speeds [km/h], both ends included")
    towing(critical_speed)
    critical_speed.set_defaults(run=run_critical_speed)
    warm = commands.add_parser("warm", help="compile the integrator into numba's cache (or load it from there)")
    warm.set_defaults(run=run_warm)
    return parser


def run_warm(args) -> int:
    from .simulation.warm import warm_up

    print(f"integrator ready in {warm_up():.1f} s")
    return 0


def _positive_seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError("must be a positive number of seconds")
    return value


def simulation_options(sub) -> None:
    sub.add_argument("--side", choices=("A", "B"), default="B", help="the set whose ground drops by dz")
    sub.add_argument("--run-length", type=_positive_seconds, default=2.0, metavar="S",
                     help="simulated time [s] (default 2)")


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
