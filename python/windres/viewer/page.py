"""Write a Scene as one self-contained HTML page: plotly.js (from the plotly package) and the scene
are embedded, so the page opens without a network. Coordinates are stored in whole millimetres."""

from __future__ import annotations

import html
import json
import os
from pathlib import Path

import numpy as np

from windres.errors import require
from windres.viewer.analysis import STATE_NAMES
from windres.viewer.page_js import VIEWER_JS
from windres.viewer.scene import Scene

MARKER_COLORS = {"wind": "#d62728", "safety": "#9467bd", "collision": "#000000"}
MARKER_NAMES = {"wind": "wind-buffer entries", "safety": "safety-buffer overlaps", "collision": "collisions"}
PLAYBACK_S = 20.0  # s: longer flights play faster than real time, in about this long


def _mm(a) -> list:
    return np.round(np.asarray(a, dtype=float) * 1000).astype(np.int64).tolist()


def scene_payload(scene: Scene) -> dict:
    """The compact JSON the page script reads (see page_js)."""
    n, frames = scene.n, len(scene.times)
    duration = float(scene.times[-1] - scene.times[0])
    payload = {
        "title": html.escape(scene.title),
        "n": n,
        "times": [round(float(t), 3) for t in scene.times],
        "positions": [_mm(p.ravel()) for p in scene.positions],
        "states": ["".join(map(str, row)) for row in np.asarray(scene.states, dtype=int)],
        "state_names": list(STATE_NAMES),
        "tracks": [_mm(t.ravel()) for t in scene.tracks],
        "goals": _mm(scene.goals),
        "markers": _marker_groups(scene),
        "approaches": [{"segment": _mm(a.places.ravel()), "text": _approach_text(a)} for a in scene.approaches],
        "planned": [_mm(p.ravel()) for p in scene.planned] if scene.planned is not None else None,
        "deviation": [_mm(d) for d in scene.deviation] if scene.deviation is not None else None,
        "marker_size": 4 if n <= 200 else 2.5,
        "frame_ms": max(20, round(1000 * min(duration, PLAYBACK_S) / max(frames - 1, 1))),
    }
    return payload


def _approach_text(a) -> str:
    return f"drones {a.drones[0]} and {a.drones[1]}: {a.distance:.3f} m apart at t = {a.time:.2f} s"


def _marker_groups(scene: Scene) -> list[dict]:
    groups = []
    for kind, name in MARKER_NAMES.items():
        chosen = [m for m in scene.markers if m.kind == kind]
        if chosen:
            places = np.array([m.place for m in chosen], dtype=float)
            groups.append(
                {
                    "name": f"{name} ({len(chosen)})",
                    "color": MARKER_COLORS[kind],
                    "x": _mm(places[:, 0]),
                    "y": _mm(places[:, 1]),
                    "z": _mm(places[:, 2]),
                    "text": [m.text for m in chosen],
                }
            )
    return groups


def render_html(scene: Scene) -> str:
    plotly_offline = require("plotly.offline", "viz")
    notes = "".join(f"<li>{html.escape(line)}</li>" for line in scene.notes)
    data = json.dumps(scene_payload(scene), separators=(",", ":")).replace("</", "<\\/")
    return (
        '<!DOCTYPE html>\n<html><head><meta charset="utf-8">'
        f"<title>{html.escape(scene.title)}</title>"
        "<style>body{margin:0;font-family:sans-serif}#notes{margin:4px 12px;font-size:13px;color:#333}"
        "#notes li{display:inline;margin-right:18px}#plot{width:100vw;height:calc(100vh - 28px)}</style>"
        f'</head><body><ul id="notes">{notes}</ul><div id="plot"></div>\n'
        f"<script>{plotly_offline.get_plotlyjs()}</script>\n"
        f"<script>const WINDRES_SCENE = {data};</script>\n<script>{VIEWER_JS}</script>\n</body></html>\n"
    )


def write_html(scene: Scene, path) -> int:
    """Write the page atomically; returns its size in bytes."""
    path = Path(path)
    text = render_html(scene)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path.stat().st_size
