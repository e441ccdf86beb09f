"""Export and loading of trained models, in two formats that carry the same metadata JSON:

- TorchScript (`<name>.pt`): `torch.jit.script(model).save(path)` with the metadata embedded as the
  extra file "metadata.json". The design card requires it; it loads with torch alone.
- torch.export (`<name>.pt2`): a PT2 archive of two exported programs, "encode" (the observation
  through the encoder) and "step" (one decoder step), with the same extra file; the loop over the
  future samples runs in `ExportedDeviationModule`. Exporting the whole forward would unroll that
  loop for one horizon (45 steps: a 6 MB archive that takes 45 s to load). A model with no
  recurrent loop (the downwash response model) is one program, "forward" (`ExportedForwardModule`).

A copy of the metadata is written next to them as `<name>.json` for people and tools that do not
load torch. Loading needs no training code.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

from windres.errors import InputError, require

METADATA_FORMAT = "windres.deviation-predictor"
# torch 2.13 deprecates TorchScript in favour of torch.export; the .pt files stay (the design card
# requires them), so these two calls silence exactly that warning and nothing else.
JIT_DEPRECATION = r".*torch\.jit\.(script|load)` is deprecated.*"


def jit_script(model):
    """torch.jit.script(model) without torch's TorchScript deprecation warning."""
    torch = require("torch", "predict")
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=JIT_DEPRECATION, category=DeprecationWarning)
        return torch.jit.script(model)


def jit_load(path, extra: dict):
    torch = require("torch", "predict")
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=JIT_DEPRECATION, category=DeprecationWarning)
        return torch.jit.load(str(path), map_location="cpu", _extra_files=extra)


def supports_export() -> bool:
    """Whether the installed torch can write and read the .pt2 archives (torch.export + PT2 archive)."""
    try:
        from torch.export.pt2_archive._package import load_pt2, package_pt2  # noqa: F401
    except ImportError:
        return False
    return True


def torchscript_available() -> bool:
    """Whether the installed torch still has TorchScript (deprecated since torch 2.13)."""
    torch = require("torch", "predict")
    return hasattr(getattr(torch, "jit", None), "load")


def export_model(model, path, metadata: dict) -> Path:
    """Write `path` (.pt, TorchScript), `<path>.json` and, where torch supports it, `<path>.pt2`."""
    torch = require("torch", "predict")
    path = Path(path)
    meta = {"format": METADATA_FORMAT, "version": 1, "model": model.config(), "torch": torch.__version__}
    meta.update(metadata)
    text = json.dumps(meta, indent=2, sort_keys=True)
    jit_script(model.eval()).save(str(path), _extra_files={"metadata.json": text})
    path.with_suffix(".json").write_text(text + "\n")
    if supports_export():
        export_program(model, path.with_suffix(".pt2"), text)
    return path


def export_program(model, path, metadata_text: str) -> Path:
    """The model's encode and step as exported programs in one PT2 archive, any batch and drone count
    (a model without a recurrent step, the downwash response model: its forward as one program)."""
    torch = require("torch", "predict")
    from torch.export.pt2_archive._package import package_pt2

    model = model.eval()
    if not hasattr(model, "step"):
        return _export_forward(model, path, metadata_text)
    batch, drones = torch.export.Dim("batch", min=1), torch.export.Dim("drones", min=1)
    per_drone = {0: batch, 1: drones}
    # example sizes above 1 (torch.export specialises sizes 0 and 1), contiguous like the real inputs
    observed = torch.zeros(2, model.observe_steps, 3, 3)
    with torch.no_grad():
        h, c = model.encode(observed)
    pos = observed[:, -1].contiguous()
    mask = torch.ones(2, 3, dtype=torch.bool)
    encode_module, step_module = _adapters(model)
    with warnings.catch_warnings():
        # nn.LSTM re-assigns its flat weight list while traced; the exported weights are its
        # parameters all the same (the tests compare the archive with the model)
        warnings.filterwarnings("ignore", message=r".*_flat_weights.*were assigned during export.*")
        encode = torch.export.export(encode_module, (observed,), dynamic_shapes=({0: batch, 2: drones},))
        step = torch.export.export(
            step_module,
            (h, c, pos, pos.clone(), pos.clone(), pos.clone(), mask),
            dynamic_shapes=tuple(per_drone for _ in range(7)),
        )
    package_pt2(
        str(path), exported_programs={"encode": encode, "step": step}, extra_files={"metadata.json": metadata_text}
    )
    return Path(path)


def _export_forward(model, path, metadata_text: str) -> Path:
    """The whole forward(observed, intended, mask) as one program: any batch, drone count and horizon."""
    torch = require("torch", "predict")
    from torch.export.pt2_archive._package import package_pt2

    batch, drones = torch.export.Dim("batch", min=1), torch.export.Dim("drones", min=2)
    horizon = torch.export.Dim("horizon", min=2)
    observed = torch.zeros(2, model.observe_steps, 3, 3)
    intended = torch.zeros(2, 4, 3, 3)
    mask = torch.ones(2, 3, dtype=torch.bool)
    shapes = ({0: batch, 2: drones}, {0: batch, 1: horizon, 2: drones}, {0: batch, 1: drones})
    program = torch.export.export(model, (observed, intended, mask), dynamic_shapes=shapes)
    package_pt2(str(path), exported_programs={"forward": program}, extra_files={"metadata.json": metadata_text})
    return Path(path)


def eager_model(path):
    """(model, metadata) rebuilt from a TorchScript model file: to train it further. The model is a
    SocialAttentionLSTM, or a DownwashResponseModel where the metadata says so."""
    scripted, meta = load_scripted(path)
    if meta["model"].get("kind") == "downwash-response":
        from windres.predict.downwash_response import DownwashResponseModel as model_class
    else:
        from windres.predict.model import SocialAttentionLSTM as model_class
    model = model_class(**meta["model"])
    model.load_state_dict(scripted.state_dict())
    return model.eval(), meta


def archive_from_scripted(path) -> Path:
    """Write `<path>.pt2` for the TorchScript model file `path` (same weights, same metadata)."""
    model, meta = eager_model(path)
    return export_program(model, Path(path).with_suffix(".pt2"), json.dumps(meta, indent=2, sort_keys=True))


def load_model(path):
    """(module, metadata) of a saved model: a .pt2 archive, or a TorchScript file otherwise."""
    path = Path(path)
    if path.suffix == ".pt2":
        return load_program(path)
    return load_scripted(path)


def load_scripted(path):
    """(module, metadata) of a TorchScript model file."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"model file not found: {path}")
    extra = {"metadata.json": ""}
    try:
        module = jit_load(path, extra)
    except RuntimeError as exc:
        raise InputError(f"{path}: not a TorchScript model file ({str(exc).splitlines()[0]})") from None
    meta = _checked_metadata(path, extra["metadata.json"])
    module.eval()
    return module, meta


def load_program(path):
    """(module, metadata) of a .pt2 archive written by export_program."""
    require("torch", "predict")
    path = Path(path)
    if not path.exists():
        raise InputError(f"model file not found: {path}")
    if not supports_export():
        raise InputError(f"{path}: this torch cannot read torch.export archives; load the .pt file instead")
    from torch.export.pt2_archive._package import load_pt2

    try:
        archive = load_pt2(str(path))
        programs = archive.exported_programs
        forward = programs.get("forward")
        if forward is None:
            encode, step = programs["encode"], programs["step"]
    except Exception as exc:  # a foreign or damaged archive: torch raises many kinds
        raise InputError(f"{path}: not a windres torch.export archive ({str(exc).splitlines()[0]})") from None
    extra = archive.extra_files.get("metadata.json", "")
    meta = _checked_metadata(path, extra.decode() if isinstance(extra, bytes) else extra)
    if forward is not None:
        return ExportedForwardModule(forward, meta["model"]), meta
    return ExportedDeviationModule(encode, step, meta["model"]), meta


def _checked_metadata(path: Path, text: str) -> dict:
    try:
        meta = json.loads(text or "{}")
    except json.JSONDecodeError:
        meta = {}
    if meta.get("format") != METADATA_FORMAT:
        raise InputError(f"{path}: not a windres deviation predictor (no '{METADATA_FORMAT}' metadata)")
    return meta


def _eval(self):
    return self


def _call_completed(self, observed, intended=None, mask=None):
    """Both exported modules' call: the inputs completed as the TorchScript module completes them,
    the module's own run without gradients (the exported parameters would otherwise track them),
    the padding drones dropped."""
    torch = require("torch", "predict")

    N = observed.shape[2]
    observed, intended, mask = _complete_inputs(self.config, observed, intended, mask)
    with torch.no_grad():
        return self._run(observed, intended, mask)[:, :, :N]


class ExportedDeviationModule:
    """Called like the TorchScript module: (observed, intended or None, mask or None) -> (B, H, N, 3).
    Runs the exported encode once and the exported step once per future sample."""

    def __init__(self, encode, step, config: dict):
        # guards re-check every input shape on every call; the shapes are ours, checked once here
        self.encode = encode.module(check_guards=False)
        self.step = step.module(check_guards=False)
        self.config = config

    eval = _eval
    __call__ = _call_completed

    def _run(self, observed, intended, mask):
        torch = require("torch", "predict")
        H = intended.shape[1]
        h, c = self.encode(observed)
        ref_prev = 2.0 * intended[:, 0] - intended[:, 1] if H > 1 else intended[:, 0]
        pos = observed[:, -1]
        dev = (pos - ref_prev).contiguous()
        outs = []
        for t in range(H):
            ref_t = intended[:, t].contiguous()
            h, c, dev = self.step(h, c, pos.contiguous(), dev, ref_t, ref_prev.contiguous(), mask)
            pos = ref_t + dev
            outs.append(pos)
            ref_prev = ref_t
        return torch.stack(outs, dim=1)


class ExportedForwardModule:
    """Called like the TorchScript module; runs a model exported as one forward program (the
    downwash response model). Horizons of two samples or more (DeviationPredictor asks no less)."""

    def __init__(self, forward, config: dict):
        self.forward = forward.module(check_guards=False)
        self.config = config

    eval = _eval
    __call__ = _call_completed

    def _run(self, observed, intended, mask):
        return self.forward(observed, intended, mask)


def _complete_inputs(cfg: dict, observed, intended, mask):
    """(observed, intended, mask) as the exported programs take them, contiguous: the reference
    path when the model does not read `intended` or gets none, a mask of all drones when none is
    given, and for a single drone a second one, masked out and far away (the programs assume two
    drones or more)."""
    torch = require("torch", "predict")
    from windres.predict.model import constant_velocity

    if not (cfg.get("uses_intended", True) and intended is not None):
        intended = constant_velocity(
            observed, int(cfg["horizon_steps"]), float(cfg["dt"]), int(cfg.get("cv_window", 1))
        )
    B, _, N, _ = observed.shape
    if mask is None:
        mask = torch.ones(B, N, dtype=torch.bool)
    if N == 1:
        observed = torch.cat([observed, observed + 100.0], dim=2)
        intended = torch.cat([intended, intended + 100.0], dim=2)
        mask = torch.cat([mask, torch.zeros(B, 1, dtype=torch.bool)], dim=1)
    return observed.contiguous(), intended.contiguous(), mask.contiguous()


def _adapters(model):
    """The model's encode and step as modules of their own (torch.export exports a forward)."""
    torch = require("torch", "predict")

    class Encode(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.model = model

        def forward(self, observed):
            return self.model.encode(observed)

    class Step(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.model = model

        def forward(self, h, c, pos, dev, ref_t, ref_prev, mask):
            return self.model.step(h, c, pos, dev, ref_t, ref_prev, mask)

    return Encode(), Step()
