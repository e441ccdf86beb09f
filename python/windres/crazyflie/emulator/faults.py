"""Fault hooks of an emulated Crazyflie, set from a test or the `windres emulate` console."""

from __future__ import annotations

from dataclasses import dataclass

LOW_BATTERY_V = 3.0


@dataclass
class Faults:
    link_dropped: bool = False  # socket closed: cflib's next packet gets "connection refused"
    silent: bool = False  # socket open but nothing is answered (out of radio range)
    battery_v: float | None = None  # reported pm.vbat instead of the healthy value

    def describe(self) -> str:
        parts = [n for n, on in (("link dropped", self.link_dropped), ("silent", self.silent)) if on]
        if self.battery_v is not None:
            parts.append(f"battery {self.battery_v:.2f} V")
        return ", ".join(parts) or "none"
