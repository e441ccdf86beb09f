"""Map a drone's log timestamps onto the host's monotonic clock.

Each log packet carries the firmware's 24-bit millisecond tick at which it was sampled. The host
sees it some time later (radio, USB, thread scheduling: from under 1 ms to tens of ms on a busy
host). The offset host - firmware is estimated as the smallest one seen so far (the least delayed
packet), so a sample's time is its firmware tick plus that offset: comparing a position with the
plan at that time does not count the host's processing delay as a tracking error."""

from __future__ import annotations

TICK_WRAP = 1 << 24  # ms: the log timestamp is 3 bytes


class SampleClock:
    def __init__(self):
        self._offset: float | None = None
        self._last_tick: int | None = None
        self._wraps = 0

    def to_host(self, tick_ms: int, arrival: float) -> float:
        """Host time at which the sample with firmware tick `tick_ms` was taken; `arrival` is when
        the host received it (monotonic seconds)."""
        if self._last_tick is not None and tick_ms < self._last_tick - TICK_WRAP // 2:
            self._wraps += 1  # the 24-bit counter wrapped (every 4.66 h)
        self._last_tick = tick_ms
        fw = (tick_ms + self._wraps * TICK_WRAP) / 1000.0
        offset = arrival - fw
        if self._offset is None or offset < self._offset:
            self._offset = offset
        return fw + self._offset
