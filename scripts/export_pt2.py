#!/usr/bin/env python3
"""Write the torch.export archive (.pt2) next to TorchScript deviation-predictor files (.pt), with the
same weights and metadata (docs/predictor.md, section 5). `windres train` writes both itself; this
converts models trained before it did.

    PYTHONPATH=python .venv/bin/python scripts/export_pt2.py python/windres/predict/models/*.pt [--force]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from windres.errors import InputError
from windres.predict.export import archive_from_scripted, supports_export


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("models", nargs="+", help="TorchScript model files (.pt)")
    ap.add_argument("--force", action="store_true", help="overwrite existing .pt2 files")
    args = ap.parse_args()
    if not supports_export():
        sys.exit("this torch cannot write torch.export archives")
    for name in args.models:
        path = Path(name)
        if path.with_suffix(".pt2").exists() and not args.force:
            sys.exit(f"{path.with_suffix('.pt2')} already exists; pass --force to overwrite it")
        try:
            print(f"wrote {archive_from_scripted(path)}")
        except InputError as exc:
            sys.exit(str(exc))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
