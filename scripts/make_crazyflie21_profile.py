"""Write python/windres/profiles/crazyflie21.yaml: the built-in Crazyflie 2.1 profile.

The anemometer grid of the paper (Fig. 4) and its stopping-distance experiment (Fig. 3) are not in
the paper's text, so both tables are generated here from documented models (docs/profiles.md):
- wind readings: maximum air speed around a hovering drone from windres' calibrated downwash model
  (windres.sim.hover_wind_speeds) when the simulator is built, else a round-jet model from momentum
  theory;
- stopping distances: reaction distance plus braking at a tilt-limited deceleration.
Re-run after recalibrating the downwash model:  python scripts/make_crazyflie21_profile.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml

OUT = Path(__file__).resolve().parents[1] / "python" / "windres" / "profiles" / "crazyflie21.yaml"

# Crazyflie 2.1 (Bitcraze datasheet): 27 g take-off weight, 92 mm motor-to-motor diagonal
# (arm 46 mm), 45-47 mm propellers; the Neural-Swarm drones carried mocap markers (about 32 g).
MASS = 0.032
ROTORS = 4
ROTOR_RADIUS = 0.0235
ARM = 0.046
RHO = 1.225


def jet_speeds(heights: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Round-jet model: momentum-theory induced velocity at the rotor disk, centre-line decay
    u_c = U0 * x_c / (x_c + depth) (turbulent round jet, u_c ~ 1/x far from the source) and a
    Gaussian radial profile whose half-width spreads linearly with depth."""
    thrust = MASS * 9.81
    area = ROTORS * math.pi * ROTOR_RADIUS**2
    u0 = math.sqrt(thrust / (2 * RHO * area))
    d_eq = 2 * math.sqrt(area / math.pi)
    x_c = 5.8 * d_eq  # potential-core-like length of a round jet (Pope, Turbulent Flows, Ch. 5)
    out = np.zeros((len(heights), len(radii)))
    for i, h in enumerate(heights):
        depth = -h
        for j, r in enumerate(radii):
            if depth >= 0:
                uc = u0 * x_c / (x_c + depth)
                half = ARM + ROTOR_RADIUS + 0.1 * depth
            else:  # inflow above the rotor plane: weak and confined to the disk
                uc = 0.5 * u0 * math.exp(-((depth / 0.03) ** 2))
                half = ARM + ROTOR_RADIUS
            out[i, j] = uc * math.exp(-math.log(2) * (r / half) ** 2)
    return out


def hover_speeds(heights, radii):
    try:
        from windres.profiles import load_profile
        from windres.sim import hover_wind_speeds  # calibrated simulator model

        return np.asarray(hover_wind_speeds(load_profile("crazyflie21"), heights, radii)), "windres.sim downwash model"
    except Exception:  # the simulator is not built: fall back to the round-jet formula
        return jet_speeds(heights, radii), "round-jet model (scripts/make_crazyflie21_profile.py)"


def stopping_table():
    """s = v * t_react + v^2 / (2 a_brake(theta)); upward flights brake with gravity's help."""
    speeds = np.round(np.arange(0.0, 2.01, 0.25), 3)
    elevations = [-90, -60, -30, 0, 30, 60, 90]
    t_react = 0.1  # one 10 Hz set-point period of a radio-commanded swarm
    table = []
    for v in speeds:
        row = []
        for e in elevations:
            a_brake = 2.0 + 1.0 * math.sin(math.radians(e))
            row.append(round(float(v * t_react + v * v / (2 * a_brake)), 4))
        table.append(row)
    return [float(s) for s in speeds], elevations, table


def main():
    heights = np.round(np.arange(0.1, -1.5 - 1e-9, -0.05), 3)[::-1]
    radii = np.round(np.arange(0.0, 0.5 + 1e-9, 0.025), 3)
    speeds, source = hover_speeds(heights, radii)
    sp, el, dist = stopping_table()
    profile = {
        "name": "crazyflie21",
        "description": "Bitcraze Crazyflie 2.1 with motion-capture markers",
        "body": {"radius": 0.065, "height": 0.03},
        "safety": {"radius": 0.1, "height": 0.12},
        "limits": {"v_horizontal": 1.0, "v_vertical": 0.5, "a_horizontal": 1.0, "a_vertical": 0.5},
        "rotor": {"mass": MASS, "rotor_count": ROTORS, "rotor_radius": ROTOR_RADIUS, "arm_length": ARM},
        "stopping_distance": {"speeds": sp, "elevations_deg": el, "distances": dist},
        "wind": {
            "threshold": 1.5,
            "growth_per_speed": 0.3,
            "readings": {
                "heights": heights.tolist(),
                "radii": radii.tolist(),
                "speeds": np.round(speeds, 3).tolist(),
                "source": source,
            },
        },
        "sources": {
            "body": "Crazyflie 2.1 datasheet: 92 mm motor-to-motor, 29 mm high; 65 mm radius covers the propeller tips",
            "safety": "body plus 35 mm horizontal and 45 mm vertical margin for position-estimate error (mocap)",
            "limits": "conservative swarm-show settings for Crazyswarm goTo/trajectories; not a hardware limit",
            "rotor": "mass with markers as flown in the Neural-Swarm data (windres/data/neural-swarm); 47 mm props",
            "stopping_distance": "model: 0.1 s reaction + braking at 2 m/s^2 (+/- 1 m/s^2 with elevation); "
            "the paper's Fig. 3 data are not published",
            "wind": "readings from the downwash model calibrated on Neural-Swarm flights "
            "(a drone 0.29 m below sinks 0.13 m); "
            "threshold 1.5 m/s",
        },
    }
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with open(OUT, "w") as f:
        f.write(
            "# Built-in Crazyflie 2.1 profile, generated by scripts/make_crazyflie21_profile.py (docs/profiles.md).\n"
        )
        yaml.safe_dump(profile, f, sort_keys=False, default_flow_style=None, width=200)
    print(f"wrote {OUT} (wind readings from {source})")


if __name__ == "__main__":
    main()
