"""DeviationPredictor: the planner-facing interface of a trained model (torch.export archive or
TorchScript), numpy in and out. The contract is documented in docs/predictor.md."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np

from windres.errors import InputError, require
from windres.predict.export import load_model, torchscript_available

REAL_MODEL = "deviation-response.pt"  # the downwash response model fitted on real flights (the default)
REAL_LSTM_MODEL = "deviation-real.pt"  # the mixed model fine-tuned on real flights, jointly with simulated ones
DEFAULT_MODEL = REAL_MODEL
SIM_MODEL = "deviation-intended.pt"  # simulation only, constant-velocity flights
OBSERVED_ONLY_MODEL = "deviation-observed.pt"
MIXED_MODEL = "deviation-mixed.pt"
TRAINED_ON = ("real", "real-lstm", "sim")
# auto: TorchScript while the installed torch still loads it (0.1 s to load against 6 s for the
# archive, and 8x faster on small scenes: bench/bench_predict_formats.py), else the .pt2 archive
FORMATS = ("auto", "export", "torchscript")


def models_dir() -> Path:
    return Path(str(resources.files("windres.predict").joinpath("models")))


class DeviationPredictor:
    """Predicts flown (deviated) trajectories of drones in each other's downwash.

    Attributes: dt (s, sample period of inputs and outputs), observe_steps (samples of the
    observation the model reads), horizon_steps (future samples it was trained to predict),
    uses_intended (the model reads the intended future path), train_drones (drones per scene in
    training; larger scenes use model averaging), metadata (training config, dataset hash,
    metrics).
    """

    def __init__(self, module, metadata: dict):
        require("torch", "predict")
        self.module = module
        self.metadata = metadata
        m = metadata.get("model", {})
        self.dt = float(m.get("dt", 0.1))
        self.observe_steps = int(m.get("observe_steps", 6))
        self.horizon_steps = int(m.get("horizon_steps", 45))
        self.uses_intended = bool(m.get("uses_intended", False))
        self.train_drones = int(metadata.get("train_drones", 10))
        self.rounds = int(metadata.get("averaging_rounds", 3))

    @classmethod
    def load(cls, path) -> DeviationPredictor:
        """A model file: a torch.export archive (.pt2) or a TorchScript file (.pt)."""
        module, meta = load_model(path)
        return cls(module, meta)

    @classmethod
    def load_default(
        cls, uses_intended: bool = True, motion: str | None = None, format: str = "auto", trained_on: str | None = None
    ) -> DeviationPredictor:
        """A shipped model. By default (trained_on="real") the downwash response model fitted on the
        real Neural-Swarm flights (docs/predictor.md, section 6); trained_on="real-lstm" the
        intended-path LSTM fine-tuned on them jointly with simulated flights. trained_on="sim", or
        any `motion` or uses_intended=False, picks a simulation-only model:
        motion "constant" (default) trained on constant-velocity flights, "mixed" on those and
        goTo-like rest-to-rest flights; uses_intended=False the paper's variant that reads only the
        observation. format: "export"
        reads the torch.export archive (.pt2), "torchscript" the .pt file, "auto" the .pt file while
        the installed torch has TorchScript, else the archive."""
        if format not in FORMATS:
            raise InputError(f"format must be one of {', '.join(FORMATS)}, got {format!r}")
        if trained_on is None:
            trained_on = "real" if uses_intended and motion is None else "sim"
        if trained_on not in TRAINED_ON:
            raise InputError(f"trained_on must be one of {', '.join(TRAINED_ON)}, got {trained_on!r}")
        if trained_on != "sim" and (not uses_intended or motion is not None):
            raise InputError(
                "the models trained on real flights read the intended path and have no motion "
                "variants; pass trained_on='sim' for the simulation-only models"
            )
        motion = motion or "constant"
        if motion not in ("constant", "mixed"):
            raise InputError(f"motion must be 'constant' or 'mixed', got {motion!r}")
        if motion == "mixed" and not uses_intended:
            raise InputError("the mixed-motion model reads the intended path (uses_intended=True)")
        if trained_on != "sim":
            name = REAL_MODEL if trained_on == "real" else REAL_LSTM_MODEL
        else:
            name = MIXED_MODEL if motion == "mixed" else (SIM_MODEL if uses_intended else OBSERVED_ONLY_MODEL)
        path = models_dir() / name
        if format == "export" or (format == "auto" and not torchscript_available()):
            path = path.with_suffix(".pt2")
        if not path.exists():
            raise InputError(f"the shipped model {path.name} is missing from {models_dir()}")
        return cls.load(path)

    def _check(self, observed, intended):
        obs = np.asarray(observed, dtype=np.float64)
        if obs.ndim != 3 or obs.shape[2] != 3:
            raise InputError(f"observed must have shape (T_obs, n, 3), got {obs.shape}")
        if obs.shape[0] < self.observe_steps:
            raise InputError(
                f"observed has {obs.shape[0]} samples; the model needs the last {self.observe_steps} "
                f"(every {self.dt} s)"
            )
        obs = obs[-self.observe_steps :]
        if not np.all(np.isfinite(obs)):
            raise InputError("observed contains non-finite values")
        itd = None
        if intended is not None:
            itd = np.asarray(intended, dtype=np.float64)
            if itd.ndim != 3 or itd.shape[1:] != obs.shape[1:] or itd.shape[0] < 2:
                raise InputError(f"intended must have shape (T_future >= 2, {obs.shape[1]}, 3), got {itd.shape}")
            if not np.all(np.isfinite(itd)):
                raise InputError("intended contains non-finite values")
        return obs, itd

    def predict(
        self, observed: np.ndarray, intended: np.ndarray | None = None, seed: int = 0, rounds: int | None = None
    ) -> np.ndarray:
        """observed (T_obs >= observe_steps, n, 3): positions every dt s, the last sample is now
        (only the last observe_steps are read); intended (T_future, n, 3) or None: the intended
        positions at now + dt, now + 2 dt, ... Returns the predicted positions (T_future, n, 3) at
        those times (T_future = horizon_steps when intended is None). Scenes of more than
        train_drones drones are averaged over `rounds` subsets per drone (seeded)."""
        torch = require("torch", "predict")
        obs, itd = self._check(observed, intended)
        n = obs.shape[1]
        H = itd.shape[0] if itd is not None else self.horizon_steps
        if n == 0:
            return np.zeros((H, 0, 3))
        use_itd = itd if self.uses_intended else None
        if n <= self.train_drones:
            with torch.no_grad():
                o = torch.from_numpy(obs[None].astype(np.float32))
                i = torch.from_numpy(itd[None].astype(np.float32)) if use_itd is not None else None
                out = self.module(o, i, None)[0].numpy().astype(np.float64)
            return out[:H] if out.shape[0] >= H else self._extend(out, H)
        from windres.predict.averaging import averaged_forward
        from windres.predict.metrics import constant_velocity_np

        paths = use_itd if use_itd is not None else constant_velocity_np(obs[None], self.horizon_steps, self.dt)[0]
        out = averaged_forward(self.module, obs, use_itd, paths, self.train_drones, int(rounds or self.rounds), seed)
        return out[:H] if out.shape[0] >= H else self._extend(out, H)

    def _extend(self, out: np.ndarray, H: int) -> np.ndarray:
        # observed-only model asked for more than its horizon: hold the last velocity
        extra = H - out.shape[0]
        v = (out[-1] - out[-2]) if out.shape[0] > 1 else np.zeros_like(out[-1])
        tail = out[-1][None] + np.arange(1, extra + 1)[:, None, None] * v[None]
        return np.concatenate([out, tail])

    def __repr__(self) -> str:
        return (
            f"DeviationPredictor(dt={self.dt}, observe_steps={self.observe_steps}, horizon_steps={self.horizon_steps}, "
            f"uses_intended={self.uses_intended}, train_drones={self.train_drones})"
        )
