"""The gate in front of `export` and `fly`: nothing that does not validate reaches a drone.

Only an imported third-party trajectory (plan method "imported") may pass beyond the profile's
speed and acceleration limits, and only when asked (`--limits off`), with a warning."""

from __future__ import annotations

import sys

IMPORTED = "imported"  # TimedPlan.method of plans read from trajectory files made elsewhere


def add_limits_option(p) -> None:
    p.add_argument(
        "--limits",
        choices=("on", "off"),
        default="on",
        help="on: refuse trajectories beyond the profile's speed and acceleration limits (default); off: "
        "allow them, for imported trajectories only (geometry is still checked), with a warning",
    )


def require_valid(plan, source: str, verb: str, limits: str = "on") -> None:
    """Raise InputError (one line) unless the plan validates; with limits "off", an imported plan
    whose only problems are its limits passes with a warning on stderr."""
    import windres
    from windres.errors import InputError

    geometry_only = limits == "off"
    if geometry_only and plan.method != IMPORTED:
        raise InputError(
            f"--limits off is only for imported trajectories; {source} was made by windres "
            f"(method {plan.method!r}) and must keep the profile's limits"
        )
    report = windres.validate(plan)
    if report.valid:
        return
    over = [f for f in report.feasibility if f.category == "limits"]
    rest = [f for f in report.feasibility if f.category != "limits"]
    if geometry_only and report.safe and not rest:
        worst = max(over, key=lambda f: f.value / f.allowed)
        print(
            f"windres {verb}: warning: {len(over)} limit excesses on {len({f.drone for f in over})} drones allowed "
            f"by --limits off; worst: {worst}",
            file=sys.stderr,
        )
        return
    problems = rest + over + report.violations  # what the drone cannot fly first: it usually causes the rest
    more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
    hint = (
        "; imported trajectories may pass beyond the limits with --limits off"
        if plan.method == IMPORTED and not rest and report.safe
        else ""
    )
    raise InputError(
        f"{source} does not validate, refusing to {verb} it: {problems[0]}{more}{hint} "
        f"(windres validate {source} shows every problem)"
    )


def note_feasibility(plan, output: str) -> None:
    """After an import: say, in one line, whether the trajectories can be flown as written (limits and
    continuity against the embedded profile), so nothing surprises at export or fly."""
    from windres.plan_checks import check_plan
    from windres.profiles import build_profile

    found = check_plan(plan, build_profile(plan.profile, "plan profile").limits)
    if not found:
        return
    over = [f for f in found if f.category == "limits"]
    rest = len(found) - len(over)
    parts = (
        [
            f"{len(over)} limit excesses on {len({f.drone for f in over})} drones "
            f"(worst: {max(over, key=lambda f: f.value / f.allowed)})"
        ]
        if over
        else []
    ) + ([f"{rest} other problems"] if rest else [])
    then = "export and fly need --limits off" if not rest else "export and fly refuse it"
    print(f"note: {'; '.join(parts)}; {then} (windres validate {output} shows every problem)")
