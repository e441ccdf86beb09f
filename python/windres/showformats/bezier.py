"""Polynomial pieces <-> Bezier segments.

A plan piece is a polynomial in the piece's local time tau in [0, T] (ascending powers). With
s = tau / T it is a polynomial in s in [0, 1] whose power coefficients are b_k = a_k T^k; a
polynomial of degree n <= 3 in s is exactly a Bezier curve of degree n, whose control points follow
from the power coefficients (the change of basis from powers of s to Bernstein polynomials). Higher
degrees are split into cubic Hermite segments (position and velocity matched at both ends), halving
until the sampled error is under the tolerance."""

from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np

from windres.timed_plan import DEGREE, Piece

NEGLIGIBLE = 1e-10  # m: a power term that moves the drone less than this is dropped from the degree
SPLIT_TOLERANCE = 1e-4  # m: largest sampled error of a cubic split (0.1 mm, well under 1 mm)
SAMPLES_PER_SEGMENT = 24  # error samples per cubic segment (interior points, ends are exact)
MAX_SPLIT_LEVEL = 12  # at most 2^12 cubic segments per piece; polynomials converge long before


@dataclass(frozen=True)
class BezierSegment:
    """A timed Bezier curve: control points (degree + 1, 3), from the first to the last, over `duration` s."""

    duration: float
    points: np.ndarray

    @property
    def degree(self) -> int:
        return len(self.points) - 1


def scaled_power_coefficients(piece: Piece) -> np.ndarray:
    """Power coefficients in s = tau / duration: array (8, 3), row k multiplies s^k."""
    k = np.arange(DEGREE + 1)
    return (np.asarray(piece.coeffs[:3], dtype=float) * piece.duration ** k[None, :]).T


def effective_degree(power: np.ndarray) -> int:
    """Highest power of s whose term moves the drone by more than NEGLIGIBLE metres."""
    moving = np.nonzero(np.max(np.abs(power), axis=1) > NEGLIGIBLE)[0]
    moving = moving[moving > 0]
    return int(moving[-1]) if len(moving) else 0


def power_to_bezier(power: np.ndarray, degree: int) -> np.ndarray:
    """Control points (degree + 1, 3) of the degree-`degree` polynomial with power coefficients `power`."""
    return np.array([sum(comb(i, k) / comb(degree, k) * power[k] for k in range(i + 1)) for i in range(degree + 1)])


def bezier_to_power(points: np.ndarray) -> np.ndarray:
    """Power coefficients in s (degree + 1, 3) of the Bezier curve with control points `points`."""
    n = len(points) - 1
    return np.array(
        [comb(n, k) * sum((-1) ** (k - i) * comb(k, i) * points[i] for i in range(k + 1)) for k in range(n + 1)]
    )


def bezier_to_piece(segment: BezierSegment) -> Piece:
    """The plan piece that flies a Bezier segment (duration > 0): coefficients in tau = s * duration."""
    power = bezier_to_power(np.asarray(segment.points, dtype=float))
    coeffs = np.zeros((4, DEGREE + 1))
    k = np.arange(len(power))
    coeffs[:3, : len(power)] = (power / segment.duration ** k[:, None]).T
    return Piece(float(segment.duration), coeffs)


def evaluate_bezier(points: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Positions (len(s), 3) of a Bezier curve at curve parameters s in [0, 1] (de Casteljau)."""
    s = np.asarray(s, dtype=float)[:, None, None]
    layer = np.broadcast_to(np.asarray(points, dtype=float), (len(s),) + np.shape(points)).copy()
    while layer.shape[1] > 1:
        layer = (1 - s) * layer[:, :-1] + s * layer[:, 1:]
    return layer[:, 0]


def piece_to_bezier(piece: Piece, tolerance: float = SPLIT_TOLERANCE) -> list[BezierSegment]:
    """Bezier segments that fly `piece`: one exact segment when its degree is at most 3, otherwise
    cubic segments within `tolerance` (sampled). A 0 s piece gives no segment."""
    if piece.duration <= 0:
        return []
    power = scaled_power_coefficients(piece)
    degree = effective_degree(power)
    if degree <= 3:
        return [BezierSegment(piece.duration, power_to_bezier(power, max(degree, 1)))]
    for level in range(1, MAX_SPLIT_LEVEL + 1):
        segments = _hermite_split(piece, 2**level)
        if split_error(piece, segments) <= tolerance:
            return segments
    raise AssertionError("a polynomial piece did not converge under cubic splitting")  # pragma: no cover


def _position_velocity(piece: Piece, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = np.asarray(piece.coeffs[:3], dtype=float)
    pos = np.polynomial.polynomial.polyval(tau, c.T).T
    dc = c[:, 1:] * np.arange(1, DEGREE + 1)[None, :]
    vel = np.polynomial.polynomial.polyval(tau, dc.T).T
    return np.atleast_2d(pos), np.atleast_2d(vel)


def _hermite_split(piece: Piece, count: int) -> list[BezierSegment]:
    """`count` equal cubic segments matching the piece's position and velocity at their ends."""
    h = piece.duration / count
    knots = np.linspace(0.0, piece.duration, count + 1)
    pos, vel = _position_velocity(piece, knots)
    return [
        BezierSegment(h, np.array([pos[k], pos[k] + vel[k] * h / 3, pos[k + 1] - vel[k + 1] * h / 3, pos[k + 1]]))
        for k in range(count)
    ]


def split_error(piece: Piece, segments: list[BezierSegment]) -> float:
    s = (np.arange(SAMPLES_PER_SEGMENT) + 0.5) / SAMPLES_PER_SEGMENT
    worst, t0 = 0.0, 0.0
    for seg in segments:
        exact, _ = _position_velocity(piece, t0 + s * seg.duration)
        worst = max(worst, float(np.max(np.linalg.norm(evaluate_bezier(seg.points, s) - exact, axis=1))))
        t0 += seg.duration
    return worst
