#!/usr/bin/env python3
"""Calibrate / check the simulator's downwash model on the Neural-Swarm flight and draw the figure
docs/figures/downwash_calibration.png (docs/simulator.md).

    PYTHONPATH=python .venv/bin/python scripts/calibrate_downwash.py [--search] [-o FIGURE]

Without --search it evaluates the built-in (calibrated) parameters; with --search it runs the grid
search over spreading rate S, push coefficient C and rejection time constant tau that chose them
(objective: peak error + shape error of the lowest drone; the middle drone, not fitted, breaks
ties), and prints the best candidates.
"""

from __future__ import annotations

import argparse
import itertools
from pathlib import Path

import numpy as np

from windres.sim import calibration, default_config


def search(flight) -> None:
    """Rank (S, C, tau) by the lowest drone's peak + shape error; the middle drone's peak error (not
    part of the objective) is printed as the tie-breaker used in docs/simulator.md."""
    rows = []
    for S, C, tau in itertools.product(
        [0.2, 0.25, 0.3, 0.35, 0.4, 0.5], [1.0, 1.5, 1.8, 2.0, 2.2, 2.5, 3.0], [0.075, 0.1, 0.125, 0.15, 0.2, 0.25]
    ):
        cfg = default_config(spreading_rate=S, push_coefficient=C, rejection_time_constant=tau)
        r = calibration.run_calibration(flight, cfg)
        if r.peak_error > 0.3 or r.shape_error > 0.3:
            continue
        m = calibration.run_calibration(flight, cfg, middle_simulated=True)
        mid = abs(m.middle_simulated_peak - m.middle_measured_peak) / m.middle_measured_peak
        rows.append((r.peak_error + r.shape_error, r.peak_error, r.shape_error, mid, S, C, tau, r.simulated_peak))
    rows.sort()
    print(" objective  peak_err  shape_err  middle_err     S     C    tau  sim_peak")
    for row in rows[:12]:
        print("  {:.3f}     {:.3f}     {:.3f}      {:.3f}     {:.2f}  {:.2f}  {:.3f}  {:.3f}".format(*row))


def figure(flight, report, middle, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
    ax = axes[0]
    ax.plot(report.times, 100 * report.measured_sink, color="black", lw=1.2, label="measured (cf50, Neural-Swarm log)")
    ax.plot(report.times, 100 * report.simulated_sink, color="tab:red", lw=1.2, label="simulated (cf51, cf52 replayed)")
    for c in flight.crossings:
        ax.axvline(c, color="tab:blue", lw=0.6, ls=":")
    ax.set_ylabel("z - set-point (cm)")
    ax.set_title(
        f"Lowest drone, 0.29 m and 0.58 m below the others: peak sink measured {100 * report.measured_peak:.1f} cm, "
        f"simulated {100 * report.simulated_peak:.1f} cm; shape error {100 * report.shape_error:.0f}%",
        fontsize=9,
    )
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(alpha=0.3)
    ax = axes[1]
    mm = flight.positions[:, 1, 2] - np.median(flight.positions[:, 1, 2])
    ax.plot(report.times, 100 * mm, color="black", lw=1.2, label="measured (cf51)")
    ax.plot(
        report.times,
        100 * (middle.simulated_sink_middle),
        color="tab:red",
        lw=1.2,
        label="simulated (cf52 replayed, cf50 simulated)",
    )
    for c in flight.crossings:
        ax.axvline(c, color="tab:blue", lw=0.6, ls=":")
    ax.set_ylabel("z - set-point (cm)")
    ax.set_xlabel("time (s); dotted: upper drones pass over")
    ax.set_title(
        f"Validation (not fitted): middle drone, 0.29 m below the top one: peak sink measured "
        f"{100 * middle.middle_measured_peak:.1f} cm, simulated {100 * middle.middle_simulated_peak:.1f} cm",
        fontsize=9,
    )
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--search", action="store_true", help="run the parameter grid search")
    ap.add_argument("--data", default=None, help="folder with cf50_00.csv, cf51_00.csv, cf52_00.csv")
    ap.add_argument("-o", "--output", default="docs/figures/downwash_calibration.png")
    args = ap.parse_args()
    flight = calibration.load_flight(args.data)
    if args.search:
        search(flight)
    report = calibration.run_calibration(flight)
    middle = calibration.run_calibration(flight, middle_simulated=True)
    print("\n".join(report.lines()))
    print(
        f"validation, middle drone: measured {middle.middle_measured_peak:.3f} m, "
        f"simulated {middle.middle_simulated_peak:.3f} m"
    )
    figure(flight, report, middle, Path(args.output))


if __name__ == "__main__":
    main()
