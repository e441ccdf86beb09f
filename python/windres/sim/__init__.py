"""Swarm simulator (paper Sec. VIII, Experiment 1): point-mass drones with the profile's limits,
a calibrated downwash model, a plan follower and the IM / BVC / APF baselines.

The loops run in C++ (windres._core); this module converts profiles, plans and arrays.
See docs/simulator.md for the equations and the calibration on real Crazyflie flights.
"""

from __future__ import annotations

from windres.sim.result import SimResult
from windres.sim.runner import (
    CONTROLLERS,
    default_config,
    fly_references,
    hover_wind_speeds,
    set_default_threads,
    sim_drone,
    simulate,
    simulate_references,
)

__all__ = [
    "CONTROLLERS",
    "SimResult",
    "default_config",
    "fly_references",
    "hover_wind_speeds",
    "set_default_threads",
    "sim_drone",
    "simulate",
    "simulate_references",
]
