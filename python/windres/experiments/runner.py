"""Run an experiment: every (n, trial) scenario with every method, in parallel worker processes
(spawned, so each has its own copy of the C++ module) or as Ray tasks (use_ray; RAY_ADDRESS picks
a cluster), deterministic per seed: the rows depend only on the options, never on the number of
workers, where they ran or the order in which scenarios finish."""

from __future__ import annotations

import os
import sys

from windres.errors import InputError
from windres.experiments.methods import parse_methods, run_scenario
from windres.experiments.scenarios import setup

MAX_DRONES = 1000


def _positive_int(name: str, value, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise InputError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return value


def parse_drones(spec) -> tuple[int, ...]:
    """Drone counts from '5,10,15' or a list of integers (each 2..MAX_DRONES)."""
    items = spec.split(",") if isinstance(spec, str) else list(spec)
    out = []
    for item in items:
        try:
            v = int(str(item).strip())
        except ValueError:
            raise InputError(f"drones must be comma-separated integers such as 5,10,15, got {spec!r}") from None
        if not 2 <= v <= MAX_DRONES:
            raise InputError(f"drones: each count must be between 2 and {MAX_DRONES}, got {v}")
        out.append(v)
    if not out:
        raise InputError("drones: give at least one drone count")
    return tuple(dict.fromkeys(out))


def experiment_jobs(experiment: int, drones, trials: int, seed: int, methods, poses: str = "spaced") -> list[tuple]:
    return [(experiment, n, t, seed, methods, poses) for n in drones for t in range(trials)]


def run_experiment(
    experiment: int = 1,
    drones=None,
    trials: int | None = None,
    seed: int = 0,
    workers: int = 2,
    methods=None,
    progress: bool = True,
    poses: str = "spaced",
    use_ray: bool = False,
) -> list[dict]:
    """Rows (one per run, see methods.RUN_FIELDS) sorted by (n, trial, method order).
    poses: 'spaced' (poses 0.35 m apart) or 'clear' (and out of each other's hover wind)."""
    exp = setup(experiment)
    drones = exp.default_drones if drones is None else parse_drones(drones)
    trials = exp.default_trials if trials is None else _positive_int("trials", trials)
    seed = _positive_int("seed", seed, 0)
    workers = _positive_int("workers", workers)
    methods = parse_methods(methods)
    from windres.experiments.scenarios import make_scenario

    for n in drones:  # fail fast (one line) when a room cannot hold n drones
        make_scenario(experiment, n, 0, seed, poses)
    jobs = experiment_jobs(experiment, drones, trials, seed, methods, poses)
    from tqdm import tqdm

    bar = tqdm(
        total=len(jobs),
        desc=f"experiment {experiment}",
        unit="scenario",
        disable=not progress,
        file=sys.stderr,
        dynamic_ncols=True,
    )
    results: dict[int, list[dict]] = {}
    try:
        if use_ray:
            for i, rows in _on_ray(jobs):
                results[i] = rows
                bar.update(1)
        elif workers == 1 or len(jobs) == 1:
            for i, job in enumerate(jobs):
                results[i] = run_scenario(job)
                bar.update(1)
        else:
            import multiprocessing as mp
            from concurrent.futures import ProcessPoolExecutor, as_completed

            from windres.sim import set_default_threads

            # The workers run side by side: one thread per simulation.
            with ProcessPoolExecutor(
                max_workers=min(workers, len(jobs)),
                mp_context=mp.get_context("spawn"),
                initializer=set_default_threads,
                initargs=(1,),
            ) as pool:
                futures = {pool.submit(run_scenario, job): i for i, job in enumerate(jobs)}
                for fut in as_completed(futures):
                    results[futures[fut]] = fut.result()
                    bar.set_postfix_str(f"n={jobs[futures[fut]][1]}")
                    bar.update(1)
    finally:
        bar.close()
    return [row for i in range(len(jobs)) for row in results[i]]


def _single_threaded_scenario(job) -> list[dict]:
    from windres.sim import set_default_threads

    set_default_threads(1)  # tasks run side by side, as the local workers do
    return run_scenario(job)


def _on_ray(jobs):
    """(job index, rows) as Ray tasks finish."""
    try:
        import ray
    except ImportError:
        raise InputError("--ray needs Ray, which is not installed: pip install 'windres[ray]'") from None
    if not ray.is_initialized():
        ray.init(address=os.environ.get("RAY_ADDRESS") or None, ignore_reinit_error=True, log_to_driver=False)
    task = ray.remote(_single_threaded_scenario)
    pending = {task.remote(job): i for i, job in enumerate(jobs)}
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        yield pending.pop(done[0]), ray.get(done[0])
