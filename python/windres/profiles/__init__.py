"""Drone profiles: the built-in ones (YAML files in this folder) and user files (YAML or JSON).

A profile file describes one drone type; docs/profiles.md documents every key. `load_profile`
returns the C++ `DroneProfile`; `profile_dict` the validated mapping that plan files embed.
"""

from __future__ import annotations

import json
import math
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from windres.errors import InputError

BUILT_IN = ("crazyflie21",)


def built_in_path(name: str) -> Path:
    return Path(str(resources.files("windres.profiles").joinpath(f"{name}.yaml")))


def _read_file(path: Path) -> dict:
    if not path.exists():
        raise InputError(f"profile file not found: {path}")
    text = path.read_text()
    try:
        data = json.loads(text) if path.suffix.lower() == ".json" else yaml.safe_load(text)
    except (json.JSONDecodeError, yaml.YAMLError) as exc:
        raise InputError(
            f"profile {path}: not valid {'JSON' if path.suffix.lower() == '.json' else 'YAML'} "
            f"({str(exc).splitlines()[0]})"
        ) from None
    if not isinstance(data, dict):
        raise InputError(f"profile {path}: expected a mapping of keys (docs/profiles.md)")
    return data


def profile_dict(spec: Any) -> dict:
    """The profile mapping for a built-in name, a .yaml/.yml/.json path, or a mapping."""
    if isinstance(spec, dict):
        return spec
    if isinstance(spec, (str, Path)):
        s = str(spec)
        if s in BUILT_IN:
            return _read_file(built_in_path(s))
        p = Path(s)
        if p.suffix.lower() in (".yaml", ".yml", ".json") or p.exists():
            return _read_file(p)
        raise InputError(f"unknown profile '{s}': use one of {', '.join(BUILT_IN)} or a .yaml/.json file")
    raise InputError(f"profile must be a name, a file path or a mapping, got {type(spec).__name__}")


def _get(d: dict, path: str, where: str):
    cur: Any = d
    for key in path.split("."):
        if not isinstance(cur, dict) or key not in cur:
            raise InputError(f"{where}: missing key '{path}' (docs/profiles.md)")
        cur = cur[key]
    return cur


def _number(d: dict, path: str, where: str) -> float:
    v = _get(d, path, where)
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise InputError(f"{where}: '{path}' must be a number, got {v!r}") from None
    if not math.isfinite(x):
        raise InputError(f"{where}: '{path}' must be finite, got {v!r}")
    return x


def _table(d: dict, path: str, where: str) -> list:
    v = _get(d, path, where)
    if not isinstance(v, list) or not v:
        raise InputError(f"{where}: '{path}' must be a non-empty list")
    try:
        return [[float(x) for x in row] if isinstance(row, list) else float(row) for row in v]
    except (TypeError, ValueError):
        raise InputError(f"{where}: '{path}' must contain only numbers") from None


def build_profile(data: dict, where: str = "profile"):
    """The C++ DroneProfile from a profile mapping; bad content raises InputError naming the key."""
    from windres import _core

    try:
        limits = _core.MotionLimits(
            _number(data, "limits.v_horizontal", where),
            _number(data, "limits.v_vertical", where),
            _number(data, "limits.a_horizontal", where),
            _number(data, "limits.a_vertical", where),
        )
        rotor = _core.RotorGeometry(
            _number(data, "rotor.mass", where),
            int(_number(data, "rotor.rotor_count", where)),
            _number(data, "rotor.rotor_radius", where),
            _number(data, "rotor.arm_length", where),
        )
        stopping = _core.StoppingDistanceTable(
            _table(data, "stopping_distance.speeds", where),
            [math.radians(e) for e in _table(data, "stopping_distance.elevations_deg", where)],
            _table(data, "stopping_distance.distances", where),
        )
        readings = _core.WindReadings(
            _table(data, "wind.readings.heights", where),
            _table(data, "wind.readings.radii", where),
            _table(data, "wind.readings.speeds", where),
        )
        return _core.DroneProfile(
            str(data.get("name", "custom")),
            _number(data, "body.radius", where),
            _number(data, "body.height", where),
            _number(data, "safety.radius", where),
            _number(data, "safety.height", where),
            limits,
            rotor,
            stopping,
            readings,
            _number(data, "wind.threshold", where),
            _number(data, "wind.growth_per_speed", where),
        )
    except (ValueError, TypeError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f"{where}: {exc}") from None


def load_profile(spec: Any = "crazyflie21"):
    """A DroneProfile from a built-in name, a file path, a mapping, or a DroneProfile."""
    from windres import _core

    if isinstance(spec, _core.DroneProfile):
        return spec
    where = f"profile {spec}" if isinstance(spec, (str, Path)) else "profile"
    return build_profile(profile_dict(spec), where)
