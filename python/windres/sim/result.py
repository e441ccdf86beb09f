"""SimResult: one simulation run as numpy arrays plus the safety and makespan metrics, with CSV
(trajectories) and JSON (metrics) writers."""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass
class Collision:
    i: int
    j: int
    t_begin: float
    t_end: float
    min_distance: float


@dataclass
class SimResult:
    controller: str
    dt: float
    times: np.ndarray  # (F,)
    positions: np.ndarray  # (F, n, 3)
    velocities: np.ndarray  # (F, n, 3)
    goals: np.ndarray | None
    makespan: float  # nan if not reached
    reached: bool
    deadlock: bool
    deadlock_time: float
    timed_out: bool
    end_time: float
    collisions: list[Collision] = field(default_factory=list)
    min_separation: float = math.inf
    min_separation_pair: tuple[int, int] | None = None
    min_separation_time: float = math.nan
    wind_time: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (n,) s in others' wind buffers
    plan_makespan: float | None = None
    neighbor_builds: int = 0  # steps that rebuilt the neighbour grid and lists (grid mode; diagnostics)

    @property
    def n(self) -> int:
        return self.positions.shape[1]

    @property
    def collision_count(self) -> int:
        return len(self.collisions)

    @staticmethod
    def from_core(res, goals=None, plan_makespan=None) -> SimResult:
        pair = (res.min_separation_i, res.min_separation_j) if res.min_separation_i >= 0 else None
        return SimResult(
            controller=res.controller,
            dt=res.dt,
            times=np.asarray(res.times),
            positions=np.asarray(res.positions),
            velocities=np.asarray(res.velocities),
            goals=goals,
            makespan=float(res.makespan),
            reached=bool(res.reached),
            deadlock=bool(res.deadlock),
            deadlock_time=float(res.deadlock_time),
            timed_out=bool(res.timed_out),
            end_time=float(res.end_time),
            collisions=[Collision(*c) for c in res.collisions],
            min_separation=float(res.min_separation),
            min_separation_pair=pair,
            min_separation_time=float(res.min_separation_time),
            wind_time=np.asarray(res.wind_time, dtype=float),
            plan_makespan=plan_makespan,
            neighbor_builds=int(res.neighbor_builds),
        )

    def metrics(self) -> dict:
        def num(x):
            return None if x is None or not math.isfinite(x) else float(x)

        return {
            "format": "windres.simulation",
            "version": 1,
            "controller": self.controller,
            "n": self.n,
            "dt": self.dt,
            "makespan": num(self.makespan),
            "plan_makespan": num(self.plan_makespan) if self.plan_makespan is not None else None,
            "reached": self.reached,
            "deadlock": self.deadlock,
            "deadlock_time": num(self.deadlock_time),
            "timed_out": self.timed_out,
            "end_time": self.end_time,
            "collisions": [c.__dict__ for c in self.collisions],
            "collision_count": self.collision_count,
            "min_separation": num(self.min_separation),
            "min_separation_pair": list(self.min_separation_pair) if self.min_separation_pair else None,
            "min_separation_time": num(self.min_separation_time),
            "wind_time": [float(x) for x in self.wind_time],
            "total_wind_time": float(np.sum(self.wind_time)),
        }

    def summary(self) -> str:
        ms = f"{self.makespan:.2f} s" if math.isfinite(self.makespan) else "not reached"
        sep = f"{self.min_separation:.3f} m" if math.isfinite(self.min_separation) else "> radius"
        flags = [f for f, on in (("DEADLOCK", self.deadlock), ("TIMED OUT", self.timed_out)) if on]
        lines = [
            f"controller {self.controller}, {self.n} drones, dt {self.dt:g} s, simulated {self.end_time:.2f} s",
            f"makespan      {ms}" + (f" (plan {self.plan_makespan:.2f} s)" if self.plan_makespan is not None else ""),
            f"collisions    {self.collision_count}"
            + (
                ""
                if not self.collisions
                else " ("
                + ", ".join(f"{c.i}-{c.j}@{c.t_begin:.2f}s" for c in self.collisions[:5])
                + ("..." if len(self.collisions) > 5 else "")
                + ")"
            ),
            f"min separation {sep}",
            f"wind time     {float(np.sum(self.wind_time)):.2f} drone-s in others' wind buffers",
        ]
        if flags:
            lines.append("flags         " + ", ".join(flags))
        return "\n".join(lines)

    def to_csv(self, path) -> None:
        """Trajectories: one row per (frame, drone): t,drone,x,y,z,vx,vy,vz."""
        path = Path(path)
        F, n = self.positions.shape[:2]
        t = np.repeat(self.times, n)
        d = np.tile(np.arange(n), F)
        data = np.column_stack([t, d, self.positions.reshape(-1, 3), self.velocities.reshape(-1, 3)])
        tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
        with open(tmp, "w", newline="") as f:
            f.write("t,drone,x,y,z,vx,vy,vz\n")
            np.savetxt(f, data, delimiter=",", fmt=["%.4f", "%d"] + ["%.6f"] * 6)
        os.replace(tmp, path)

    def to_json(self, path) -> None:
        path = Path(path)
        tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
        with open(tmp, "w") as f:
            json.dump(self.metrics(), f, indent=1)
        os.replace(tmp, path)
