"""Import a directory of Crazyswarm CSV trajectories (one per drone) as a windres plan, so shows made
elsewhere can be validated and simulated. Drone i is the i-th file in natural name order."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import yaml

from windres.crazyflie import crazyswarm_csv, poly4d
from windres.crazyflie.export import START_TIMES_FILE
from windres.errors import InputError
from windres.timed_plan import TimedPlan


def _natural_key(name: str):
    return [int(tok) if tok.isdigit() else tok for tok in re.split(r"(\d+)", name)]


def read_start_times(path) -> dict[str, float]:
    path = Path(path)
    try:
        obj = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise InputError(f"{path}: not valid YAML ({exc})") from None
    table = obj.get("start_times", obj) if isinstance(obj, dict) else None
    if not isinstance(table, dict):
        raise InputError(f"{path}: expected a mapping 'start_times: {{file.csv: seconds}}'")
    return {str(k): _seconds(v, f"{path}: {k}") for k, v in table.items()}


def _seconds(value, where: str) -> float:
    try:
        t = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{where}: start time {value!r} is not a number") from None
    if not np.isfinite(t) or t < 0:
        raise InputError(f"{where}: start time {value!r} must be finite and >= 0")
    return t


def parse_start_time_option(text: str) -> tuple[str, float]:
    """`FILE=SECONDS` from the command line."""
    name, sep, value = text.partition("=")
    if not sep or not name:
        raise InputError(f"--start-time {text!r}: expected FILE=SECONDS, e.g. drone_003.csv=2.5")
    return name, _seconds(value, f"--start-time {name}")


def import_dir(directory, start_times: dict[str, float] | None = None, profile="crazyflie21") -> TimedPlan:
    """Read every `*.csv` of `directory`. Start times come from `start_times` (file name -> s), else
    from the directory's start_times.yaml, else 0. `profile` (a built-in name, a file or a mapping)
    is embedded so the plan can be validated and simulated like a planned one."""
    from windres.profiles import profile_dict

    profile_data = profile_dict(profile) if profile is not None else {}
    d = Path(directory)
    if not d.is_dir():
        raise InputError(f"{d}: not a directory")
    files = sorted((p for p in d.glob("*.csv") if p.is_file()), key=lambda p: _natural_key(p.name))
    if not files:
        raise InputError(f"{d}: no *.csv trajectory files")
    table = read_start_times(d / START_TIMES_FILE) if (d / START_TIMES_FILE).exists() else {}
    table.update(start_times or {})
    names = {p.name for p in files}
    unknown = sorted(set(table) - names)
    if unknown:
        raise InputError(f"start time given for {unknown[0]!r}, which is not a CSV file in {d}")
    starts, goals, times, pieces = [], [], [], []
    for p in files:
        ps = crazyswarm_csv.read_csv(p)
        if all(q.duration == 0 for q in ps):
            ps_flight = []  # a drone that stays where it is (windres exports it as one 0 s piece)
        else:
            ps_flight = ps
        starts.append(poly4d.evaluate(ps, 0.0)[:3])
        goals.append(poly4d.evaluate(ps, sum(q.duration for q in ps))[:3])
        times.append(table.get(p.name, 0.0))
        pieces.append(ps_flight)
    return TimedPlan(
        starts=np.array(starts),
        goals=np.array(goals),
        start_times=np.array(times),
        pieces=pieces,
        profile=profile_data,
        method="imported",
        assign="identity",
        extra={"source": {"format": "crazyswarm", "files": [p.name for p in files]}},
    )
