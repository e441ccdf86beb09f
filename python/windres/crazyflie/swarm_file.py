"""The swarm file of `windres fly`: which radio URI each plan drone answers on (docs/crazyflie.md).

cache: ~/.cache/windres/cflib     # optional: cflib TOC cache directory
drones:
  0: radio://0/80/2M/E7E7E7E701
  1: {uri: radio://0/80/2M/E7E7E7E702}
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import yaml

from windres.errors import InputError

URI_RE = re.compile(r"^(radio|udp|usb|tcp|serial|prrt)://\S+$")
DEFAULT_CACHE = Path.home() / ".cache" / "windres" / "cflib"


@dataclass(frozen=True)
class SwarmFile:
    uris: dict[int, str]  # plan drone id -> cflib URI
    cache: Path
    source: str

    def check_plan(self, n_drones: int) -> None:
        """Every plan drone needs a URI, and the file may not name drones the plan lacks."""
        unknown = sorted(set(self.uris) - set(range(n_drones)))
        if unknown:
            raise InputError(f"{self.source}: unknown drone id {unknown[0]} (the plan has drones 0..{n_drones - 1})")
        missing = [i for i in range(n_drones) if i not in self.uris]
        if missing:
            raise InputError(f"{self.source}: plan drone {missing[0]} has no URI (add it under 'drones:')")


def load_swarm(path) -> SwarmFile:
    path = Path(path)
    src = str(path)
    try:
        obj = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}" if mark else ""
        raise InputError(f"{src}:{where} not valid YAML") from None
    if not isinstance(obj, dict) or not isinstance(obj.get("drones"), dict) or not obj["drones"]:
        raise InputError(f"{src}: expected a mapping with 'drones: {{id: uri, ...}}'")
    uris: dict[int, str] = {}
    seen: dict[str, int] = {}
    for key, value in obj["drones"].items():
        try:
            drone = int(key)
            if drone < 0 or str(drone) != str(key).strip():
                raise ValueError
        except (TypeError, ValueError):
            raise InputError(f"{src}: drone id {key!r} is not a non-negative integer") from None
        uri = value.get("uri") if isinstance(value, dict) else value
        if not isinstance(uri, str) or not URI_RE.match(uri.strip()):
            raise InputError(
                f"{src}: drone {drone}: {uri!r} is not a Crazyflie URI (radio://..., udp://HOST:PORT, ...)"
            )
        uri = uri.strip()
        if uri in seen:
            raise InputError(f"{src}: drones {seen[uri]} and {drone} share the URI {uri}")
        seen[uri] = drone
        uris[drone] = uri
    cache = obj.get("cache")
    if cache is not None and not isinstance(cache, str):
        raise InputError(f"{src}: 'cache' must be a directory path")
    cache_path = Path(cache).expanduser() if cache else DEFAULT_CACHE
    if cache and not cache_path.is_absolute():
        cache_path = (path.parent / cache_path).resolve()  # relative to the swarm file, not the shell
    return SwarmFile(dict(sorted(uris.items())), cache_path, src)


def write_swarm(path, uris: list[str], cache: str | None = None) -> None:
    obj: dict = {"drones": {i: u for i, u in enumerate(uris)}}
    if cache:
        obj["cache"] = cache
    Path(path).write_text(yaml.safe_dump(obj, sort_keys=False))
