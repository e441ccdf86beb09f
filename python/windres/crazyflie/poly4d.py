"""Crazyflie Poly4D trajectories: the binary layout the firmware's high-level commander reads from
its trajectory memory, and the memory budget a plan must fit in.

One piece is 8 float32 coefficients for each of x, y, z, yaw (ascending powers of the piece's local
time, as in the plan file) followed by its float32 duration: 33 * 4 = 132 bytes, little endian.
The trajectory memory of a Crazyflie 2.x holds 4096 bytes, so at most 31 pieces.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

import numpy as np

from windres.errors import InputError
from windres.timed_plan import DEGREE, Piece, TimedPlan

MEMORY_BYTES = 4096  # firmware: TRAJECTORY_MEMORY_SIZE
PIECE_BYTES = 4 * (DEGREE + 1) * 4 + 4  # 132
MAX_PIECES = MEMORY_BYTES // PIECE_BYTES  # 31
_PIECE = struct.Struct("<33f")


def pack_piece(piece: Piece) -> bytes:
    c = np.asarray(piece.coeffs, dtype=float).reshape(4, DEGREE + 1)
    return _PIECE.pack(*c.ravel().tolist(), float(piece.duration))


def pack_pieces(pieces: list[Piece]) -> bytes:
    return b"".join(pack_piece(p) for p in pieces)


def unpack_pieces(data: bytes, offset: int = 0, count: int | None = None) -> list[Piece]:
    """Decode Poly4D pieces from raw trajectory-memory bytes (float32, as the firmware sees them)."""
    if count is None:
        count = (len(data) - offset) // PIECE_BYTES
    out = []
    for k in range(count):
        start = offset + k * PIECE_BYTES
        if start + PIECE_BYTES > len(data):
            raise ValueError(f"piece {k} at byte {start} runs past the {len(data)} bytes given")
        v = _PIECE.unpack_from(data, start)
        out.append(Piece(float(v[32]), np.array(v[:32], dtype=float).reshape(4, DEGREE + 1)))
    return out


def to_float32(pieces: list[Piece]) -> list[Piece]:
    """The pieces exactly as a Crazyflie stores them (rounded to float32)."""
    return unpack_pieces(pack_pieces(pieces))


def hold_piece(position, duration: float, yaw: float = 0.0) -> Piece:
    """A constant piece: hover at `position` for `duration` seconds."""
    c = np.zeros((4, DEGREE + 1))
    c[:3, 0] = position
    c[3, 0] = yaw
    return Piece(float(duration), c)


def evaluate(pieces: list[Piece], t: float, derivative: int = 0) -> np.ndarray:
    """x, y, z, yaw (or their derivative) of a piecewise trajectory at time t from its start; holds
    the end point after the last piece, as the firmware does."""
    if not pieces:
        raise ValueError("empty trajectory")
    t0 = 0.0
    for k, p in enumerate(pieces):
        last = k == len(pieces) - 1
        if t < t0 + p.duration or last:
            tau = min(max(t - t0, 0.0), p.duration)
            c = np.asarray(p.coeffs, dtype=float)
            for _ in range(derivative):
                c = c[:, 1:] * np.arange(1, c.shape[1])[None, :]
            if derivative and t - t0 > p.duration:
                return np.zeros(4)
            return np.polynomial.polynomial.polyval(tau, c.T)
        t0 += p.duration
    raise AssertionError("unreachable")


@dataclass(frozen=True)
class DroneTrajectory:
    """What is uploaded to one drone: its pieces and where its show timeline starts them."""

    drone: int
    pieces: list[Piece]
    start_time: float  # show time at which start_trajectory is sent
    embedded_hold: bool

    @property
    def n_bytes(self) -> int:
        return len(self.pieces) * PIECE_BYTES

    def packed(self) -> bytes:
        return pack_pieces(self.pieces)


def drone_trajectory(plan: TimedPlan, drone: int, embed_hold: bool = False) -> DroneTrajectory:
    """Drone `drone`'s trajectory as uploaded. With `embed_hold`, a constant piece at the start pose
    lasting the drone's start time is prepended, so every drone is started at show time 0."""
    pieces = list(plan.pieces[drone])
    start_time = float(plan.start_times[drone])
    if embed_hold:
        hold = [hold_piece(plan.starts[drone], start_time)] if start_time > 0 else []
        if not pieces:  # never moves: one piece keeps it at its goal for the show
            pieces = [hold_piece(plan.goals[drone], 0.0)]
        return DroneTrajectory(drone, hold + pieces, 0.0, True)
    return DroneTrajectory(drone, pieces, start_time, False)


def check_budget(traj: DroneTrajectory, memory_bytes: int = MEMORY_BYTES) -> None:
    """Refuse a trajectory that does not fit the trajectory memory, naming the drone and numbers."""
    if traj.n_bytes > memory_bytes:
        raise InputError(
            f"drone {traj.drone}: {len(traj.pieces)} pieces ({traj.n_bytes} bytes) do not fit the Crazyflie "
            f"trajectory memory ({memory_bytes} bytes = {memory_bytes // PIECE_BYTES} pieces of {PIECE_BYTES} bytes)"
            + ("; the embedded start hold takes one piece" if traj.embedded_hold else "")
            + "; use --refit to merge pieces with a bounded error"
        )
