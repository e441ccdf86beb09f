"""Load and inference time of the shipped deviation predictor in its two formats, side by side in
one run: the TorchScript file (.pt, the baseline) and the torch.export archive (.pt2, encode and step
programs with the loop over the horizon in Python). Both give the same predictions (tests).

    PYTHONPATH=python .venv/bin/python bench/bench_predict_formats.py [--repeats 5] [--threads 1]
"""

from __future__ import annotations

import argparse
import time

from bench_predict import best_of, scene


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    import torch

    from windres.predict import DeviationPredictor

    torch.set_num_threads(args.threads)
    rows = []
    for fmt in ("torchscript", "export"):
        t0 = time.perf_counter()
        pred = DeviationPredictor.load_default(format=fmt)
        load_s = time.perf_counter() - t0
        times = []
        for n in (10, 100):
            obs, itd = scene(n, 0, pred.observe_steps, pred.horizon_steps, pred.dt)
            pred.predict(obs, itd)  # warm-up (TorchScript profiles its first calls)
            times.append(best_of(lambda: pred.predict(obs, itd), args.repeats))  # noqa: B023 - called at once
        rows.append((fmt, load_s, *times))
    print(f"threads {args.threads}, best of {args.repeats}; 10 drones: one forward; 100: model averaging")
    print(f"{'format':<12} {'load s':>8} {'10 drones s':>12} {'100 drones s':>13}")
    for fmt, load_s, t10, t100 in rows:
        print(f"{fmt:<12} {load_s:8.2f} {t10:12.3f} {t100:13.3f}")
    base = rows[0]
    print(
        f"{'ratio':<12} {rows[1][1] / base[1]:8.1f} {rows[1][2] / base[2]:12.2f} {rows[1][3] / base[3]:13.2f}"
        "   (export / torchscript)"
    )


if __name__ == "__main__":
    main()
