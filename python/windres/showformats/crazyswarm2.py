"""Crazyswarm2 export: a folder that Crazyswarm2 (ROS 2) flies as it is.

    crazyflies.yaml        fileversion 3: one robot per drone (cf1, cf2, ...) with uri and initial_position
    trajectories/cfK.csv   uav_trajectories CSV per moving drone (crazyflie_py's Trajectory.loadcsv)
    show.yaml              start pose, start time and group mask per robot; the start commands in order
    fly_show.py            the launch script (uploadTrajectory, setGroupMask, startTrajectory)

Drones that share a start time share a group mask bit, so one broadcast starts them all; the
Crazyflie has 8 group bits, given to the 8 most crowded start times, the rest are started one by
one. See docs/show-tools.md."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import yaml

from windres.crazyflie import crazyswarm_csv
from windres.crazyflie.export import DEFAULT_TOLERANCE, plan_trajectories, prepare_output_dir
from windres.errors import InputError
from windres.showformats.crazyswarm2_script import FLY_SHOW
from windres.timed_plan import TimedPlan

FILEVERSION = 3
GROUP_BITS = 8  # Crazyflie group masks are one byte
DRONES_PER_RADIO = 15  # Crazyswarm's rule of thumb for one Crazyradio
MAX_DEFAULT_ADDRESS = 0xFF  # default addresses E7E7E7E7XX: one byte for the drone
ROBOT_TYPE = "cf21"


def robot_name(drone: int) -> str:
    return f"cf{drone + 1}"


def default_uri(drone: int) -> str:
    """Crazyswarm's address convention (E7E7E7E7 + id in hex), 15 drones per radio."""
    return f"radio://{drone // DRONES_PER_RADIO}/80/2M/E7E7E7E7{drone + 1:02X}"


def export_crazyswarm2(
    plan: TimedPlan,
    out_dir,
    force: bool = False,
    uris: dict[int, str] | None = None,
    allow_refit: bool = False,
    tolerance: float = DEFAULT_TOLERANCE,
):
    """Write the Crazyswarm2 folder; returns (written paths, fit reports)."""
    if uris is None:
        if plan.n > MAX_DEFAULT_ADDRESS:
            raise InputError(
                f"{plan.n} drones need more radio addresses than the default E7E7E7E7XX scheme has "
                f"({MAX_DEFAULT_ADDRESS}); give them with --swarm FILE"
            )
        uris = {i: default_uri(i) for i in range(plan.n)}
    trajs, reports = plan_trajectories(plan, False, allow_refit, tolerance)  # checks the trajectory memory first
    out = prepare_output_dir(out_dir, force)
    (out / "trajectories").mkdir(exist_ok=True)
    written = []
    for traj in trajs:
        if traj.pieces:
            path = out / "trajectories" / f"{robot_name(traj.drone)}.csv"
            crazyswarm_csv.write_csv(path, traj.pieces)
            written.append(path)
    masks, starts = group_masks(plan)
    files = {
        "crazyflies.yaml": _crazyflies_yaml(plan, uris),
        "show.yaml": _show_yaml(plan, masks, starts),
        "fly_show.py": FLY_SHOW,
    }
    for name, text in files.items():
        (out / name).write_text(text)
        written.append(out / name)
    return written, reports


def group_masks(plan: TimedPlan):
    """Group mask per drone (0: none) and the start commands [{time, group_mask, unicast}] in time order."""
    moving = [i for i in range(plan.n) if plan.pieces[i]]
    crowd = Counter(float(plan.start_times[i]) for i in moving)
    ranked = sorted(crowd, key=lambda t: (-crowd[t], t))[:GROUP_BITS]
    bit = {t: 1 << k for k, t in enumerate(sorted(ranked)) if crowd[t] > 1}
    masks = {i: bit.get(float(plan.start_times[i]), 0) if i in moving else 0 for i in range(plan.n)}
    starts = []
    for t in sorted(crowd):
        unicast = [robot_name(i) for i in moving if float(plan.start_times[i]) == t and not masks[i]]
        starts.append({"time": t, "group_mask": bit.get(t, 0), "unicast": unicast})
    return masks, starts


def _crazyflies_yaml(plan: TimedPlan, uris: dict[int, str]) -> str:
    robots = {}
    for i in range(plan.n):
        x, y, _ = (float(v) for v in plan.starts[i])
        robots[robot_name(i)] = {"enabled": True, "uri": uris[i], "initial_position": [x, y, 0.0], "type": ROBOT_TYPE}
    config = {
        "fileversion": FILEVERSION,
        "robots": robots,
        "robot_types": {
            ROBOT_TYPE: {
                "motion_capture": {"enabled": True, "marker": "default_single_marker", "dynamics": "default"},
                "big_quad": False,
                "battery": {"voltage_warning": 3.8, "voltage_critical": 3.7},
            }
        },
        "all": {
            "firmware_params": {"commander": {"enHighLevel": 1}, "stabilizer": {"estimator": 2, "controller": 2}},
            "broadcasts": {"num_repeats": 15, "delay_between_repeats_ms": 1},
        },
    }
    head = (
        "# written by windres export --format crazyswarm2: robot cfK is plan drone K-1; initial_position is the\n"
        "# ground point below the drone's start pose (it takes off vertically from there)\n"
    )
    return head + yaml.safe_dump(config, sort_keys=False)


def _show_yaml(plan: TimedPlan, masks: dict[int, int], starts: list) -> str:
    robots = {}
    for i in range(plan.n):
        robots[robot_name(i)] = {
            "drone": i,
            "start": [float(v) for v in plan.starts[i]],
            "start_time": float(plan.start_times[i]),
            "trajectory": f"trajectories/{robot_name(i)}.csv" if plan.pieces[i] else None,
            "group_mask": masks[i],
        }
    body = {
        "format": "windres.crazyswarm2-show",
        "version": 1,
        "makespan": float(plan.makespan),
        "robots": robots,
        "starts": starts,
    }
    return "# read by fly_show.py: times in seconds after the show start\n" + yaml.safe_dump(body, sort_keys=False)


def shared_ground_points(plan: TimedPlan, radius: float) -> list[tuple[int, int]]:
    """Pairs whose start poses stand above one another (closer than `radius` horizontally): they
    cannot both take off vertically from the ground below their starts."""
    xy = np.asarray(plan.starts, dtype=float)[:, :2]
    d = np.linalg.norm(xy[:, None, :] - xy[None, :, :], axis=2)
    i, j = np.nonzero(np.triu(d < radius, k=1))
    return list(zip(i.tolist(), j.tolist()))


def load_uris(path, n: int) -> dict[int, str]:
    """Radio URIs from a windres swarm file (the one `windres fly` reads)."""
    from windres.crazyflie.swarm_file import load_swarm

    swarm = load_swarm(Path(path))
    swarm.check_plan(n)
    return swarm.uris
