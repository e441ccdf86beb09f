"""`windres view`: the self-contained 3D page of a plan or a simulator run, rendered in headless
Chromium (not blank; the drones are drawn at different places at two slider times), and the
scene it shows (states, wind entries, closest approaches, deviations from the plan)."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

import windres
from windres.cli import main
from windres.profiles import profile_dict
from windres.viewer.analysis import ARRIVED, FLYING, WAITING, closest_approaches
from windres.viewer.page import scene_payload
from windres.viewer.scene import scene_from_plan, scene_from_run

CHROMIUM = next((c for c in ("chromium", "chromium-browser", "google-chrome") if shutil.which(c)), None)
STATE_RGB = np.array([[0x9E, 0x9E, 0x9E], [0x1F, 0x77, 0xB4], [0x2C, 0xA0, 0x2C]]) / 255
WINDOW = (1000, 700)


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("view")
    starts = np.array([[0, 0, 1], [2, 0, 1], [1, -1, 1], [1, 1, 1.5], [3, 3, 1]], float)
    goals = np.array([[2, 0, 1], [0, 0, 1], [1, 1, 1], [1, -1, 1.5], [3, 3, 1]], float)
    # The sequential construction's detours: drones delayed, detoured and hovering, each state shown.
    plan = windres.plan(windres.Problem(starts, goals), assign="identity", smooth=False)
    plan.save(tmp / "plan.json")
    return plan, tmp / "plan.json"


def _screenshot(page, frame, out):
    subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--hide-scrollbars",
            f"--window-size={WINDOW[0]},{WINDOW[1]}",
            "--virtual-time-budget=20000",
            f"--screenshot={out}",
            f"file://{page}#frame={frame}",
        ],
        check=True,
        capture_output=True,
        timeout=180,
    )
    import matplotlib.image

    return matplotlib.image.imread(out)[:, :, :3]


def _drone_pixels(image):
    """Pixels of the state colours inside the 3D plot (legend on the left and slider below left out)."""
    region = np.zeros(image.shape[:2], bool)
    region[70:520, 200:] = True
    near = np.min(np.linalg.norm(image[:, :, None, :] - STATE_RGB[None, None], axis=3), axis=2) < 0.08
    return near & region


@pytest.mark.skipif(CHROMIUM is None, reason="needs Chromium (scripts/install.sh installs the Debian package)")
def test_page_renders_in_headless_chromium_with_drones_moving(tmp_path, planned):
    plan, path = planned
    page = tmp_path / "plan.html"
    assert main(["view", str(path), "-o", str(page), "--frames", "41"]) == 0
    first = _screenshot(page, 0, tmp_path / "a.png")
    later = _screenshot(page, 25, tmp_path / "b.png")
    assert first.shape[:2] == (WINDOW[1], WINDOW[0])
    for image in (first, later):
        assert np.mean(np.any(image < 0.9, axis=2)) > 0.01  # not blank: axes, lines, drones, controls
    a, b = _drone_pixels(first), _drone_pixels(later)
    assert a.sum() > 20 and b.sum() > 20  # the drones are drawn
    assert (a ^ b).sum() > 0.3 * min(a.sum(), b.sum())  # ... and elsewhere at the later slider time


def test_page_is_self_contained(tmp_path, planned):
    _, path = planned
    page = tmp_path / "p.html"
    assert main(["view", str(path), "-o", str(page)]) == 0
    text = page.read_text()
    assert "<script src" not in text and "Plotly.newPlot" in text and len(text) > 1_000_000  # plotly.js embedded
    assert main(["view", str(path), "-o", str(page)]) == 2  # never overwritten without --force


def test_plan_scene_states_frames_and_approaches(planned):
    plan, _ = planned
    scene = scene_from_plan(plan, frames=50)
    assert len(scene.times) == 50 and scene.positions.shape == (50, plan.n, 3)
    delayed = int(np.argmax(plan.start_times))
    for k, t in enumerate(scene.times):
        expected = (
            WAITING
            if t < plan.start_times[delayed]
            else (FLYING if t < plan.start_times[delayed] + plan.durations[delayed] else ARRIVED)
        )
        assert scene.states[k, delayed] == expected
    assert np.all(scene.states[:, 4] == ARRIVED)  # never moves
    t = np.linspace(0, plan.makespan, 2001)
    pos = plan.positions(t)
    true_min = min(np.linalg.norm(pos[:, i] - pos[:, j], axis=1).min() for i in range(plan.n) for j in range(i))
    assert scene.approaches[0].distance == pytest.approx(true_min, abs=0.02)
    payload = scene_payload(scene)
    assert len(payload["positions"]) == 50 and len(payload["states"][0]) == plan.n


def test_wind_entries_are_marked(tmp_path):
    # one drone passes 0.3 m under a hovering one: validation reports a wind entry, the page marks it
    pieces = [[], [windres.Piece(4.0, np.array([[-1.0, 0.5, 0, 0, 0, 0, 0, 0], [0] * 8, [1.3] + [0] * 7, [0] * 8]))]]
    plan = windres.TimedPlan(
        np.array([[0, 0, 1.6], [-1, 0, 1.3]]),
        np.array([[0, 0, 1.6], [1, 0, 1.3]]),
        np.zeros(2),
        pieces,
        profile=profile_dict("crazyflie21"),
    )
    scene = scene_from_plan(plan)
    assert scene.markers and {m.kind for m in scene.markers} == {"wind"}
    assert abs(scene.markers[0].place[0]) < 0.5
    groups = scene_payload(scene)["markers"]
    assert groups[0]["name"].startswith("wind-buffer entries")


def test_run_scene_measures_deviation_from_the_plan(tmp_path, planned):
    plan, path = planned
    assert main(["simulate", str(path), "-o", str(tmp_path / "run.csv")]) == 0
    scene = scene_from_run(tmp_path / "run.csv", plan, frames=30)
    assert scene.deviation.shape == (30, plan.n)
    np.testing.assert_allclose(scene.deviation, np.linalg.norm(scene.positions - plan.positions(scene.times), axis=2))
    assert scene.deviation.max() > 0  # downwash and the controller move the flown drones off their lines
    assert main(["view", str(tmp_path / "run.csv"), "--plan", str(path), "-o", str(tmp_path / "run.html")]) == 0
    alone = scene_from_run(tmp_path / "run.csv")
    assert alone.deviation is None and alone.states[0, 0] == WAITING and alone.states[-1, 0] == ARRIVED


@pytest.mark.parametrize(
    "text, expected",
    [
        ("a,b\n1,2\n", "expected a windres simulate CSV"),
        ("t,drone,x,y,z,vx,vy,vz\n0,0,0,0,1,0,0,0\n0,1,1,0,1,0,0,0\n0.01,0,0,0,1,0,0,0\n", "one per drone"),
        ("t,drone,x,y,z,vx,vy,vz\n0,0,0,0,1,0,0,0\n0,0,0,0,x,0,0,0\n", "not a windres simulate CSV"),
    ],
)
def test_bad_run_csv_is_one_line(tmp_path, capsys, text, expected):
    (tmp_path / "run.csv").write_text(text)
    assert main(["view", str(tmp_path / "run.csv"), "-o", str(tmp_path / "v.html")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and expected in err
    assert not (tmp_path / "v.html").exists()


def test_closest_approaches_find_the_nearest_pair():
    times = np.linspace(0, 1, 11)
    pos = np.zeros((11, 3, 3))
    pos[:, 1, 0] = 5.0
    pos[:, 2, 0] = 5.0 + np.abs(times - 0.6) + 0.2  # drone 2 comes within 0.2 m of drone 1 at t = 0.6
    best = closest_approaches(times, pos, 1)[0]
    assert best.drones == (1, 2) and best.time == pytest.approx(0.6) and best.distance == pytest.approx(0.2)
