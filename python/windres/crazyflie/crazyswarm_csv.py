"""Crazyswarm / uav_trajectories CSV: one trajectory per file, a header row
`duration,x^0..x^7,y^0..y^7,z^0..z^7,yaw^0..yaw^7` (33 columns), then one row per polynomial piece
(coefficients in ascending powers of the piece's local time, exactly as in the plan file).

Reading also accepts `#` comment lines and blank lines, as hand-written files often have them."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from windres.errors import InputError
from windres.timed_plan import DEGREE, Piece

AXES = ("x", "y", "z", "yaw")
COLUMNS = ["duration"] + [f"{a}^{k}" for a in AXES for k in range(DEGREE + 1)]
N_COLUMNS = len(COLUMNS)  # 33


def format_csv(pieces: list[Piece]) -> str:
    # repr() of a float is the shortest string that reads back to the same double: lossless
    lines = [",".join(COLUMNS)]
    for p in pieces:
        values = [float(p.duration)] + np.asarray(p.coeffs, dtype=float).ravel().tolist()
        lines.append(",".join(repr(v) for v in values))
    return "\n".join(lines) + "\n"


def write_csv(path, pieces: list[Piece]) -> None:
    Path(path).write_text(format_csv(pieces))


def read_csv(path) -> list[Piece]:
    path = Path(path)
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text file") from None
    pieces = []
    seen_header = False
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        cells = [c.strip() for c in line.split(",")]
        if len(cells) == N_COLUMNS + 1 and cells[-1] == "":
            cells = cells[:-1]  # tolerate a trailing comma
        if not seen_header and not pieces and not _is_number(cells[0]):
            if len(cells) != N_COLUMNS or cells[0].lower() != "duration":
                raise InputError(
                    f"{path}: row {lineno}: header must be {N_COLUMNS} columns starting with 'duration' "
                    f"(duration,x^0..x^7,y^0..y^7,z^0..z^7,yaw^0..yaw^7), got {len(cells)} starting with {cells[0]!r}"
                )
            seen_header = True
            continue
        if len(cells) != N_COLUMNS:
            raise InputError(
                f"{path}: row {lineno}: expected {N_COLUMNS} columns (duration, 8 coefficients each for x, y, z, yaw), "
                f"got {len(cells)}"
            )
        values = []
        for col, cell in enumerate(cells):
            try:
                v = float(cell)
            except ValueError:
                raise InputError(f"{path}: row {lineno}, column {COLUMNS[col]}: {cell!r} is not a number") from None
            if not math.isfinite(v):
                raise InputError(f"{path}: row {lineno}, column {COLUMNS[col]}: value {cell!r} is not finite")
            values.append(v)
        if values[0] < 0:
            raise InputError(f"{path}: row {lineno}: duration {values[0]} is negative")
        pieces.append(Piece(values[0], np.array(values[1:]).reshape(4, DEGREE + 1)))
    if not pieces:
        raise InputError(
            f"{path}: no trajectory pieces (expected a header row and at least one row of {N_COLUMNS} numbers)"
        )
    return pieces


def _is_number(cell: str) -> bool:
    try:
        float(cell)
        return True
    except ValueError:
        return False
