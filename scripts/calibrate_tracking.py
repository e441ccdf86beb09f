#!/usr/bin/env python3
"""Tracking calibration on the real Neural-Swarm flights, next to the downwash, cross-validated by
flight (windres.sim.tracking_calibration, docs/simulator.md section 3).

    PYTHONPATH=python .venv/bin/python scripts/calibrate_tracking.py [--real-data DIR] [--folds 4]
        [--seed 0] [-o results.json] [--force]

Per fold: the simulator's horizontal gains and a second-order response with partial feed-forward,
fitted on the drones with nothing above them of the other folds' flights; their errors on the
fold's drones with nothing above (tracking) and, simulated with the downwash on, on the fold's
drones in another's wind (downwash), by folder (the compensated flights fly another controller).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from windres.errors import InputError


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--real-data", default=None, help="folder of Neural-Swarm logs (default: the shipped copy)")
    ap.add_argument("--folds", type=int, default=4)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("-o", "--output", default=None, help="write the folds and pooled errors as JSON")
    ap.add_argument("--force", action="store_true", help="overwrite the output file")
    args = ap.parse_args()
    if args.output and Path(args.output).exists() and not args.force:
        sys.exit(f"{args.output} already exists; pass --force to overwrite it")
    from windres.predict.real_flights import load_real_flights
    from windres.sim.tracking_calibration import cross_validate, pooled_errors

    try:
        real = load_real_flights(args.real_data)
        folds = cross_validate(real, args.folds, args.seed)
    except InputError as exc:
        sys.exit(str(exc))
    folders = sorted({folder for f in folds for folder in f["downwash"]})
    pooled = {
        "tracking": pooled_errors(folds, "tracking"),
        "downwash": {folder: pooled_errors(folds, "downwash", folder) for folder in folders},
    }
    print("held-out flights, mean error after 0.5 s (mm), drones")
    for name, v in pooled["tracking"].items():
        print(f"  tracking (nothing above)  {name:<32} {1000 * v['error']:6.2f}  {v['drones']}")
    for folder, errors in pooled["downwash"].items():
        for name, v in errors.items():
            print(f"  downwash, {folder:<24} {name:<32} {1000 * v['error']:6.2f}  {v['drones']}")
    if args.output:
        Path(args.output).write_text(json.dumps({"folds": folds, "pooled": pooled}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
