"""The flight event log: every step, check and safety event with its time, as JSON lines (and one
readable line each on stderr). Times: `t` is the host's monotonic clock (the clock the show is
scheduled on), `show_t` the show time once the show clock is set, `wall` UTC wall time."""

from __future__ import annotations

import datetime as _dt
import json
import sys
import threading
import time
from pathlib import Path


class EventLog:
    def __init__(self, path=None, stream=sys.stderr, clock=time.monotonic):
        self._clock = clock
        self._lock = threading.Lock()
        self._file = open(Path(path), "a") if path else None
        self._stream = stream
        self.epoch: float | None = None  # monotonic time of show time 0
        self.events: list[dict] = []

    def set_epoch(self, t0: float) -> None:
        self.epoch = t0

    def record(self, kind: str, drone: int | None = None, level: str = "info", **data) -> dict:
        t = self._clock()
        ev = {
            "t": t,
            "wall": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="milliseconds"),
            "level": level,
            "kind": kind,
        }
        if self.epoch is not None:
            ev["show_t"] = round(t - self.epoch, 6)
        if drone is not None:
            ev["drone"] = drone
        ev.update(data)
        with self._lock:
            self.events.append(ev)
            if self._file:
                self._file.write(json.dumps(ev, default=_jsonable) + "\n")
                self._file.flush()
            if self._stream is not None:
                clock = f"show {ev['show_t']:+8.3f}s" if "show_t" in ev else f"t {t:12.3f}"
                who = f" drone {drone}" if drone is not None else ""
                extra = " ".join(f"{k}={_short(v)}" for k, v in data.items())
                print(f"[{clock}] {level:5s} {kind}{who} {extra}".rstrip(), file=self._stream, flush=True)
        return ev

    def close(self) -> None:
        with self._lock:
            if self._file:
                self._file.close()
                self._file = None


def _jsonable(v):
    try:
        return v.tolist()
    except AttributeError:
        return str(v)


def _short(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    if hasattr(v, "tolist"):
        v = v.tolist()
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(_short(x) for x in v) + "]"
    return str(v)


def read_events(path) -> list[dict]:
    return [json.loads(line) for line in Path(path).read_text().splitlines() if line.strip()]
