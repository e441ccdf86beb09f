"""Training of the Social-attention LSTM on a deviation dataset (CPU, deterministic for a seed).

The loss is the average displacement error (mean Euclidean distance between predicted and flown
positions over the horizon, valid drones only), so training minimises ADE directly. Batches are
augmented with a random rotation about the vertical axis and a random mirror image (downwash is
symmetric about the vertical). The epoch with the lowest validation ADE is kept.
"""

from __future__ import annotations

import copy
import sys
import time
from dataclasses import asdict, dataclass

import numpy as np

from windres.errors import InputError, require
from windres.predict.dataset import DeviationDataset
from windres.predict.windows import Windows, make_windows


@dataclass
class TrainConfig:
    epochs: int = 20
    batch_size: int = 8
    lr: float = 2e-3
    lr_final: float = 1e-4
    weight_decay: float = 0.0
    grad_clip: float = 1.0
    val_fraction: float = 0.1
    loss: str = "ade"  # "ade" (mean Euclidean error) or "mse" (squared error; 1 % of the
    #                              drones, the extreme sinks, make 60 % of it: it learns slower)
    seed: int = 0
    threads: int = 2
    augment: bool = True
    uses_intended: bool = True
    hidden: int = 64
    embed: int = 32
    pair: int = 32
    attn: int = 32
    dt: float = 0.1
    observe_steps: int = 6  # 0.5 s observed (t = 0 .. 0.5 s at dt = 0.1)
    cv_window: int = 5  # observed-only model: its reference extrapolates the mean
    #                              velocity of the whole observation (the CV baseline: last 0.1 s)
    horizon_steps: int = 45  # the rest of the 5 s sequence

    def to_dict(self) -> dict:
        return asdict(self)

    def model_kwargs(self) -> dict:
        return dict(
            hidden=self.hidden,
            embed=self.embed,
            pair=self.pair,
            attn=self.attn,
            dt=self.dt,
            observe_steps=self.observe_steps,
            horizon_steps=self.horizon_steps,
            uses_intended=self.uses_intended,
            cv_window=self.cv_window,
        )


def _rotation(rng: np.random.Generator, batch: int) -> np.ndarray:
    """(batch, 3, 3) random yaw rotations, each mirrored (y -> -y) with probability 1/2."""
    a = rng.uniform(0, 2 * np.pi, batch)
    c, s = np.cos(a), np.sin(a)
    R = np.zeros((batch, 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
    flip = rng.uniform(size=batch) < 0.5
    R[flip, :, 1] *= -1
    return R.astype(np.float32)


def _loss(pred, truth, mask, kind: str = "mse"):
    torch = require("torch", "predict")
    sq = (((pred - truth) / 0.01) ** 2).sum(-1)  # (B, H, N), cm^2
    err = sq if kind == "mse" else torch.sqrt(sq + 1e-8) * 0.01
    m = mask.unsqueeze(1).expand_as(err).to(err.dtype)
    return (err * m).sum() / m.sum().clamp(min=1.0)


def predict_windows(model, w: Windows, batch_size: int = 64) -> np.ndarray:
    """Run an (eager or scripted) model over Windows with at most the trained number of drones."""
    torch = require("torch", "predict")
    outs = []
    with torch.no_grad():
        for k in range(0, len(w), batch_size):
            sl = slice(k, k + batch_size)
            obs = torch.from_numpy(np.ascontiguousarray(w.observed[sl], dtype=np.float32))
            itd = torch.from_numpy(np.ascontiguousarray(w.intended[sl], dtype=np.float32))
            msk = torch.from_numpy(np.ascontiguousarray(w.mask[sl]))
            outs.append(model(obs, itd, msk).numpy())
    return np.concatenate(outs) if outs else np.zeros_like(w.future)


def train(
    ds: DeviationDataset,
    cfg: TrainConfig | None = None,
    progress: bool = True,
    log=None,
    init_model=None,
    val_ds: DeviationDataset | None = None,
):
    """Train a SocialAttentionLSTM; returns (model, history) where history has per-epoch
    'train_loss' and 'val_ade' (metres), 'best_epoch', 'seconds'. init_model: continue from a copy
    of this model (fine-tuning; its architecture wins over cfg's). val_ds: validate on it and train
    on all of ds (a split chosen by the caller, e.g. by flight), instead of a random val_fraction."""
    torch = require("torch", "predict")
    from windres.predict.model import SocialAttentionLSTM

    cfg = cfg or TrainConfig()
    if cfg.epochs < 1:
        raise InputError(f"epochs must be >= 1, got {cfg.epochs}")
    torch.set_num_threads(max(1, min(2, int(cfg.threads))))
    torch.manual_seed(cfg.seed)
    torch.use_deterministic_algorithms(True)
    rng = np.random.default_rng(cfg.seed)
    w = make_windows(ds, cfg.dt, cfg.observe_steps, cfg.horizon_steps)
    S = len(w)
    perm = rng.permutation(S)
    if val_ds is not None:
        tr, val = w, make_windows(val_ds, cfg.dt, cfg.observe_steps, cfg.horizon_steps)
        n_val = len(val)
    else:
        n_val = int(round(cfg.val_fraction * S)) if S > 1 else 0
        n_val = min(max(n_val, 1 if S > 1 else 0), S - 1) if S > 1 else 0
        val, tr = w.subset(np.sort(perm[:n_val])), w.subset(np.sort(perm[n_val:]))
    model = copy.deepcopy(init_model) if init_model is not None else SocialAttentionLSTM(**cfg.model_kwargs())
    opt = torch.optim.Adam(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    steps_per_epoch = max(1, int(np.ceil(len(tr) / cfg.batch_size)))
    total = cfg.epochs * steps_per_epoch
    gamma = (cfg.lr_final / cfg.lr) ** (1.0 / max(1, total))
    sched = torch.optim.lr_scheduler.ExponentialLR(opt, gamma=gamma)
    T_obs = torch.from_numpy(tr.observed)
    T_itd = torch.from_numpy(tr.intended)
    T_fut = torch.from_numpy(tr.future)
    T_msk = torch.from_numpy(tr.mask)
    history = {"train_loss": [], "val_ade": [], "val_ade_wind": [], "best_epoch": 0, "seconds": 0.0}
    if n_val:
        e0 = np.linalg.norm(val.intended - val.future, axis=-1).mean(axis=1)
        history["baseline_val_ade"] = float(e0[val.mask].mean())
    best = (float("inf"), None)
    from tqdm import tqdm

    start = time.perf_counter()
    bar = tqdm(range(cfg.epochs), desc="training", unit="epoch", disable=not progress, file=sys.stderr)
    for epoch in bar:
        model.train()
        order = rng.permutation(len(tr))
        losses = []
        for b in range(steps_per_epoch):
            idx = torch.from_numpy(order[b * cfg.batch_size : (b + 1) * cfg.batch_size])
            obs, itd, fut, msk = T_obs[idx], T_itd[idx], T_fut[idx], T_msk[idx]
            if cfg.augment:
                R = torch.from_numpy(_rotation(rng, len(idx)))
                # rotate about the batch's own horizontal centre (the model is translation invariant in x, y)
                centre = obs[:, -1].mean(dim=1, keepdim=True).unsqueeze(1).clone()
                centre[..., 2] = 0.0
                rot = lambda x: torch.einsum("bij,btnj->btni", R, x - centre) + centre  # noqa: E731, B023
                obs, itd, fut = rot(obs), rot(itd), rot(fut)
            pred = model(obs, itd, msk)
            loss = _loss(pred, fut, msk, cfg.loss)
            opt.zero_grad()
            loss.backward()
            if cfg.grad_clip > 0:
                torch.nn.utils.clip_grad_norm_(model.parameters(), cfg.grad_clip)
            opt.step()
            sched.step()
            losses.append(float(loss.detach()))
        model.eval()
        tr_loss = float(np.mean(losses))
        if n_val:
            pv = predict_windows(model, val)
            err = np.linalg.norm(pv - val.future, axis=-1).mean(axis=1)
            v = float(err[val.mask].mean())
            vw = val.mask & val.in_wind
            history["val_ade_wind"].append(float(err[vw].mean()) if vw.any() else float("nan"))
        else:
            v = tr_loss
        history["train_loss"].append(tr_loss)
        history["val_ade"].append(v)
        if v < best[0]:
            best = (v, copy.deepcopy(model.state_dict()))
            history["best_epoch"] = epoch + 1
        bar.set_postfix(loss=f"{tr_loss:.4f}", val_ade=f"{v:.4f}")
        if log is not None:
            log(epoch + 1, tr_loss, v, history["val_ade_wind"][-1] if history["val_ade_wind"] else v)
    bar.close()
    torch.use_deterministic_algorithms(False)
    history["seconds"] = time.perf_counter() - start
    if best[1] is not None:
        model.load_state_dict(best[1])
    model.eval()
    return model, history


def save_loss_curve(history: dict, path, title: str = "Social-attention LSTM training") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ep = np.arange(1, len(history["train_loss"]) + 1)
    fig, ax = plt.subplots(figsize=(6, 3.6), dpi=100)
    ax.plot(ep, np.asarray(history["train_loss"]) * 100, label="train loss (ADE, augmented)")
    ax.plot(ep, np.asarray(history["val_ade"]) * 100, label="validation ADE")
    if history.get("baseline_val_ade") is not None:
        ax.axhline(history["baseline_val_ade"] * 100, color="gray", ls="--", lw=1, label="baseline (no deviation)")
    ax.set_xlabel("epoch")
    ax.set_ylabel("cm")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
