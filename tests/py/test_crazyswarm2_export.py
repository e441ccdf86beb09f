"""`windres export --format crazyswarm2`: crazyflies.yaml (fileversion 3), per-drone CSVs, show.yaml
with group masks, and a launch script that, run against a stand-in crazyflie_py, starts every
trajectory at its planned time."""

from __future__ import annotations

import importlib.util
import sys
import types

import numpy as np
import pytest
import yaml

import windres
from windres.cli import main
from windres.crazyflie import crazyswarm_csv
from windres.errors import InputError
from windres.showformats.crazyswarm2 import export_crazyswarm2, group_masks
from windres.timed_plan import TimedPlan


@pytest.fixture
def planned(tmp_path):
    starts = np.array([[0, 0, 1], [2, 0, 1], [1, -1, 1], [1, 1, 1.5], [3, 3, 1]], float)
    goals = np.array([[2, 0, 1], [0, 0, 1], [1, 1, 1], [1, -1, 1.5], [3, 3, 1]], float)
    # Rest-to-rest detours (not smooth trajectories, which all start at once): drones leave at different times.
    plan = windres.plan(windres.Problem(starts, goals), assign="identity", smooth=False)
    assert len(set(plan.start_times[plan.durations > 0])) > 1 and plan.durations[4] == 0
    plan.save(tmp_path / "plan.json")
    return plan, tmp_path / "plan.json"


def _export(tmp_path, path, *extra):
    assert main(["export", str(path), "--format", "crazyswarm2", str(tmp_path / "cs2"), *extra]) == 0
    return tmp_path / "cs2"


def test_crazyflies_yaml_lists_every_drone(tmp_path, planned):
    plan, path = planned
    out = _export(tmp_path, path)
    config = yaml.safe_load((out / "crazyflies.yaml").read_text())
    assert config["fileversion"] == 3
    assert list(config["robots"]) == [f"cf{i + 1}" for i in range(plan.n)]
    for i, robot in enumerate(config["robots"].values()):
        assert robot["enabled"] is True and robot["type"] in config["robot_types"]
        assert robot["uri"] == f"radio://0/80/2M/E7E7E7E7{i + 1:02X}"
        assert robot["initial_position"] == pytest.approx([plan.starts[i][0], plan.starts[i][1], 0.0])
    assert config["all"]["firmware_params"]["commander"]["enHighLevel"] == 1


def test_trajectories_and_start_times_match_the_plan(tmp_path, planned):
    plan, path = planned
    out = _export(tmp_path, path)
    show = yaml.safe_load((out / "show.yaml").read_text())
    assert show["makespan"] == pytest.approx(plan.makespan)
    started = []
    for start in show["starts"]:
        group = [n for n, r in show["robots"].items() if start["group_mask"] and r["group_mask"] == start["group_mask"]]
        started += group + start["unicast"]
        for name in group + start["unicast"]:
            assert show["robots"][name]["start_time"] == start["time"]
    for i in range(plan.n):
        robot = show["robots"][f"cf{i + 1}"]
        assert robot["start"] == pytest.approx(plan.starts[i]) and robot["start_time"] == plan.start_times[i]
        if not plan.pieces[i]:
            assert robot["trajectory"] is None and f"cf{i + 1}" not in started
            continue
        assert started.count(f"cf{i + 1}") == 1
        pieces = crazyswarm_csv.read_csv(out / robot["trajectory"])
        assert len(pieces) == len(plan.pieces[i])
        for a, b in zip(pieces, plan.pieces[i]):
            assert a.duration == b.duration
            np.testing.assert_array_equal(a.coeffs, b.coeffs)


class _Clock:
    def __init__(self):
        self.now = 100.0

    def time(self):
        return self.now

    def sleep(self, seconds):
        assert seconds >= 0
        self.now += seconds


class _Drone:
    def __init__(self, name, log, clock):
        self.name, self.log, self.clock, self.mask = name, log, clock, None

    def setGroupMask(self, mask):  # noqa: N802 - crazyflie_py's API
        self.mask = mask

    def uploadTrajectory(self, trajectory_id, offset, trajectory):  # noqa: N802
        self.log.append(("upload", self.name, trajectory.path))

    def takeoff(self, targetHeight, duration):  # noqa: N803
        self.log.append(("takeoff", self.name, targetHeight))

    def goTo(self, goal, yaw, duration):  # noqa: N802
        self.log.append(("goto", self.name, list(goal)))

    def startTrajectory(self, trajectory_id, relative=True):  # noqa: N802
        self.log.append(("start", self.name, self.clock.now, relative))


def _stand_in_crazyflie_py(monkeypatch, names):
    """A crazyflie_py that records what the launch script commands, on a simulated clock."""
    log, clock = [], _Clock()
    drones = {n: _Drone(n, log, clock) for n in names}

    class Server:
        crazyfliesByName = drones

        def startTrajectory(self, trajectory_id, relative=True, groupMask=0):  # noqa: N802, N803
            for d in drones.values():
                if groupMask == 0 or (d.mask or 0) & groupMask:
                    log.append(("start", d.name, clock.now, relative))

        def land(self, targetHeight, duration):  # noqa: N803
            log.append(("land", None, clock.now))

    class Crazyswarm:
        def __init__(self):
            self.timeHelper, self.allcfs = clock, Server()

    class Trajectory:
        def loadcsv(self, path):
            self.path = str(path)

    pkg = types.ModuleType("crazyflie_py")
    pkg.Crazyswarm = Crazyswarm
    sub = types.ModuleType("crazyflie_py.uav_trajectory")
    sub.Trajectory = Trajectory
    monkeypatch.setitem(sys.modules, "crazyflie_py", pkg)
    monkeypatch.setitem(sys.modules, "crazyflie_py.uav_trajectory", sub)
    return log


def test_launch_script_starts_each_trajectory_at_its_start_time(tmp_path, planned, monkeypatch):
    plan, path = planned
    out = _export(tmp_path, path)
    log = _stand_in_crazyflie_py(monkeypatch, [f"cf{i + 1}" for i in range(plan.n)])
    spec = importlib.util.spec_from_file_location("fly_show", out / "fly_show.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.main()
    starts = [e for e in log if e[0] == "start"]
    show_start = min(e[2] for e in starts) - min(plan.start_times[plan.durations > 0])
    moving = [i for i in range(plan.n) if plan.pieces[i]]
    assert sorted(e[1] for e in starts) == sorted(f"cf{i + 1}" for i in moving)  # each once, parked ones never
    for _, name, when, relative in starts:
        i = int(name[2:]) - 1
        assert when - show_start == pytest.approx(plan.start_times[i]) and relative is False
    uploads = {e[1]: e[2] for e in log if e[0] == "upload"}
    assert sorted(uploads) == sorted(f"cf{i + 1}" for i in moving)
    takeoffs = {e[1]: e[2] for e in log if e[0] == "takeoff"}
    assert takeoffs == {f"cf{i + 1}": pytest.approx(plan.starts[i][2]) for i in range(plan.n)}
    land = [e for e in log if e[0] == "land"]
    assert len(land) == 1 and land[0][2] >= show_start + plan.makespan and log[-1][0] == "land"


def test_group_masks_go_to_the_eight_most_crowded_start_times():
    times = [t for t in range(10) for _ in range(2)] + [20.0]  # 10 shared start times, one alone
    n = len(times)
    pieces = [[windres.Piece(1.0, np.zeros((4, 8)))] for _ in range(n)]
    plan = TimedPlan(np.zeros((n, 3)), np.zeros((n, 3)), np.array(times, float), pieces)
    masks, starts = group_masks(plan)
    bits = sorted({m for m in masks.values() if m})
    assert bits == [1 << k for k in range(8)]
    for t in range(10):
        pair = [masks[i] for i in range(n) if times[i] == t]
        assert pair[0] == pair[1]
    assert masks[n - 1] == 0 and starts[-1] == {"time": 20.0, "group_mask": 0, "unicast": [f"cf{n}"]}
    assert sum(len(s["unicast"]) for s in starts) == 2 * 2 + 1


def test_swarm_file_gives_the_uris(tmp_path, planned):
    plan, path = planned
    swarm = tmp_path / "swarm.yaml"
    swarm.write_text("drones:\n" + "".join(f"  {i}: radio://1/90/2M/E7E7E7E7{0xA0 + i:02X}\n" for i in range(plan.n)))
    out = _export(tmp_path, path, "--swarm", str(swarm))
    robots = yaml.safe_load((out / "crazyflies.yaml").read_text())["robots"]
    assert [r["uri"] for r in robots.values()] == [f"radio://1/90/2M/E7E7E7E7{0xA0 + i:02X}" for i in range(plan.n)]


def test_refusals_are_one_line_and_keep_user_files(tmp_path, planned, capsys):
    _, path = planned
    out = tmp_path / "cs2"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    for extra, expected in (([], "already has files"), (["--embed-hold"], "--embed-hold applies")):
        assert main(["export", str(path), "--format", "crazyswarm2", str(out), *extra]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and expected in err
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]


def test_too_many_drones_for_default_addresses_need_a_swarm_file(tmp_path):
    n = 256
    plan = TimedPlan(
        np.arange(n * 3, dtype=float).reshape(n, 3),
        np.arange(n * 3, dtype=float).reshape(n, 3),
        np.zeros(n),
        [[] for _ in range(n)],
    )
    with pytest.raises(InputError, match="--swarm"):
        export_crazyswarm2(plan, tmp_path / "o")
    assert not (tmp_path / "o").exists()
