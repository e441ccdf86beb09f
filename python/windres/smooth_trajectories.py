"""Smooth trajectories for every drone at once by sequential convex programming (docs/planner.md,
"Smooth trajectories"): where start times alone cannot separate the drones, all of them fly
piecewise-quadratic trajectories over one common horizon. Each drone in turn solves a small convex
quadratic programme (Clarabel, an interior-point solver) against the others' latest trajectories,
every pair kept apart by a separating plane taken from the previous iterate (incremental
sequential convex programming), until a sweep over all drones leaves every pair clear; the
pairs' gaps and planes come from the core (windres/motion/smooth_pairs.hpp). The profile's speed
and acceleration limits hold by construction; the result is checked with exact geometry before it
is used."""

from __future__ import annotations

from dataclasses import dataclass

import clarabel
import numpy as np
import scipy.sparse as sp

from windres import _core

# The Crazyflie holds 31 polynomial pieces per trajectory (docs/plan-format.md).
MAX_PIECES = 30
PIECE_SECONDS = 0.2  # the pieces' length where the horizon allows (s)
# Pair constraints are imposed at samples this far apart; `margin` covers the buffers' relative
# motion between two samples (two drones at 1 m/s close 0.05 m in half a sample).
SAMPLE_DT = 0.05
# Limits used at this share, so that the solver's tolerance stays inside the validator's 1 %.
LIMIT_SHARE = 0.98
PAIR_MARGIN = 0.04  # m beyond the separation every pair keeps at the samples (the default)
NEAR = 0.15  # m beyond the separation: pair samples closer than this get a constraint
TRUST = 1e-2  # weight of the step from the previous iterate (keeps the linearisation meaningful)
SLACK_COST = 1e4
ROOM_MARGIN = 0.01
SWEEPS = 30
ACCEPT = 0.5  # share of the margin every pair must clear at every sample (the exact check then decides)
# An iterate no more than this short of clear (m) at its worst sample is offered to the exact check
# too: the cylinders bound the exact buffers, which are often still apart where a cylinder is a
# little short (30 dense 100-drone scenes: 1.166x -> 1.137x the bottleneck bound,
# bench/results/complete_planner_dense30_offer_short.txt).
OFFER_SHORT = 0.02
STALL_SWEEPS = 4  # a horizon is given up when its worst shortfall has not shrunk 10 % in this many sweeps
POSE_HOLD = 0.5
# After POSE_HOLD the caps grow at this pace (m/s; the half height at half of it). A drone's
# stopping segment runs ahead of it, so it cannot close in on a cap that grows faster than it
# slows down (the five dense 100-drone scenes of bench_complete_planner.py: 1.33x mean at 0.1,
# 1.48x at 0.5).
CAP_GROWTH = 0.1
# Within POSE_HOLD of poses the cylinders do not clear, a pair's cap sits this far (m) inside
# what the poses give (where they clear the cylinder at rest: at most this far beyond its need),
# and half of what that leaves is the pair's margin there: the drones move slowly, the poses
# leave no more.
POSE_MARGIN = 0.01
# A pair whose poses stack one drone above the other with less vertical room than the upper
# one's wind needs beyond rest at this speed (m/s) is ordered: the upper drone arrives first (or
# leaves last) and hovers while the lower one moves beneath it.
HOLD_SPEED = 0.5
# Pairs whose lower bound on the gap is this far (m) beyond NEAR plus the margin are left out.
PRUNE_SLACK = 0.01


@dataclass
class Separation:
    """What keeps two drones apart: one drone's centre stays out of a vertical cylinder of this
    radius and half height (m) around the other's (each along its stopping segment), both growing
    linearly with the faster drone's speed (the wind buffer grows so)."""

    radius: float
    half_height: float
    radius_per_speed: float = 0.0
    half_height_per_speed: float = 0.0

    def at(self, speed):
        return self.radius + self.radius_per_speed * speed, self.half_height + self.half_height_per_speed * speed


def _top_speed(limits) -> float:
    """The fastest a drone flies: its horizontal and vertical top speeds at once (m/s)."""
    return float(np.hypot(limits.v_horizontal, limits.v_vertical))


def separations(profile) -> tuple[Separation, Separation]:
    """(partial, full): safety vs safety; safety vs the wind buffer (at rest and at the top speed)."""
    top = _top_speed(profile.limits)
    safety = profile.safety_shape
    partial = Separation(2 * safety.max_radius, safety.z_max - safety.z_min)

    def full_at(speed):
        wind = profile.wind_shape(speed)
        return safety.max_radius + wind.max_radius, max(-wind.z_min, wind.z_max) + safety.z_max

    (r0, h0), (r1, h1) = full_at(0.0), full_at(top)
    return partial, Separation(r0, h0, (r1 - r0) / top, (h1 - h0) / top)


@dataclass
class SmoothPlan:
    horizon: float
    accelerations: np.ndarray  # (n, K, 3), constant over each piece
    positions: np.ndarray  # (n, K+1, 3) at the knots
    velocities: np.ndarray  # (n, K+1, 3)
    sweeps: int
    # The verdict of the `accept` check given to SmoothTrajectories.solve; None where none was asked.
    accepted: bool | None = None

    @property
    def pieces(self) -> int:
        return self.accelerations.shape[1]

    def piece_coefficients(self, i: int) -> list[tuple[float, np.ndarray]]:
        """Drone i's pieces as (duration, coefficients (4, 8) in ascending powers, yaw 0)."""
        h = self.horizon / self.pieces
        out = []
        for k in range(self.pieces):
            c = np.zeros((4, 8))
            c[:3, 0] = self.positions[i, k]
            c[:3, 1] = self.velocities[i, k]
            c[:3, 2] = 0.5 * self.accelerations[i, k]
            out.append((h, c))
        return out


class _Kinematics:
    """The samples of one horizon (each in a piece k at local time tau) and the maps from one
    drone's piece accelerations to its sampled positions (from rest at its start) and velocities:
    position = start + pos @ a, velocity = vel @ a (per axis)."""

    def __init__(self, horizon: float, pieces: int):
        self.K, self.h = pieces, horizon / pieces
        h = self.h
        per_piece = max(1, int(np.ceil(h / SAMPLE_DT - 1e-9)))
        self.ks = np.append(np.repeat(np.arange(pieces), per_piece), pieces - 1)
        self.taus = np.append(np.tile(np.arange(per_piece) * h / per_piece, pieces), h)
        self.times = self.ks * h + self.taus
        m = np.arange(pieces)[None, :]
        k, tau = self.ks[:, None], self.taus[:, None]
        self.pos = np.where(m < k, h * h * (k - m - 0.5) + h * tau, np.where(m == k, 0.5 * tau * tau, 0.0))
        self.vel = np.where(m < k, h, np.where(m == k, tau, 0.0))
        knots = np.arange(pieces + 1)[:, None]
        self.knot_vel = np.where(m < knots, h, 0.0)
        self.knot_pos = np.where(m < knots, h * h * (knots - m - 0.5), 0.0)

    def states(self, start, a):
        """Samples' positions and velocities (S, 3) for accelerations a (K, 3)."""
        return start + self.pos @ a, self.vel @ a


class _HorizonRows:
    """The rows every drone's programme of one horizon shares, as COO triplets (rows, columns,
    values) with their right-hand sides: the exact double-integrator equations, and per knot
    velocity then per piece acceleration its vertical limit as two bounds (`rows @ x >= value`)
    and its horizontal one as a second-order cone ||(x, y)|| <= top (rows: top - 0, -x, -y)."""

    def __init__(self, kin: _Kinematics, limits):
        K, h = kin.K, kin.h
        k, ax = np.divmod(np.arange(3 * K), 3)
        p, v, a = 3 * k + ax, 3 * (K + 1) + 3 * k + ax, 6 * (K + 1) + 3 * k + ax
        # Per piece and axis: p_k+1 - p_k - h v_k - h^2/2 a_k = 0, then v_k+1 - v_k - h a_k = 0.
        self.n_dynamics = 6 * K
        self.dynamics = (
            np.concatenate([np.repeat(2 * np.arange(3 * K), 4), np.repeat(2 * np.arange(3 * K) + 1, 3)]),
            np.concatenate([np.stack([p + 3, p, v, a], axis=1).ravel(), np.stack([v + 3, v, a], axis=1).ravel()]),
            np.concatenate([np.tile([1.0, -1.0, -h, -0.5 * h * h], 3 * K), np.tile([1.0, -1.0, -h], 3 * K)]),
        )
        x_column = np.concatenate([3 * (K + 1) + 3 * np.arange(K + 1), 6 * (K + 1) + 3 * np.arange(K)])
        self.n_cones = c = len(x_column)
        top_h = np.concatenate([np.full(K + 1, limits.v_horizontal), np.full(K, limits.a_horizontal)]) * LIMIT_SHARE
        top_v = np.concatenate([np.full(K + 1, limits.v_vertical), np.full(K, limits.a_vertical)]) * LIMIT_SHARE
        self.vertical = (np.arange(2 * c), np.repeat(x_column + 2, 2), np.tile([1.0, -1.0], c)), np.repeat(-top_v, 2)
        self.cones = (
            (np.concatenate([3 * np.arange(c) + 1, 3 * np.arange(c) + 2]), np.concatenate([x_column, x_column + 1]),
             np.ones(2 * c)),
            np.stack([top_h, np.zeros(c), np.zeros(c)], axis=1).ravel(),
        )  # fmt: skip


class _DroneProgramme:
    """One drone's quadratic programme. Variables: knot positions p (K+1, 3), knot velocities
    v (K+1, 3), piece accelerations a (K, 3), then one slack per pair row; every constraint
    touches a few of them (sparse and banded, so each solve is quick)."""

    def __init__(self, kin: _Kinematics, shared: _HorizonRows, start, goal, room, holds=(0.0, 0.0)):
        self.kin = kin
        K, h = kin.K, kin.h
        self.P_at, self.V_at, self.A_at = 0, 3 * (K + 1), 6 * (K + 1)
        self.n_var = 9 * K + 6
        self.n_cones = shared.n_cones
        # At rest on its start until holds[0] and on its goal from holds[1] before the end.
        knots = np.arange(K + 1)
        on_start = knots * h <= holds[0] + 1e-9
        held = np.flatnonzero(on_start | ((K - knots) * h <= holds[1] + 1e-9))
        poses = np.where(on_start[held, None], start, goal)
        first_pose_row = shared.n_dynamics
        pose_rows = first_pose_row + np.arange(6 * len(held))
        at_knot = 3 * held[:, None] + np.arange(3)
        columns = np.stack([self.P_at + at_knot, self.V_at + at_knot], axis=2)
        eq = [shared.dynamics, (pose_rows, columns.ravel(), np.ones(len(pose_rows)))]
        eq_b = np.concatenate([np.zeros(first_pose_row), np.stack([poses, np.zeros_like(poses)], 2).ravel()])
        (v_rows, v_cols, v_vals), v_low = shared.vertical
        ge, ge_b = [(v_rows, v_cols, v_vals)], [v_low]
        if room is not None:
            # A pose on the room's wall keeps its own side of the margin.
            low = np.minimum(np.asarray(room[0]) + ROOM_MARGIN, np.minimum(start, goal))
            high = np.maximum(np.asarray(room[1]) - ROOM_MARGIN, np.maximum(start, goal))
            p_cols = self.P_at + np.arange(3 * (K + 1))
            ge.append((len(v_low) + np.arange(6 * (K + 1)), np.repeat(p_cols, 2), np.tile([1.0, -1.0], 3 * (K + 1))))
            ge_b.append(np.stack([np.tile(low, K + 1), -np.tile(high, K + 1)], 1).ravel())
        n_eq = len(eq_b)
        # The equality rows, then the bounds as G rows of `G x + s = h` (negated), then the cones.
        self._fixed = (
            tuple(np.concatenate(parts) for parts in zip(*eq, *[(r + n_eq, c, -v) for r, c, v in ge])),
            np.concatenate([eq_b, -np.concatenate(ge_b)]),
            n_eq,
            *shared.cones,
        )
        diag = np.zeros(self.n_var)
        diag[self.A_at :] = h
        self.energy = diag

    def pack(self, start, acc):
        """The variables of accelerations acc (K, 3) flown from rest at start."""
        kin = self.kin
        x = np.zeros(self.n_var)
        x[self.P_at : self.V_at] = (start + kin.knot_pos @ acc).ravel()
        x[self.V_at : self.A_at] = (kin.knot_vel @ acc).ravel()
        x[self.A_at :] = acc.ravel()
        return x

    def pair_rows(self, samples, weights, kappas, lows):
        """`weights . (position + kappa velocity) >= low` at each sample (piece k, tau), as COO
        triplets (rows, columns, values) over the variables and the right-hand sides."""
        samples = np.asarray(samples, dtype=int)
        m = len(samples)
        w, kap = np.asarray(weights, float).reshape(m, 3), np.asarray(kappas, float)
        k, tau = self.kin.ks[samples], self.kin.taus[samples]
        axes = np.arange(3)
        cols = np.concatenate(
            [self.P_at + 3 * k[:, None] + axes, self.V_at + 3 * k[:, None] + axes, self.A_at + 3 * k[:, None] + axes],
            axis=1,
        )
        vals = np.concatenate([w, w * (tau + kap)[:, None], w * (0.5 * tau * tau + kap * tau)[:, None]], axis=1)
        rows = np.repeat(np.arange(m), cols.shape[1])
        return (rows, cols.ravel(), vals.ravel()), np.asarray(lows, float)

    def solve(self, x_prev, pairs):
        """Least squared acceleration near x_prev, each pair row softened by its own slack at a
        high cost (an exact penalty: no slack is used when the rows can all hold; one slack per
        row, not per pair or drone, measured to converge in far fewer sweeps). Returns
        (accelerations (K, 3), the largest slack) or (None, inf)."""
        (p_rows, p_cols, p_vals), p_low = pairs
        m = g = len(p_low)
        slack_of_row = np.arange(m)
        n = self.n_var + g
        (t_rows, t_cols, t_vals), t_h, n_eq, (c_rows, c_cols, c_vals), c_h = self._fixed
        top = len(t_h)
        rows = np.concatenate([t_rows, top + p_rows, top + np.arange(m), top + m + np.arange(g), top + m + g + c_rows])
        cols = np.concatenate([t_cols, p_cols, self.n_var + slack_of_row, self.n_var + np.arange(g), c_cols])
        vals = np.concatenate([t_vals, -p_vals, -np.ones(m), -np.ones(g), c_vals])
        G = _csc(rows, cols, vals, (top + m + g + len(c_h), n))
        h = np.concatenate([t_h, -p_low, np.zeros(g), c_h])
        P = _csc(np.arange(self.n_var), np.arange(self.n_var), self.energy + TRUST, (n, n))
        q = np.concatenate([-TRUST * x_prev, np.full(g, SLACK_COST)])
        cones = [clarabel.ZeroConeT(n_eq), clarabel.NonnegativeConeT(top - n_eq + m + g)]
        cones += [clarabel.SecondOrderConeT(3)] * self.n_cones
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        # Its refinement of each linear solve buys nothing here: the same makespans in less time
        # (bench/results/plan_builds_solver_refinement.txt).
        settings.iterative_refinement_enable = False
        solution = clarabel.DefaultSolver(P, q, G, h, cones, settings).solve()
        if str(solution.status) not in ("Solved", "AlmostSolved"):
            return None, np.inf
        x = np.asarray(solution.x)
        if not np.all(np.isfinite(x)):
            return None, np.inf
        return x[self.A_at : self.n_var].reshape(-1, 3), float(np.max(x[self.n_var :])) if g else 0.0


def _csc(rows, cols, values, shape):
    """The CSC matrix of COO triplets without duplicates (explicit zeros kept, as scipy's
    conversion keeps them), built directly: scipy's general conversion also sums duplicates."""
    order = np.lexsort((rows, cols))
    indptr = np.zeros(shape[1] + 1, dtype=np.int64)
    np.cumsum(np.bincount(cols, minlength=shape[1]), out=indptr[1:])
    return sp.csc_matrix((values[order], rows[order].astype(np.int64), indptr), shape=shape)


def stacked_pairs(poses, full: Separation, margin: float, excluded) -> np.ndarray:
    """(n, n): pose i stacked above pose j with less vertical room than the upper drone's wind
    needs beyond rest at HOLD_SPEED (its drone must rest while the other one moves beneath it),
    where not `excluded` (n, n; e.g. relaxed pairs)."""
    room = full.half_height_per_speed * HOLD_SPEED
    rest_r, rest_h = full.at(0.0)
    d = poses[:, None, :] - poses[None, :, :]
    across, up = np.hypot(d[..., 0], d[..., 1]), d[..., 2]
    return (across < rest_r + margin) & (up > 0) & (up - margin < rest_h + room) & ~excluded


def _near_cap(distance, at_rest):
    """What a pair near its poses must keep along one direction: what the cylinder needs at rest
    where the poses give it (and POSE_MARGIN more where they can), else the poses' own distance
    less POSE_MARGIN."""
    return np.where(distance >= at_rest, np.maximum(at_rest, distance - POSE_MARGIN), distance - POSE_MARGIN)


class SmoothTrajectories:
    """One horizon's incremental sequential convex programme for n drones (starts, goals (n, 3)),
    a Separation per pair (full, or partial for the `relaxed` pairs; all partial if not full).
    Set `verbose` to print each sweep's progress."""

    def __init__(
        self, profile, starts, goals, horizon, full: bool, relaxed=(), room=None, seed=0, margin=PAIR_MARGIN, warm=None
    ):
        self.profile = profile
        self.starts, self.goals = np.asarray(starts, float), np.asarray(goals, float)
        self.n = len(self.starts)
        self.horizon = float(horizon)
        # `warm`: a plan over another horizon to start from, its pieces stretched to this one
        pieces = warm.pieces if warm is not None else int(min(MAX_PIECES, max(4, np.ceil(horizon / PIECE_SECONDS))))
        self.kin = _Kinematics(self.horizon, pieces)
        self.warm_accelerations = None if warm is None else warm.accelerations * (warm.horizon / self.horizon) ** 2
        self.partial, self.full = separations(profile)
        self.relaxed = np.full((self.n, self.n), not full)
        for i, j in relaxed:
            self.relaxed[i, j] = self.relaxed[j, i] = True
        self.margin = margin
        self.pairs = self._pair_geometry(*self._pose_caps())
        self.holds = self._stacked_holds()
        self.seed = seed
        shared = _HorizonRows(self.kin, profile.limits)
        self.programmes = [
            _DroneProgramme(self.kin, shared, self.starts[i], self.goals[i], room, self.holds[i]) for i in range(self.n)
        ]
        self.verbose = False

    # ---- iterate ----------------------------------------------------------------------------
    def initial(self) -> np.ndarray:
        """The warm start's accelerations, time-scaled to this horizon; or else those of straight
        lines at a smooth pace over the horizon (limits ignored: the first sweep enforces them),
        each bowed a seeded few centimetres sideways so that no two coincide (a head-on pair then
        has a side to pass on; a bow to the right of each flight, tried too, did not help the line
        swap converge)."""
        if self.warm_accelerations is not None:
            return self.warm_accelerations.copy()
        rng = np.random.default_rng(self.seed)
        K, h = self.kin.K, self.kin.h
        a = np.zeros((self.n, K, 3))
        for i in range(self.n):
            first, last = self._moving_pieces(i)
            span = (last - first) * h
            mid = (np.arange(last - first) + 0.5) / (last - first)
            accel_shape = (60 * mid - 180 * mid**2 + 120 * mid**3) / span**2  # minimum-jerk pace
            bump = -(np.pi**2) * np.sin(np.pi * mid) / span**2
            d = self.goals[i] - self.starts[i]
            side = 0.05 * rng.normal(size=3) * np.array([1.0, 1.0, 0.2])
            a[i, first:last] = accel_shape[:, None] * d + bump[:, None] * side
        return a

    def _moving_pieces(self, i) -> tuple[int, int]:
        """The pieces drone i may move in: between its hold on the start and its hold on the goal."""
        K, h = self.kin.K, self.kin.h
        first = int(np.floor(self.holds[i][0] / h + 1e-9))
        last = K - int(np.floor(self.holds[i][1] / h + 1e-9))
        return first, last

    def states(self, a):
        """Sampled positions and velocities, (S, n, 3) each."""
        pos = self.starts[None] + np.einsum("sk,ika->sia", self.kin.pos, a)
        vel = np.einsum("sk,ika->sia", self.kin.vel, a)
        return pos, vel

    def _stopping_scale(self, vel):
        """Stopping distance per unit of velocity (s): the stopping point is p + kappa v."""
        speed = np.linalg.norm(vel, axis=-1)
        kappa = np.zeros(speed.shape)
        moving = speed > 1e-6
        kappa[moving] = self.profile.stopping_distances(vel[moving]) / speed[moving]
        return kappa * 1.1

    def _pose_caps(self):
        """(n, n, S) each: the caps on the radius and half height each pair must keep, whether it
        must keep both, and its margins along each. Near the ends a pair keeps no more than its
        own start and goal poses give (for POSE_HOLD s, then growing at CAP_GROWTH), the margin
        taken off, as the poses cannot keep more. Within POSE_HOLD of such poses both caps hold at
        once: the poses are clear by the exact shapes, not by the cylinders, so the drones may not
        close in along either (a drone sliding under another at the same height would); there each
        cap keeps what the cylinder needs at rest where the pose gives it, with a margin of half
        what is left. Such pairs are judged by the exact check."""
        n, t = self.n, self.kin.times
        cap_r = np.full((n, n, len(t)), np.inf)
        cap_h = np.full((n, n, len(t)), np.inf)
        both = np.zeros((n, n, len(t)), bool)
        near_caps = [np.full(cap_r.shape, np.inf), np.full(cap_h.shape, np.inf)]
        margins = [np.full(cap_r.shape, self.margin), np.full(cap_h.shape, self.margin)]
        at_rest = [np.where(self.relaxed, *[sep.at(0.0)[axis] for sep in (self.partial, self.full)]) for axis in (0, 1)]
        # Poses closer than the cylinders at the top speed plus the margin: the drones slow down
        # into (and speed up out of) them, so they get no more than the poses give.
        top = _top_speed(self.profile.limits)
        rest_r = np.where(self.relaxed, *[sep.at(top)[0] + self.margin for sep in (self.partial, self.full)])
        rest_h = np.where(self.relaxed, *[sep.at(top)[1] + self.margin for sep in (self.partial, self.full)])
        for poses, since in ((self.starts, t), (self.goals, self.horizon - t)):
            d = poses[:, None, :] - poses[None, :, :]
            across, up = np.hypot(d[..., 0], d[..., 1]), np.abs(d[..., 2])
            inside = (across < rest_r) & (up < rest_h)
            np.fill_diagonal(inside, False)
            grow = np.maximum(since - POSE_HOLD, 0.0)
            by_radius = inside & (across / rest_r >= up / rest_h)
            by_half = inside & ~by_radius
            cap_r = np.where(
                by_radius[..., None], np.minimum(cap_r, (across - self.margin)[..., None] + CAP_GROWTH * grow), cap_r
            )
            cap_h = np.where(
                by_half[..., None], np.minimum(cap_h, (up - self.margin)[..., None] + 0.5 * CAP_GROWTH * grow), cap_h
            )
            near = inside[..., None] & (since <= POSE_HOLD)
            both |= near
            for axis, distance in ((0, across), (1, up)):
                cap = _near_cap(distance, at_rest[axis])
                near_caps[axis] = np.where(near, np.minimum(near_caps[axis], cap[..., None]), near_caps[axis])
                spare = 0.5 * (distance - cap)  # half of what the poses leave: a drone can still arrive
                margins[axis] = np.where(near, np.minimum(margins[axis], spare[..., None]), margins[axis])
        return np.where(both, near_caps[0], cap_r), np.where(both, near_caps[1], cap_h), both, margins

    def _stacked_holds(self) -> list[tuple[float, float]]:
        """Per drone (s at rest on its start, s at rest on its goal): the upper drone of a stacked
        pair (`stacked_pairs`) leaves last and arrives first, POSE_HOLD or what its own flight
        leaves of the horizon, whichever is shorter."""
        holds = np.zeros((self.n, 2))
        for end, poses in enumerate((self.starts, self.goals)):
            stacked = stacked_pairs(poses, self.full, self.margin, self.relaxed)
            holds[np.any(stacked, axis=1), end] = POSE_HOLD
        flights = _core.straight_line_durations(self.starts, self.goals, self.profile.limits) / LIMIT_SHARE
        spare = np.maximum(self.horizon - 1.02 * flights, 0.0)
        scale = np.minimum(1.0, spare / np.maximum(holds.sum(axis=1), 1e-9))
        return [tuple(row) for row in holds * scale[:, None]]

    def _pair_geometry(self, cap_r, cap_h, both, margins) -> _core.SmoothPairs:
        """The core's gaps and rows of every pair at this horizon's samples (core smooth_pairs.hpp),
        with the pose caps (`_pose_caps`). A pair is clear along one direction, the one it is
        clearer along; near poses that the cylinders do not clear (`both`), clear of the whole
        cylinder along one direction, or else within both caps. The wind buffer grows with its own
        drone's speed and blows down: both sizes grow with the upper drone's speed (a drone may move
        beneath one that hovers), the radius with the faster one's where the two are level enough
        for either to be in the other's wind. The caps bound only the part at rest: a pair whose
        poses are closer than the cylinders still needs the growth while its upper drone moves (so
        it arrives first, or leaves last, and hovers). Pairs that cannot come within NEAR are left
        out by a lower bound on their gap (the stopping segments' midpoints apart, less their half
        lengths and the largest cylinder at the pair's speed; about half the pairs on the dense
        100-drone scenes)."""
        cylinder = lambda sep: _core.GrowingCylinder(  # noqa: E731
            sep.radius, sep.half_height, sep.radius_per_speed, sep.half_height_per_speed
        )
        # Closer in height than this, either drone's safety buffer may be in the other's wind.
        profile = self.profile
        level_band = profile.wind_shape(_top_speed(profile.limits)).z_max + profile.safety_shape.z_max + self.margin
        return _core.SmoothPairs(
            cylinder(self.partial), cylinder(self.full), level_band, self.margin, NEAR, PRUNE_SLACK, ACCEPT,
            cap_r, cap_h, margins[0], margins[1], both, self.relaxed,
        )  # fmt: skip

    def solve(self, sweeps=SWEEPS, accept=None):
        """Sweep the drones (longest flights first) until every pair is clear at every sample;
        after the first sweep only the drones of pairs not yet clear by the margin are solved
        again. Ends when every pair clears the samples by ACCEPT of the margin; or when
        `accept(plan)` (e.g. the exact check) passes an iterate within OFFER_SHORT of clear at
        every sample and clearer than any before it (its verdict kept in `accepted`); or else, on
        no progress over STALL_SWEEPS sweeps or after `sweeps` sweeps, with the clearest iterate
        if it is within OFFER_SHORT of clear at all (the exact check then decides, where `accept`
        has not already refused it). None when this horizon allows none: a sweep that fails, or
        no iterate that near."""
        a = self.initial()
        order = np.argsort(-np.linalg.norm(self.goals - self.starts, axis=1), kind="stable")
        active = np.ones(self.n, bool)
        history, clearest = [], (OFFER_SHORT, None)
        for sweep in range(1, sweeps + 1):
            swept = self._sweep(a, order[active[order]])
            if swept is None:
                return None
            pos, vel, kappa = swept
            shortfall = self.pairs.shortfalls(pos, vel, kappa)
            worst = float(shortfall[:, 0].max())
            history.append(worst)
            if self.verbose:
                print(f"sweep {sweep}: {int(active.sum())} drones solved, worst shortfall {worst:.4f}", flush=True)
            if shortfall[:, 1].max() <= 0.0:  # clear at every sample, with some margin to spare
                return self._plan(a, sweep)
            if worst <= clearest[0]:
                plan = self._plan(a.copy(), sweep)
                if accept is not None:
                    plan.accepted = bool(accept(plan))
                    if plan.accepted:
                        return plan
                clearest = (worst, plan)
            if len(history) > STALL_SWEEPS and self._stalled(history):
                break
            active = shortfall[:, 0] > -self.margin
        return clearest[1]

    def _sweep(self, a, drones):
        """Solve each of `drones` in turn against the others' latest trajectories (updates a);
        the sampled positions, velocities and stopping scales after it, or None when a programme
        fails."""
        pos, vel = self.states(a)
        kappa = self._stopping_scale(vel)
        for i in drones:
            a_i = self._solve_drone(i, a[i], pos, vel, kappa)
            if a_i is None:
                return None
            a[i] = a_i
            pos[:, i], vel[:, i] = self.kin.states(self.starts[i], a_i)
            kappa[:, i] = self._stopping_scale(vel[:, i])
        return pos, vel, kappa

    def _solve_drone(self, i, a_i, pos, vel, kappa):
        """Drone i's programme against the others' latest trajectories (None if it fails)."""
        programme = self.programmes[i]
        terms = self.pairs.rows(i, pos, vel, kappa)
        return programme.solve(programme.pack(self.starts[i], a_i), programme.pair_rows(*terms))[0]

    def _stalled(self, history) -> bool:
        """The worst shortfall has not shrunk by a tenth of itself (at least of the margin) in
        STALL_SWEEPS sweeps: a pair just short of clear counts as much as a pair far from it."""
        before = history[-1 - STALL_SWEEPS]
        return before - history[-1] < 0.1 * max(abs(before), self.margin)

    def _plan(self, a, sweeps) -> SmoothPlan:
        kin = self.kin
        positions = self.starts[:, None, :] + np.einsum("nk,ika->ina", kin.knot_pos, a)
        velocities = np.einsum("nk,ika->ina", kin.knot_vel, a)
        positions[:, -1], velocities[:, -1] = self.goals, 0.0  # the solver's residual, ~1e-8 m
        return SmoothPlan(self.horizon, a, positions, velocities, sweeps)
