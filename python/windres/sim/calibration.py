"""Calibration of the downwash model on real Crazyflie 2.1 flights (Neural-Swarm data, Shi et al.
2020), shipped trimmed in windres/data/neural-swarm/uncompensated_swap_sss. The two upper drones (cf51, cf52) are
replayed as scripted drones from their logs; the lowest (cf50) is simulated: it tracks its
recorded horizontal path at its hover set-point height, and its simulated sink is compared with
the measured one (docs/simulator.md)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from windres.data import neural_swarm_dir
from windres.errors import InputError

DRONES = ("cf50", "cf51", "cf52")  # lowest, middle, top
GRID_DT = 0.01


def default_data_dir() -> Path:
    return neural_swarm_dir() / "uncompensated_swap_sss"


def log_path(data_dir: Path, drone: str) -> Path:
    """The drone's log of flight 00: cfXX_00.csv of a full copy, or the shipped cfXX_00.csv.gz."""
    plain = data_dir / f"{drone}_00.csv"
    return plain if plain.exists() else plain.with_name(plain.name + ".gz")


@dataclass
class Flight:
    times: np.ndarray  # (T,) common grid, s
    positions: np.ndarray  # (T, 3 drones, 3) recorded, interpolated
    setpoint_z: float  # hover set-point height of the lowest drone (median of its log)
    crossings: np.ndarray  # times at which an upper drone passes closest over the lowest


def load_flight(data_dir=None) -> Flight:
    data_dir = Path(data_dir) if data_dir is not None else default_data_dir()
    logs = {}
    for cf in DRONES:
        path = log_path(data_dir, cf)
        if not path.exists():
            raise InputError(f"calibration data not found: {data_dir / cf}_00.csv (or .csv.gz)")
        d = np.loadtxt(path, delimiter=",", comments="#", usecols=(0, 1, 2, 3))
        logs[cf] = (d[:, 0] * 1e-6, d[:, 1:4])  # time column is in microseconds (README)
    t0 = max(t[0] for t, _ in logs.values())
    t1 = min(t[-1] for t, _ in logs.values())
    times = np.arange(t0, t1, GRID_DT)
    pos = np.stack(
        [np.stack([np.interp(times, t, p[:, a]) for a in range(3)], axis=1) for t, p in logs.values()], axis=1
    )
    setpoint = float(np.median(pos[:, 0, 2]))
    dxy = np.linalg.norm(pos[:, 1, :2] - pos[:, 0, :2], axis=1)
    crossings = []
    for k in range(1, len(times) - 1):
        if dxy[k] < 0.05 and dxy[k] <= dxy[k - 1] and dxy[k] <= dxy[k + 1]:
            if not crossings or times[k] - crossings[-1] > 1.0:
                crossings.append(times[k])
    return Flight(times - t0, pos, setpoint, np.array(crossings) - t0)


@dataclass
class CalibrationReport:
    times: np.ndarray
    measured_sink: np.ndarray  # z - set-point of the lowest drone, recorded
    simulated_sink: np.ndarray  # the same, simulated
    measured_peak: float  # largest sink (positive number, m)
    simulated_peak: float
    peak_error: float  # |sim - meas| / meas
    shape_error: float  # RMS of (sim - meas) over the crossing windows / measured peak
    event_peaks: list  # (measured, simulated) per crossing
    middle_measured_peak: float = float("nan")
    middle_simulated_peak: float = float("nan")
    simulated_sink_middle: np.ndarray | None = None  # z - set-point of the middle drone, when simulated

    def lines(self) -> list[str]:
        out = [
            f"peak sink: measured {self.measured_peak:.3f} m, simulated {self.simulated_peak:.3f} m "
            f"(error {100 * self.peak_error:.1f}%)",
            f"shape error (RMS over crossing windows / measured peak): {100 * self.shape_error:.1f}%",
        ]
        for k, (m, s) in enumerate(self.event_peaks):
            out.append(f"  crossing {k + 1}: measured {m:.3f} m, simulated {s:.3f} m")
        return out


def windows(times: np.ndarray, crossings: np.ndarray, before: float = 0.3, after: float = 1.2) -> np.ndarray:
    mask = np.zeros(len(times), dtype=bool)
    for c in crossings:
        mask |= (times >= c - before) & (times <= c + after)
    return mask


def run_calibration(
    flight: Flight | None = None, config=None, profile="crazyflie21", middle_simulated=False
) -> CalibrationReport:
    """Replay cf51/cf52, simulate cf50 at its set-point height; compare the sinks."""
    from windres import _core
    from windres.sim.runner import default_config, sim_drone

    flight = flight if flight is not None else load_flight()
    cfg = config if config is not None else default_config()
    refs = flight.positions.copy()
    refs[:, 0, 2] = flight.setpoint_z  # the lowest drone holds its set-point height
    mid_set = float(np.median(flight.positions[:, 1, 2]))
    scripted = [0, 1, 1]
    if middle_simulated:
        refs[:, 1, 2] = mid_set
        scripted = [0, 0, 1]
    cfg.max_time = (len(flight.times) - 1) * GRID_DT
    cfg.stop_when_done = False
    cfg.record_interval = GRID_DT
    res = _core.sim_run_references(sim_drone(profile), np.ascontiguousarray(refs), GRID_DT, scripted, cfg)
    sim_pos = np.asarray(res.positions)[: len(flight.times)]
    meas = flight.positions[:, 0, 2] - flight.setpoint_z
    simd = sim_pos[:, 0, 2] - flight.setpoint_z
    mask = windows(flight.times, flight.crossings)
    mpeak = float(-meas[mask].min())
    speak = float(-simd[mask].min())
    events = []
    for c in flight.crossings:
        w = windows(flight.times, np.array([c]))
        events.append((float(-meas[w].min()), float(-simd[w].min())))
    shape = float(np.sqrt(np.mean((simd[mask] - meas[mask]) ** 2)) / mpeak)
    rep = CalibrationReport(flight.times, meas, simd, mpeak, speak, abs(speak - mpeak) / mpeak, shape, events)
    if middle_simulated:
        mm = flight.positions[:, 1, 2] - mid_set
        ms = sim_pos[:, 1, 2] - mid_set
        rep.middle_measured_peak = float(-mm[mask].min())
        rep.middle_simulated_peak = float(-ms[mask].min())
        rep.simulated_sink_middle = ms
    return rep
