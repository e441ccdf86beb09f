"""Planning with predicted deviations (paper Sec. VI): where a drone's safety buffer enters another
drone's wind buffer, the deviation predictor says how the wind will push it, and the drone's safety
and wind tiles are reserved along that deviated trajectory instead of its straight line; the
schedule is searched again, and this repeats until no new drone enters a wind buffer."""

from __future__ import annotations

import numpy as np

from windres.timed_plan import TimedPlan

SAMPLE_DT = 0.02  # resampling of predicted trajectories for the footprints (s)
RETURN_TIME = 0.5  # a deviated drone is back on its line this long before arrival (s)


def predicted_positions(plan: TimedPlan, predictor, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Predicted flown positions of every drone over the whole show, (times (T,), positions (T, n, 3)).

    The predictor reads the last observe_steps samples and the intended path; windows of its
    horizon are chained, each observing the previous window's prediction (the first observes the
    drones hovering at their starts, as the paper assumes drones are in motion on their schedule)."""
    dt = predictor.dt
    end = plan.makespan + dt
    times = np.arange(0.0, end + 1e-9, dt)
    intended = plan.positions(times)
    observed = np.repeat(plan.starts[None], predictor.observe_steps, axis=0)
    out = [intended[0]]
    k = 1
    while k < len(times):
        h = min(predictor.horizon_steps, len(times) - k)
        lo = k if h >= 2 else k - 1  # the predictor reads at least two intended samples
        pred = predictor.predict(observed, intended[lo : k + h], seed=seed)[-h:]
        out.extend(pred)
        observed = np.concatenate([observed, pred])[-predictor.observe_steps :]
        k += h
    return times, np.asarray(out[: len(times)])


def deviated_flight(
    plan: TimedPlan, i: int, times: np.ndarray, predicted: np.ndarray, sample_dt: float = SAMPLE_DT
) -> np.ndarray:
    """Drone i's flight (from its start time to arrival) with the predicted deviation from its
    nominal path added, resampled every sample_dt and brought back to the goal by arrival."""
    t_i, T_i = float(plan.start_times[i]), float(sum(p.duration for p in plan.pieces[i]))
    local = np.arange(0.0, T_i + 1e-9, sample_dt)
    if local[-1] < T_i:
        local = np.append(local, T_i)
    show = t_i + local
    nominal = plan.positions(show)[:, i, :]
    deviation = predicted[:, i, :] - plan.positions(times)[:, i, :]
    d = np.stack([np.interp(show, times, deviation[:, a]) for a in range(3)], axis=1)
    fade = np.clip((T_i - local) / RETURN_TIME, 0.0, 1.0)[:, None]
    return nominal + d * fade


def entering_drones(report) -> set[int]:
    return {v.drones[0] for v in report.wind_entries}
