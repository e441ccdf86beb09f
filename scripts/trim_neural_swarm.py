#!/usr/bin/env python3
"""Regenerate the trimmed Neural-Swarm flights shipped in python/windres/data/neural-swarm/ from a
full copy of the data set (the flight logs of github.com/aerorobotics/neural-swarm, see
python/windres/data/README.md).

    python scripts/trim_neural_swarm.py FULL_COPY [-o python/windres/data/neural-swarm] [--force]

Kept: every swap flight (folders compensated_swap_ss/ and uncompensated_swap_sss/, every
cfXX_NN.csv) and the four columns windres reads: time, x, y, z. The time column stays in
microseconds (whole numbers in the originals), positions in metres with 3 decimals (the originals
are whole millimetres), so the kept columns are bit-identical after reading. Output is gzip'd CSV
with a fixed timestamp, so the same input gives the same bytes.
"""

from __future__ import annotations

import argparse
import gzip
import sys
from pathlib import Path

import numpy as np

FOLDERS = ("compensated_swap_ss", "uncompensated_swap_sss")
HEADER = "# time[us],x[m],y[m],z[m]  (trimmed from the Neural-Swarm logs: columns 0-3 of the original)"


def trimmed_rows(path: Path) -> np.ndarray:
    rows = np.loadtxt(path, delimiter=",", comments="#", usecols=(0, 1, 2, 3), ndmin=2)
    millimetres = rows[:, 1:] * 1000.0
    if not np.allclose(millimetres, np.round(millimetres), atol=1e-6):
        sys.exit(f"{path}: positions are not whole millimetres; 3 decimals would lose precision")
    if not np.allclose(rows[:, 0], np.round(rows[:, 0])):
        sys.exit(f"{path}: times are not whole microseconds")
    return rows


def write_trimmed(rows: np.ndarray, out: Path) -> None:
    lines = [HEADER] + [f"{int(round(t))},{x:.3f},{y:.3f},{z:.3f}" for t, x, y, z in rows]
    data = ("\n".join(lines) + "\n").encode()
    with open(out, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0, filename="") as gz:
        gz.write(data)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("source", help="full copy of the Neural-Swarm flight data (with compensated_swap_ss/ ...)")
    ap.add_argument("-o", "--output", default="python/windres/data/neural-swarm", help="trimmed copy to write")
    ap.add_argument("--force", action="store_true", help="overwrite existing trimmed files")
    args = ap.parse_args()
    src, dst = Path(args.source), Path(args.output)
    logs = [f for folder in FOLDERS for f in sorted((src / folder).glob("cf*_*.csv"))]
    if not logs:
        sys.exit(f"no cfXX_NN.csv logs in {' or '.join(FOLDERS)} under {src}")
    for log in logs:
        out = dst / log.parent.name / (log.name + ".gz")
        if out.exists() and not args.force:
            sys.exit(f"{out} already exists; pass --force to overwrite it")
        out.parent.mkdir(parents=True, exist_ok=True)
        write_trimmed(trimmed_rows(log), out)
    print(f"wrote {len(logs)} trimmed logs under {dst}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
