"""Refit a trajectory with too many pieces into fewer degree-7 pieces with a bounded, reported error.

Each new piece spans an equal share of the flight. Position, velocity and acceleration at both ends
of each new piece equal those of the original trajectory (so the refit is C2 wherever the original
is), and the two remaining degrees of freedom per axis are a least-squares fit to dense samples."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from windres.crazyflie import poly4d
from windres.timed_plan import DEGREE, Piece

SAMPLES_PER_PIECE = 40


@dataclass(frozen=True)
class RefitResult:
    pieces: list[Piece]
    max_error: float  # m, largest position difference found on dense samples


def _original(pieces, t, derivative=0):
    return poly4d.evaluate(pieces, t, derivative)


def refit(pieces: list[Piece], n_pieces: int) -> RefitResult:
    total = sum(p.duration for p in pieces)
    if n_pieces < 1 or total <= 0:
        raise ValueError("refit needs at least one piece and a positive duration")
    h = total / n_pieces
    k = np.arange(DEGREE + 1)
    u = np.linspace(0.0, 1.0, SAMPLES_PER_PIECE)
    basis = u[:, None] ** k[None, :]  # fit in normalised time u = tau / h for conditioning
    # constraints on the normalised polynomial: value, 1st and 2nd derivative at u = 0 and u = 1
    cons = np.zeros((6, DEGREE + 1))
    cons[0, 0] = 1
    cons[1, 1] = 1
    cons[2, 2] = 2
    cons[3] = 1
    cons[4] = k
    cons[5] = k * (k - 1)
    kkt = np.zeros((DEGREE + 7, DEGREE + 7))
    kkt[: DEGREE + 1, : DEGREE + 1] = 2 * basis.T @ basis
    kkt[: DEGREE + 1, DEGREE + 1 :] = cons.T
    kkt[DEGREE + 1 :, : DEGREE + 1] = cons
    out = []
    for j in range(n_pieces):
        a, b = j * h, (j + 1) * h
        b_eval = min(b, total) - 1e-12 * total  # end derivatives from the piece that ends there
        ends = [_original(pieces, t, d) for t in (a, b_eval) for d in (0, 1, 2)]
        y = np.array([_original(pieces, a + ui * h) for ui in u])  # (samples, 4)
        coeffs = np.zeros((4, DEGREE + 1))
        for axis in range(4):
            rhs_c = np.array(
                [
                    ends[0][axis],
                    ends[1][axis] * h,
                    ends[2][axis] * h * h,
                    ends[3][axis],
                    ends[4][axis] * h,
                    ends[5][axis] * h * h,
                ]
            )
            rhs = np.concatenate([2 * basis.T @ y[:, axis], rhs_c])
            sol = np.linalg.lstsq(kkt, rhs, rcond=None)[0][: DEGREE + 1]
            coeffs[axis] = sol / h**k  # back to local time tau in seconds
        out.append(Piece(h, coeffs))
    dense = np.linspace(0.0, total, 20 * SAMPLES_PER_PIECE * n_pieces)
    err = max(float(np.linalg.norm(_original(pieces, t)[:3] - poly4d.evaluate(out, t)[:3])) for t in dense)
    return RefitResult(out, err)
