"""Calibration of the tracking response on the real Neural-Swarm flights, next to the downwash
(docs/simulator.md section 3), with folds by flight: fitted on some flights, errors reported on the
others.

The logs hold no set-points. The reference is the one `windres.predict.real_flights` reconstructs:
each swap is a Crazyflie `goTo`, the 7th-order rest-to-rest polynomial from the hover before to the
hover after, its start time and duration fitted to the drone's horizontal progress; the drone
hovers in between. So the reference is itself fitted to the same logs (a pure delay is absorbed
in the fitted start time); what is left to a tracking model is the shape of the response.

Two tracking models are fitted to the drones that are in no other drone's wind (nothing above):

- the simulator's own: `SimConfig.gains` (natural frequency and damping, horizontal and vertical)
  of its PD tracking law with full feed-forward of the reference's velocity and acceleration; the
  drone is simulated along its reference with the others replayed from their logs (wind on);
- a second-order response with partial feed-forward, a = f_a a_ref + w^2 (p_ref - p) +
  2 zeta w (f_v v_ref - v), which the simulator's law is with f_v = f_a = 1: it says how much
  of the set-point's motion a real Crazyflie anticipates.

The downwash error is that of the drones in another's wind, simulated the same way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from windres.errors import InputError

SKIP = 0.5  # s: errors after the first 0.5 s (the predictor's observation), as the predictor's ADE


@dataclass
class Drones:
    """Drones (window s, slot i) of a real-flight dataset, with their logs and references."""

    windows: np.ndarray  # (M,) window index
    slots: np.ndarray  # (M,) drone slot

    def __len__(self) -> int:
        return len(self.windows)

    def take(self, keep: np.ndarray) -> Drones:
        return Drones(self.windows[keep], self.slots[keep])


def drones_of(ds, in_wind: bool) -> Drones:
    """The valid drones that are (in_wind=True) or are not in another drone's wind field."""
    s, i = np.nonzero(ds.valid & (ds.in_wind == in_wind))
    return Drones(s, i)


def mean_error(flown: np.ndarray, logged: np.ndarray, dt: float) -> np.ndarray:
    """Per drone mean Euclidean error (m) after SKIP seconds: flown, logged (T, M, 3)."""
    k = int(round(SKIP / dt))
    return np.linalg.norm(flown[k:] - logged[k:], axis=-1).mean(axis=0)


def logged(ds, drones: Drones) -> np.ndarray:
    return np.moveaxis(ds.positions[drones.windows, :, drones.slots], 0, 1).astype(float)  # (T, M, 3)


def reference(ds, drones: Drones) -> np.ndarray:
    return np.moveaxis(ds.references[drones.windows, :, drones.slots], 0, 1).astype(float)


def simulate(ds, drones: Drones, gains=None, wind: bool = True, profile: str = "crazyflie21") -> np.ndarray:
    """(T, M, 3): each drone simulated along its reference (start at its first sample, at rest) with
    the simulator's tracking law and `gains` (default: the simulator's), the window's other drones
    replayed from their logs as scripted drones (their jets blow on it when wind is on)."""
    from windres import _core
    from windres.sim.runner import default_config, sim_drone

    drone = sim_drone(profile)
    T = ds.num_samples
    out = np.empty((T, len(drones), 3))
    for m, (s, i) in enumerate(zip(drones.windows, drones.slots)):
        n = int(ds.valid[s].sum())
        refs = ds.positions[s, :, :n].astype(float)
        refs[:, i] = ds.references[s, :, i]
        cfg = default_config(dt=ds.dt, wind=wind)
        if gains is not None:
            cfg.gains = gains
        cfg.max_time = (T - 1) * ds.dt
        cfg.stop_when_done = False
        cfg.record_interval = ds.dt
        scripted = [0 if j == i else 1 for j in range(n)]
        res = _core.sim_run_references(drone, np.ascontiguousarray(refs), ds.dt, scripted, cfg)
        out[:, m] = np.asarray(res.positions)[:T, i]
    return out


def simulator_gains(omega_h: float, zeta_h: float, omega_v: float = 4.0, zeta_v: float = 1.0):
    from windres import _core

    return _core.TrackingGains.from_frequency(omega_h, zeta_h, omega_v, zeta_v)


def fit_simulator_gains(
    ds, drones: Drones, omegas=(2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0), zetas=(0.3, 0.5, 0.7, 1.0, 1.4)
):
    """(omega_h, zeta_h, mean error): the simulator's horizontal gains that fit the drones best (grid)."""
    if not len(drones):
        raise InputError("no drones to fit the tracking on")
    log = logged(ds, drones)
    best = None
    for w in omegas:
        for z in zetas:
            e = float(mean_error(simulate(ds, drones, simulator_gains(w, z)), log, ds.dt).mean())
            if best is None or e < best[2]:
                best = (float(w), float(z), e)
    return best


def second_order(
    ref: np.ndarray, start: np.ndarray, dt: float, omega: float, zeta: float, ff_velocity: float, ff_acceleration: float
) -> np.ndarray:
    """(T, M, 3) response of a = f_a a_ref + w^2 (p_ref - p) + 2 zeta w (f_v v_ref - v) to the
    references ref (T, M, 3), starting at `start` (M, 3) at rest; semi-implicit Euler, step dt."""
    v_ref = np.gradient(ref, dt, axis=0)
    a_ref = np.gradient(v_ref, dt, axis=0)
    kp, kd = omega * omega, 2.0 * zeta * omega
    drive = (ff_acceleration * a_ref + kp * ref + kd * ff_velocity * v_ref) * dt  # the reference's part of a dt
    p, v = start.astype(float).copy(), np.zeros_like(start, dtype=float)
    out = np.empty_like(ref, dtype=float)
    out[0] = p
    damp, stiff = 1.0 - kd * dt, kp * dt
    for k in range(1, len(ref)):
        v = damp * v - stiff * p + drive[k - 1]
        p = p + v * dt
        out[k] = p
    return out


SECOND_ORDER_START = (4.0, 1.0, 1.0, 1.0)  # the simulator's law: w = 4 rad/s, zeta = 1, full feed-forward


def fit_second_order(ds, drones: Drones) -> tuple[tuple[float, ...], float]:
    """((omega, zeta, f_v, f_a), mean error) of the second-order response fitted to the drones."""
    from scipy.optimize import minimize

    if not len(drones):
        raise InputError("no drones to fit the tracking on")
    ref, log = reference(ds, drones), logged(ds, drones)

    def cost(x):
        w, z, fv, fa = x
        if w <= 0.5 or z <= 0.05:
            return 1.0
        return float(mean_error(second_order(ref, log[0], ds.dt, w, z, fv, fa), log, ds.dt).mean())

    res = minimize(
        cost, np.array(SECOND_ORDER_START), method="Nelder-Mead", options={"xatol": 1e-3, "fatol": 1e-7, "maxiter": 400}
    )
    return tuple(float(x) for x in res.x), float(res.fun)


def evaluate_tracking(ds, drones: Drones, fitted_gains: tuple, fitted_second_order: tuple) -> dict:
    """Mean error (m) and drones of the reference itself, the simulator with its own and the fitted
    gains, and the fitted second-order response, on `drones`."""
    log = logged(ds, drones)
    ref = reference(ds, drones)
    flown = {
        "reference (no tracking model)": ref,
        "simulator, its gains": simulate(ds, drones),
        "simulator, fitted gains": simulate(ds, drones, simulator_gains(*fitted_gains[:2])),
        "second order, fitted": second_order(ref, log[0], ds.dt, *fitted_second_order),
    }
    return errors(flown, log, ds.dt)


def errors(flown: dict, log: np.ndarray, dt: float) -> dict:
    """{model: {"error": mean error (m), "drones": count}} of each flown (T, M, 3) against the logs."""
    return {name: {"error": float(mean_error(f, log, dt).mean()), "drones": log.shape[1]} for name, f in flown.items()}


def cross_validate(ds, k: int = 4, seed: int = 0, log=print) -> list[dict]:
    """Per fold of flights: both tracking models fitted on the other folds' drones with nothing
    above them, and the errors on the fold's drones: tracking (nothing above) and downwash (in
    another's wind, simulated with the simulator's and the fitted gains)."""
    from windres.predict.flight_cv import flight_folds, flight_of_windows

    flights = flight_of_windows(ds)
    folds = flight_folds(flights, k, seed)
    calm, windy = drones_of(ds, False), drones_of(ds, True)
    folders = np.array([name.split("/")[0] for name in flights])  # compensated or not: two controllers
    out = []
    for f, test_flights in enumerate(folds):
        in_test = np.isin(flights, test_flights)
        train = calm.take(~in_test[calm.windows])
        gains = fit_simulator_gains(ds, train)
        second, _ = fit_second_order(ds, train)
        windy_of = {
            folder: windy.take(in_test[windy.windows] & (folders[windy.windows] == folder))
            for folder in sorted(set(folders.tolist()))
        }
        entry = {
            "fold": f + 1,
            "test_flights": test_flights,
            "simulator_gains": {"omega_h": gains[0], "zeta_h": gains[1]},
            "second_order": dict(zip(("omega", "zeta", "ff_velocity", "ff_acceleration"), second)),
            "tracking": evaluate_tracking(ds, calm.take(in_test[calm.windows]), gains, second),
            "downwash": {folder: downwash_errors(ds, d, gains) for folder, d in windy_of.items()},
        }
        out.append(entry)
        if log:
            t = entry["tracking"]
            log(
                f"fold {f + 1}/{k}: gains w {gains[0]:.1f} zeta {gains[1]:.1f}; second order "
                + ", ".join(f"{x:.2f}" for x in second)
                + "; held-out tracking error (mm): "
                + ", ".join(f"{name} {1000 * v['error']:.1f}" for name, v in t.items())
            )
    return out


def downwash_errors(ds, drones: Drones, gains: tuple) -> dict:
    """Mean error (m) of the drones in the wind: their reference, and the simulator (downwash on)."""
    if not len(drones):
        return {}
    log = logged(ds, drones)
    flown = {
        "reference (no downwash)": reference(ds, drones),
        "simulator, its gains": simulate(ds, drones),
        "simulator, fitted gains": simulate(ds, drones, simulator_gains(*gains[:2])),
    }
    return errors(flown, log, ds.dt)


def pooled_errors(folds: list[dict], part: str, folder: str | None = None) -> dict:
    """Drone-weighted mean over the folds of each model's error in `part` ("tracking", or
    "downwash" with the folder of flights)."""
    parts = [f[part] if folder is None else f[part].get(folder, {}) for f in folds]
    names = {name for p in parts for name in p}
    out = {}
    for name in sorted(names):
        rows = [p[name] for p in parts if name in p]
        n = sum(r["drones"] for r in rows)
        out[name] = {"error": sum(r["error"] * r["drones"] for r in rows) / n if n else float("nan"), "drones": n}
    return out
