"""TorchScript export and loading. A model file is `torch.jit.script(model).save(path)` with the
metadata JSON embedded as the extra file "metadata.json"; a copy is written next to it as
`<name>.json` for people and tools that do not load torch. Loading needs no training code."""
from __future__ import annotations

import json
from pathlib import Path

from windres.errors import InputError, require

METADATA_FORMAT = "windres.deviation-predictor"


def export_model(model, path, metadata: dict) -> Path:
    torch = require("torch", "predict")
    path = Path(path)
    meta = {"format": METADATA_FORMAT, "version": 1, "model": model.config(), "torch": torch.__version__}
    meta.update(metadata)
    scripted = torch.jit.script(model.eval())
    text = json.dumps(meta, indent=2, sort_keys=True)
    scripted.save(str(path), _extra_files={"metadata.json": text})
    path.with_suffix(".json").write_text(text + "\n")
    return path


def load_scripted(path):
    """(module, metadata) of a saved model file."""
    torch = require("torch", "predict")
    path = Path(path)
    if not path.exists():
        raise InputError(f"model file not found: {path}")
    extra = {"metadata.json": ""}
    try:
        module = torch.jit.load(str(path), map_location="cpu", _extra_files=extra)
    except RuntimeError as exc:
        raise InputError(f"{path}: not a TorchScript model file ({str(exc).splitlines()[0]})") from None
    try:
        meta = json.loads(extra["metadata.json"] or "{}")
    except json.JSONDecodeError:
        meta = {}
    if meta.get("format") != METADATA_FORMAT:
        raise InputError(f"{path}: not a windres deviation predictor (no '{METADATA_FORMAT}' metadata)")
    module.eval()
    return module, meta
