"""Social LSTM with attention (Vemula et al. 2018, "Social Attention"; the paper's [31]) for
drone trajectories deviating in each other's downwash (paper Sec. VI).

One LSTM per drone (weights shared by all drones) encodes its observed trajectory; a decoder LSTM
then steps through the future. At every step each drone attends over the other drones: the
attention key and value of drone j for drone i are computed from j's hidden state and the pair's
geometry (relative position, horizontal distance, both drones' reference velocities), and the
query from i's hidden state; a learned "nobody" slot lets a drone with no one near attend to
nothing. The decoder outputs the change of the drone's deviation from its reference path:

    p_i(t) = ref_i(t) + d_i(t),    d_i(t) = d_i(t - dt) + out(h_i(t))

The reference is the drone's intended future path when the model uses it (`uses_intended`), or
else the constant-velocity extrapolation of its observation (so the untrained network is exactly
the nominal-line or the constant-velocity baseline, and training learns the deviation).

The module is written for torch.jit.script: forward(observed, intended, mask) with
observed (B, T_obs, N, 3), intended (B, H, N, 3) or None, mask (B, N) bool or None. forward is
encode() then one step() per future sample, so that torch.export can export those two as small
programs, with the loop over the horizon outside them (windres.predict.export).
"""

from __future__ import annotations

import math

from windres.errors import require

torch = require("torch", "predict")
nn = torch.nn
Tensor = torch.Tensor


def constant_velocity(observed: Tensor, horizon: int, dt: float, window: int) -> Tensor:
    """Constant-velocity extrapolation (Schöller et al. 2020): velocity of the last `window`
    sample intervals of the observation, from its last position. observed (B, T, N, 3) ->
    (B, horizon, N, 3)."""
    T = observed.shape[1]
    w = min(window, T - 1)
    last = observed[:, T - 1]
    if w < 1:
        vel = torch.zeros_like(last)
    else:
        vel = (last - observed[:, T - 1 - w]) / (w * dt)
    lead_times = torch.arange(1, horizon + 1, dtype=observed.dtype, device=observed.device) * dt  # s
    return last.unsqueeze(1) + lead_times.view(1, horizon, 1, 1) * vel.unsqueeze(1)


class SocialAttentionLSTM(nn.Module):
    def __init__(
        self,
        hidden: int = 64,
        embed: int = 32,
        pair: int = 32,
        attn: int = 32,
        dt: float = 0.1,
        observe_steps: int = 6,
        horizon_steps: int = 45,
        uses_intended: bool = True,
        cv_window: int = 1,
        pos_scale: float = 0.5,
        dev_scale: float = 0.05,
        out_scale: float = 0.01,
        z_centre: float = 1.5,
        z_scale: float = 1.5,
        gate_radius: float = 0.4,
    ):
        super().__init__()
        self.hidden = hidden
        self.attn = attn
        self.dt = float(dt)
        self.observe_steps = int(observe_steps)
        self.horizon_steps = int(horizon_steps)
        self.uses_intended = bool(uses_intended)
        self.cv_window = int(cv_window)
        self.pos_scale = float(pos_scale)
        self.dev_scale = float(dev_scale)
        self.out_scale = float(out_scale)
        self.z_centre = float(z_centre)
        self.z_scale = float(z_scale)
        self.gate_radius = float(gate_radius)
        # encoder: observed velocity (3) + height (1)
        self.enc_in = nn.Sequential(nn.Linear(4, embed), nn.ReLU())
        self.encoder = nn.LSTM(embed, hidden, batch_first=True)
        # decoder input: reference velocity (3), deviation (3), height (1)
        self.dec_in = nn.Sequential(nn.Linear(7, embed), nn.ReLU())
        # decoder input: the embedding, the attention context and the sum of pair embeddings over
        # the other drones (social pooling: downwash of several drones adds up)
        self.decoder = nn.LSTMCell(embed + attn + pair, hidden)
        # pair geometry (PAIR_FEATURES): rel pos (3), horizontal distance (1), two radial bumps of
        # the horizontal distance, height below j and its inverse (downwash falls off with depth),
        # ref velocity of j (3) and of i (3)
        self.pair = nn.Sequential(nn.Linear(14, pair), nn.ReLU(), nn.Linear(pair, pair), nn.ReLU())
        self.query = nn.Linear(hidden, attn)
        # key/value of (j for i) = W_h h_j + W_e e_ij (split so the hidden part is per drone)
        # (keys and values in one matrix each: [key | value])
        self.kv_h = nn.Linear(hidden, 2 * attn)
        self.kv_e = nn.Linear(pair, 2 * attn, bias=False)
        self.null_score = nn.Parameter(torch.zeros(1))
        self.out = nn.Linear(hidden, 3)
        nn.init.zeros_(self.out.weight)
        nn.init.zeros_(self.out.bias)

    def reference(self, observed: Tensor, intended: Tensor | None) -> Tensor:
        if self.uses_intended and intended is not None:
            return intended
        return constant_velocity(observed, self.horizon_steps, self.dt, self.cv_window)

    def forward(self, observed: Tensor, intended: Tensor | None = None, mask: Tensor | None = None) -> Tensor:
        ref = self.reference(observed, intended)
        H = ref.shape[1]
        if mask is None:
            mask = torch.ones(observed.shape[0], observed.shape[2], dtype=torch.bool, device=observed.device)
        h, c = self.encode(observed)
        ref_prev = 2.0 * ref[:, 0] - ref[:, 1] if H > 1 else ref[:, 0]
        pos = observed[:, observed.shape[1] - 1]  # (B, N, 3)
        dev = pos - ref_prev
        outs = []
        for t in range(H):
            ref_t = ref[:, t]
            h, c, dev = self.step(h, c, pos, dev, ref_t, ref_prev, mask)
            pos = ref_t + dev
            outs.append(pos)
            ref_prev = ref_t
        return torch.stack(outs, dim=1)  # (B, H, N, 3)

    def encode(self, observed: Tensor) -> tuple[Tensor, Tensor]:
        """Each drone's observation through the shared encoder LSTM: (h, c), each (B, N, hidden)."""
        B, To, N, _ = observed.shape
        vel = (observed[:, 1:] - observed[:, :-1]) / self.dt  # (B, To-1, N, 3)
        z = (observed[:, 1:, :, 2:3] - self.z_centre) / self.z_scale
        x = self.enc_in(torch.cat([vel, z], dim=-1))  # (B, To-1, N, E)
        x = x.permute(0, 2, 1, 3).reshape(B * N, To - 1, x.shape[3])
        _, (h0, c0) = self.encoder(x)
        return h0[0].view(B, N, self.hidden), c0[0].view(B, N, self.hidden)

    def step(
        self, h: Tensor, c: Tensor, pos: Tensor, dev: Tensor, ref_t: Tensor, ref_prev: Tensor, mask: Tensor
    ) -> tuple[Tensor, Tensor, Tensor]:
        """One decoder step: the drones at pos (B, N, 3), deviating by dev from the reference, move
        to the reference sample ref_t; h, c (B, N, hidden); returns the new (h, c) and the deviation at
        ref_t."""
        B, N, _ = pos.shape
        dt = self.dt
        pair_mask = mask.unsqueeze(1) & mask.unsqueeze(2)  # (B, i, j)
        eye = torch.eye(N, dtype=torch.bool, device=pos.device).unsqueeze(0)
        pair_mask = pair_mask & ~eye
        neg = torch.full((B, N, N), -1e9, dtype=pos.dtype, device=pos.device)
        scale = 1.0 / math.sqrt(self.attn)
        uvel = (ref_t - ref_prev) / dt  # (B, N, 3)
        # pair geometry at the current predicted positions
        d_m = pos.unsqueeze(1) - pos.unsqueeze(2)  # (B, i, j, 3): j - i (m)
        r_m = torch.sqrt(d_m[..., 0] * d_m[..., 0] + d_m[..., 1] * d_m[..., 1] + 1e-12).unsqueeze(-1)
        # downwash acts within a narrow column: far pairs are gated out (features, pooling
        # and attention), so that nine drones far away do not drown the one overhead
        # (exponents clamped at 30: no denormal floats, which make CPU arithmetic crawl)
        gate = torch.exp(-torch.clamp((r_m / self.gate_radius) ** 2, max=30.0))  # (B, i, j, 1)
        rel = torch.tanh(d_m / self.pos_scale)
        bump1 = torch.exp(-torch.clamp((r_m / 0.1) ** 2, max=30.0))
        bump2 = torch.exp(-torch.clamp((r_m / 0.25) ** 2, max=30.0))
        below = torch.clamp(d_m[..., 2:3], 0.0, 2.0)  # j above i by this (m)
        inv_below = (below > 0).to(below.dtype) * 0.2 / (below + 0.2)
        uj = uvel.unsqueeze(1).expand(B, N, N, 3)
        ui = uvel.unsqueeze(2).expand(B, N, N, 3)
        feats = torch.cat([rel, torch.tanh(r_m / self.pos_scale), bump1, bump2, below, inv_below, uj, ui], dim=-1)
        g = gate * pair_mask.unsqueeze(-1).to(gate.dtype)
        e = self.pair(feats) * g  # (B, i, j, P)
        hb = h
        kv = self.kv_h(hb).unsqueeze(1) + self.kv_e(e)  # (B, i, j, 2A)
        k = kv[..., : self.attn]
        v = kv[..., self.attn :]
        q = self.query(hb)  # (B, i, A)
        s = (k * q.unsqueeze(2)).sum(-1) * scale  # (B, i, j)
        s = s + torch.log(gate.squeeze(-1) + 1e-6)
        s = torch.where(pair_mask, s, neg)
        s0 = self.null_score.view(1, 1, 1).expand(B, N, 1)
        a = torch.softmax(torch.cat([s0, s], dim=-1), dim=-1)[..., 1:]  # (B, i, j)
        ctx = (a.unsqueeze(-1) * v).sum(2)  # (B, i, A)
        zin = (pos[..., 2:3] - self.z_centre) / self.z_scale
        din = self.dec_in(torch.cat([uvel, dev / self.dev_scale, zin], dim=-1))
        pooled = e.sum(2)  # (B, i, P)
        inp = torch.cat([din, ctx, pooled], dim=-1).reshape(B * N, din.shape[2] + ctx.shape[2] + pooled.shape[2])
        h2, c2 = self.decoder(inp, (h.reshape(B * N, self.hidden), c.reshape(B * N, self.hidden)))
        dev = dev + self.out(h2).view(B, N, 3) * self.out_scale
        return h2.view(B, N, self.hidden), c2.view(B, N, self.hidden), dev

    def config(self) -> dict:
        return {
            "hidden": self.hidden,
            "embed": self.enc_in[0].out_features,
            "pair": self.pair[0].out_features,
            "attn": self.attn,
            "dt": self.dt,
            "observe_steps": self.observe_steps,
            "horizon_steps": self.horizon_steps,
            "uses_intended": self.uses_intended,
            "cv_window": self.cv_window,
            "pos_scale": self.pos_scale,
            "dev_scale": self.dev_scale,
            "out_scale": self.out_scale,
            "z_centre": self.z_centre,
            "z_scale": self.z_scale,
            "gate_radius": self.gate_radius,
        }


def count_parameters(model: nn.Module) -> int:
    return int(sum(p.numel() for p in model.parameters()))
