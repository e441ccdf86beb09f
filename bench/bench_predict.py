"""Inference time of the deviation predictor for 100 drones (issue 4; target < 0.5 s on the 2-core
dev machine), with model averaging batched into one forward call, next to baselines measured in
the same run: the same averaging one subset at a time, and one forward pass over all 100 drones
(no averaging).

    PYTHONPATH=python .venv/bin/python bench/bench_predict.py [--model PATH] [--drones 100] [--repeats 5]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np


def scene(n: int, seed: int, observe: int, horizon: int, dt: float):
    """n drones on crossing straight flights at different heights in a 10 m x 10 m x 3 m arena."""
    rng = np.random.default_rng(seed)
    p0 = rng.uniform([0, 0, 0.5], [10, 10, 2.8], (n, 3))
    heading = rng.uniform(0, 2 * np.pi, n)
    speed = rng.uniform(0.2, 0.8, n)
    v = np.column_stack([speed * np.cos(heading), speed * np.sin(heading), rng.uniform(-0.1, 0.1, n)])
    t = np.arange(observe + horizon) * dt
    path = p0[None] + t[:, None, None] * v[None]
    return path[:observe], path[observe:]


def best_of(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", default=None)
    ap.add_argument("--drones", type=int, default=100)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    import torch

    torch.set_num_threads(args.threads)
    from windres.predict import DeviationPredictor
    from windres.predict.averaging import per_subset_forward

    pred = DeviationPredictor.load(args.model) if args.model else DeviationPredictor.load_default()
    obs, itd = scene(args.drones, 0, pred.observe_steps, pred.horizon_steps, pred.dt)
    itd_in = itd if pred.uses_intended else None
    pred.predict(obs, itd_in)  # warm up (TorchScript profiling runs)
    t_avg = best_of(lambda: pred.predict(obs, itd_in), args.repeats)

    def one_pass():
        with torch.no_grad():
            o = torch.from_numpy(obs[None].astype(np.float32))
            i = torch.from_numpy(itd[None].astype(np.float32)) if itd_in is not None else None
            pred.module(o, i, None)

    one_pass()
    t_one = best_of(one_pass, args.repeats)
    paths = itd
    t_loop = best_of(lambda: per_subset_forward(pred.module, obs, itd_in, paths, pred.train_drones, pred.rounds), 1)
    n, k, r = args.drones, pred.train_drones, pred.rounds
    kind = pred.metadata.get("model", {}).get("kind", "social-attention-lstm")
    print(
        f"deviation predictor ({kind}), {n} drones, {pred.horizon_steps} steps of {pred.dt} s, "
        f"torch threads {args.threads}"
    )
    print(f"  {'method':<52} {'seconds':>9} {'ratio':>7}")
    print(
        f"  {'averaging, batched (' + str(n * r) + ' subsets of ' + str(k) + ', one call)':<52} {t_avg:9.3f} {1.0:7.2f}"
    )
    print(f"  {'averaging, one subset at a time (baseline)':<52} {t_loop:9.3f} {t_loop / t_avg:7.2f}")
    print(f"  {'no averaging, one pass over all ' + str(n) + ' drones':<52} {t_one:9.3f} {t_one / t_avg:7.2f}")
    print(f"  target: batched averaging under 0.5 s -> {'met' if t_avg < 0.5 else 'NOT met'}")
    print(f"  load average (1, 5, 15 min): {', '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
