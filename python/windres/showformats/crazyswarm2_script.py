"""The launch script that `windres export --format crazyswarm2` writes next to crazyflies.yaml. It
runs on the lab computer under ROS 2 with Crazyswarm2's crazyflie_py, not under windres."""

FLY_SHOW = '''#!/usr/bin/env python3
"""Fly a windres plan with Crazyswarm2 (written by `windres export --format crazyswarm2`).

Start the Crazyswarm2 server with the crazyflies.yaml of this folder, then run this script. Every
drone takes off above its initial position to its start height, goes to its start pose, and starts
its uploaded trajectory at its planned start time (one broadcast per group of drones that share a
start time, group masks set below; unicast for the rest). After the last arrival all drones land.
"""
from pathlib import Path

import yaml
from crazyflie_py import Crazyswarm
from crazyflie_py.uav_trajectory import Trajectory

HERE = Path(__file__).resolve().parent
TRAJECTORY_ID = 0
TAKEOFF_S = 3.0  # s: takeoff and landing duration
GOTO_S = 3.0  # s: from the takeoff point to the start pose
SETTLE_S = 1.0  # s: wait after each phase
LAND_HEIGHT = 0.04  # m


def wait_until(time_helper, when):
    delay = when - time_helper.time()
    if delay > 0:
        time_helper.sleep(delay)


def main():
    show = yaml.safe_load((HERE / "show.yaml").read_text())
    swarm = Crazyswarm()
    time_helper, allcfs = swarm.timeHelper, swarm.allcfs
    robots = show["robots"]
    cfs = {name: allcfs.crazyfliesByName[name] for name in robots}
    for name, robot in robots.items():
        cfs[name].setGroupMask(robot["group_mask"])
        if robot["trajectory"]:
            trajectory = Trajectory()
            trajectory.loadcsv(HERE / robot["trajectory"])
            cfs[name].uploadTrajectory(TRAJECTORY_ID, 0, trajectory)

    for name, robot in robots.items():
        cfs[name].takeoff(targetHeight=robot["start"][2], duration=TAKEOFF_S)
    time_helper.sleep(TAKEOFF_S + SETTLE_S)
    for name, robot in robots.items():
        cfs[name].goTo(robot["start"], 0.0, GOTO_S)
    time_helper.sleep(GOTO_S + SETTLE_S)

    show_start = time_helper.time()
    for start in show["starts"]:  # sorted by time
        wait_until(time_helper, show_start + start["time"])
        if start["group_mask"]:
            allcfs.startTrajectory(TRAJECTORY_ID, relative=False, groupMask=start["group_mask"])
        for name in start["unicast"]:
            cfs[name].startTrajectory(TRAJECTORY_ID, relative=False)
    wait_until(time_helper, show_start + show["makespan"] + SETTLE_S)

    allcfs.land(targetHeight=LAND_HEIGHT, duration=TAKEOFF_S)
    time_helper.sleep(TAKEOFF_S + SETTLE_S)


if __name__ == "__main__":
    main()
'''
