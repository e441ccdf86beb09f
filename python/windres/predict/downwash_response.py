"""Downwash response model: the simulator's jet model along the intended paths, and a learned
linear response of the drone to it (fitted on real flights by ridge regression).

Each drone i at each sample t feels the air of the jets above it, from the calibrated round-jet
model of docs/simulator.md section 2 evaluated at the drones' positions (observed before now,
intended after): A_i(t) = sum_j max(0, u_j - u_cut) and its square sum. The real drones' position
controllers (integral action, learned compensation in some flights) absorb a steady jet, so the
features are the change since now (t0). The vertical deviation is a linear filter of those
changes over the last `lags` samples (the response of the closed loop to a thrust deficit); the
horizontal deviation is a linear filter of the intended velocity and acceleration around t
(`track_lags` samples back, `track_leads` ahead: how the drone lags or leads its set-point),
with the same weights for x and y (rotation invariance). Optional horizontal regressors (off by
default; the shipped model's configuration names those it uses): the push of the jets above away
from their centres (`push_shifts`), the horizontal velocity of the jets' sources (`source_shifts`),
and the drone's own deviation and velocity deviation at t0, fading with time constants
`offset_taus` (plus a constant).

    p_i(t) = ref_i(t) + (w_xy . F_xy_i(t), w_z . F_z_i(t) + b_z)

The module has the contract of SocialAttentionLSTM (forward(observed, intended, mask)), is
written for torch.jit.script, and its whole forward exports as one program (no recurrent loop).
`features` gives the regressors that `fit` (numpy ridge) solves for; `set_weights` loads them.
"""

import math

import numpy as np

from windres.errors import InputError, require
from windres.predict.model import constant_velocity

torch = require("torch", "predict")
nn = torch.nn
Tensor = torch.Tensor

KIND = "downwash-response"


def jet_constants(profile: str = "crazyflie21") -> dict:
    """The calibrated jet model's constants (the simulator's DownwashModel of `profile`)."""
    from windres import _core
    from windres.sim.runner import default_config, sim_drone

    cfg = default_config()
    model = _core.DownwashModel(sim_drone(profile), cfg.downwash)
    return {
        "exit_velocity": float(model.exit_velocity),
        "core_radius": float(model.core_radius),
        "spreading_rate": float(cfg.downwash.spreading_rate),
        "cutoff_speed": float(cfg.downwash.cutoff_speed),
    }


def _gradient(x: Tensor, dt: float) -> Tensor:
    """d/dt along dim 1 (central differences inside, one-sided at both ends; numpy.gradient)."""
    first = (x[:, 1:2] - x[:, 0:1]) / dt
    inner = (x[:, 2:] - x[:, :-2]) / (2.0 * dt)
    last = (x[:, -1:] - x[:, -2:-1]) / dt
    return torch.cat([first, inner, last], dim=1)


class DownwashResponseModel(nn.Module):
    # typed here for TorchScript, which cannot infer the type of an empty list (and reads these
    # annotations as objects: this module has no `from __future__ import annotations`)
    push_shifts: list[int]
    source_shifts: list[int]
    offset_taus: list[float]

    def __init__(
        self,
        dt: float = 0.1,
        observe_steps: int = 6,
        horizon_steps: int = 45,
        lags: int = 20,
        track_lags: int = 15,
        track_leads: int = 5,
        exit_velocity: float = 8.59,
        core_radius: float = 0.039,
        spreading_rate: float = 0.30,
        cutoff_speed: float = 0.4,
        uses_intended: bool = True,
        cv_window: int = 1,
        push_shifts: list[int] | None = None,
        source_shifts: list[int] | None = None,
        offset_taus: list[float] | None = None,
        kind: str = KIND,
    ):
        super().__init__()
        if kind != KIND:
            raise InputError(f"not a {KIND} model configuration (kind {kind!r})")
        if observe_steps < 2 or lags < 1 or track_lags < 1 or track_leads < 0:
            raise InputError("observe_steps >= 2, lags >= 1, track_lags >= 1 and track_leads >= 0 are needed")
        self.dt = float(dt)
        self.observe_steps = int(observe_steps)
        self.horizon_steps = int(horizon_steps)
        self.lags = int(lags)
        self.track_lags = int(track_lags)
        self.track_leads = int(track_leads)
        self.exit_velocity = float(exit_velocity)
        self.core_radius = float(core_radius)
        self.spreading_rate = float(spreading_rate)
        self.cutoff_speed = float(cutoff_speed)
        self.uses_intended = bool(uses_intended)
        self.cv_window = int(cv_window)
        # samples relative to t (negative: back) of the push and source-velocity regressors
        self.push_shifts = [int(k) for k in (push_shifts or [])]
        self.source_shifts = [int(k) for k in (source_shifts or [])]
        self.offset_taus = [float(x) for x in (offset_taus or [])]
        if any(x <= 0 for x in self.offset_taus):
            raise InputError(f"offset_taus must be > 0 s, got {self.offset_taus}")
        self.register_buffer("z_weights", torch.zeros(self.num_z_features() + 1))
        self.register_buffer("xy_weights", torch.zeros(self.num_xy_features() + 1))

    def num_z_features(self) -> int:
        return 2 * self.lags

    def num_xy_features(self) -> int:
        offsets = 2 * (len(self.offset_taus) + 1) if len(self.offset_taus) > 0 else 0
        return 2 * (self.track_lags + self.track_leads) + len(self.push_shifts) + len(self.source_shifts) + offsets

    def centreline(self, depth: Tensor) -> Tensor:
        """u_c(s) of the jet (m/s), s >= 0 below the source (docs/simulator.md section 2)."""
        r0 = self.core_radius
        axial = 0.5 * self.exit_velocity * (1.0 + depth / torch.sqrt(depth * depth + r0 * r0))
        return axial * r0 / torch.sqrt(r0 * r0 + (self.spreading_rate * depth) ** 2)

    def air(self, path: Tensor, vel: Tensor, mask: Tensor) -> Tensor:
        """(B, T, i, j): speed above the cutoff of j's jet at drone i (0 unless i is below j)."""
        return self.jets(path, vel, mask)[0]

    def jets(self, path: Tensor, vel: Tensor, mask: Tensor) -> tuple[Tensor, Tensor]:
        """(air (B, T, i, j) as in `air`, offset (B, T, i, j, 2): drone i's horizontal offset from the
        centre of j's jet at its depth, in jet half-widths)."""
        d = path.unsqueeze(2) - path.unsqueeze(3)  # [b, t, i, j] = p_j - p_i
        depth = torch.clamp(d[..., 2], min=0.0)
        lag = depth / torch.clamp(self.centreline(0.5 * depth), min=1e-3)  # the air's travel time
        ox = d[..., 0] - vel[..., 0].unsqueeze(2) * lag  # the wake trails behind j
        oy = d[..., 1] - vel[..., 1].unsqueeze(2) * lag
        half = torch.sqrt(self.core_radius**2 + (self.spreading_rate * depth) ** 2)
        # exponent clamped: no denormal floats (slow CPU arithmetic), the jet is below the cutoff there
        arg = torch.clamp(math.log(2.0) * (ox * ox + oy * oy) / (half * half), max=30.0)
        u = torch.clamp(self.centreline(depth) * torch.exp(-arg) - self.cutoff_speed, min=0.0)
        n = path.shape[2]
        pairs = mask.unsqueeze(1) & mask.unsqueeze(2) & ~torch.eye(n, dtype=torch.bool, device=path.device).unsqueeze(0)
        keep = (d[..., 2] > 0.0) & pairs.unsqueeze(1)
        offset = -torch.stack([ox / half, oy / half], dim=-1)
        return torch.where(keep, u, torch.zeros_like(u)), offset

    def _shifted(self, x: Tensor, shifts: list[int]) -> Tensor:
        """x (B, T, ...) at the future samples t + s for each shift s, clamped to the path; stacked last."""
        T = x.shape[1]
        t = torch.arange(self.observe_steps, T, device=x.device)
        cols = [x.index_select(1, torch.clamp(t + s, 0, T - 1)) for s in shifts]
        return torch.stack(cols, dim=-1)

    def features(self, observed: Tensor, ref: Tensor, mask: Tensor) -> tuple[Tensor, Tensor]:
        """(F_z (B, H, N, 2 lags), F_xy (B, H, N, 2, 2 (track_lags + track_leads)))."""
        path = torch.cat([observed, ref], dim=1)  # (B, To + H, N, 3)
        vel = _gradient(path, self.dt)
        acc = _gradient(vel, self.dt)
        u, offset = self.jets(path, vel, mask)
        now = self.observe_steps - 1
        a1 = u.sum(-1)
        a2 = (u * u).sum(-1)
        a1 = a1 - a1[:, now : now + 1]
        a2 = a2 - a2[:, now : now + 1]
        back = [-k for k in range(self.lags)]
        fz = torch.cat([self._shifted(a1, back), self._shifted(a2, back)], dim=-1)
        track = [-k for k in range(self.track_lags)] + [k for k in range(1, self.track_leads + 1)]
        groups = [self._shifted(vel[..., :2], track), self._shifted(acc[..., :2], track)]
        if len(self.push_shifts) > 0:  # the jets push the drone away from their centres
            groups.append(self._shifted((u.unsqueeze(-1) * offset).sum(3), self.push_shifts))
        if len(self.source_shifts) > 0:  # the jets' sources drag their air along
            groups.append(self._shifted((u.unsqueeze(-1) * vel[:, :, :, :2].unsqueeze(2)).sum(3), self.source_shifts))
        if len(self.offset_taus) > 0:
            groups.append(self._offsets(observed, ref))
        return fz, torch.cat(groups, dim=-1)

    def _offsets(self, observed: Tensor, ref: Tensor) -> Tensor:
        """(B, H, N, 2, 2 (taus + 1)): the horizontal deviation and velocity deviation at t0 (the
        reference extrapolated back one sample), times a constant and exp(-lead / tau) per tau."""
        ref_now = 2.0 * ref[:, 0] - ref[:, 1]
        dev = (observed[:, -1] - ref_now)[..., :2]
        vel_dev = ((observed[:, -1] - observed[:, -2]) - (ref[:, 0] - ref_now))[..., :2] / self.dt
        H = ref.shape[1]
        lead = torch.arange(1, H + 1, dtype=ref.dtype, device=ref.device) * self.dt
        fades = [torch.ones_like(lead)] + [torch.exp(-lead / tau) for tau in self.offset_taus]
        fade = torch.stack(fades, dim=-1).view(1, H, 1, 1, len(fades))
        return torch.cat([dev.unsqueeze(1).unsqueeze(-1) * fade, vel_dev.unsqueeze(1).unsqueeze(-1) * fade], dim=-1)

    def reference(self, observed: Tensor, intended: Tensor | None) -> Tensor:
        if self.uses_intended and intended is not None:
            return intended
        return constant_velocity(observed, self.horizon_steps, self.dt, self.cv_window)

    def forward(self, observed: Tensor, intended: Tensor | None = None, mask: Tensor | None = None) -> Tensor:
        ref = self.reference(observed, intended)
        if mask is None:
            mask = torch.ones(observed.shape[0], observed.shape[2], dtype=torch.bool, device=observed.device)
        fz, fxy = self.features(observed, ref, mask)
        return ref + self.respond(fz, fxy)

    def respond(self, fz: Tensor, fxy: Tensor) -> Tensor:
        """The predicted deviation (B, H, N, 3) from the regressors of `features`."""
        nz = self.z_weights.shape[0] - 1
        nxy = self.xy_weights.shape[0] - 1
        dz = torch.matmul(fz, self.z_weights[:nz]) + self.z_weights[nz]
        dxy = torch.matmul(fxy, self.xy_weights[:nxy]) + self.xy_weights[nxy]
        return torch.cat([dxy, dz.unsqueeze(-1)], dim=-1)

    def set_weights(self, z_weights: np.ndarray, xy_weights: np.ndarray) -> None:
        """Load fitted weights (each with its intercept last)."""
        for name, w in (("z_weights", z_weights), ("xy_weights", xy_weights)):
            buf = getattr(self, name)
            w = np.asarray(w, dtype=np.float32)
            if w.shape != tuple(buf.shape):
                raise InputError(f"{name} must have {buf.shape[0]} entries, got {w.shape}")
            buf.copy_(torch.from_numpy(w))

    def config(self) -> dict:
        return {
            "kind": KIND,
            "dt": self.dt,
            "observe_steps": self.observe_steps,
            "horizon_steps": self.horizon_steps,
            "lags": self.lags,
            "track_lags": self.track_lags,
            "track_leads": self.track_leads,
            "exit_velocity": self.exit_velocity,
            "core_radius": self.core_radius,
            "spreading_rate": self.spreading_rate,
            "cutoff_speed": self.cutoff_speed,
            "uses_intended": self.uses_intended,
            "cv_window": self.cv_window,
            "push_shifts": list(self.push_shifts),
            "source_shifts": list(self.source_shifts),
            "offset_taus": list(self.offset_taus),
        }


def _ridge(X: np.ndarray, y: np.ndarray, lam: float) -> np.ndarray:
    """Least squares with an intercept (last, not penalised) and an L2 penalty lam on the rest, each
    column scaled to unit RMS for the penalty (regressors in m/s and in half-widths weigh alike);
    the weights returned apply to the unscaled columns."""
    X = X.astype(np.float64)
    scale = np.sqrt(np.mean(X * X, axis=0))
    scale[scale < 1e-12] = 1.0
    X = np.concatenate([X / scale, np.ones((len(X), 1))], axis=1)
    pen = lam * np.eye(X.shape[1])
    pen[-1, -1] = 0.0
    w = np.linalg.solve(X.T @ X + pen, X.T @ y.astype(np.float64))
    w[:-1] /= scale
    return w


def window_features(model: DownwashResponseModel, windows) -> tuple[np.ndarray, np.ndarray]:
    """The model's regressors (F_z, F_xy) on Windows, as numpy arrays (one row per window: a subset
    of windows is a subset of rows, so cross-validation computes them once)."""
    with torch.no_grad():
        fz, fxy = model.features(
            torch.from_numpy(windows.observed), torch.from_numpy(windows.intended), torch.from_numpy(windows.mask)
        )
    return fz.numpy(), fxy.numpy()


def fit(model: DownwashResponseModel, windows, lam: float = 10.0, features=None) -> DownwashResponseModel:
    """Fit the model's weights on Windows (every valid drone, every future sample) by ridge
    regression of the flown deviation from the intended path; returns the model. `features`: the
    windows' `window_features`, where already computed."""
    if lam < 0:
        raise InputError(f"the ridge penalty must be >= 0, got {lam}")
    if not windows.mask.any():
        raise InputError("no drones to fit the downwash response on")
    fz, fxy = features if features is not None else window_features(model, windows)
    dev = windows.future - windows.intended  # (S, H, N, 3)
    sel = np.broadcast_to(windows.mask[:, None, :], dev.shape[:3])
    wz = _ridge(fz[sel], dev[..., 2][sel], lam)
    xy_rows = fxy[sel].transpose(1, 0, 2).reshape(-1, fxy.shape[-1])  # x rows, then y rows
    xy_target = dev[..., :2][sel].T.reshape(-1)
    model.set_weights(wz, _ridge(xy_rows, xy_target, lam))
    return model
