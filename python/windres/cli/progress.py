"""Stages of a long command shown on a terminal: one tqdm bar over the stages, with the stage
being worked on and the time elapsed; nothing when stderr is not a terminal or with --quiet."""

from __future__ import annotations

import sys
import threading

REFRESH_SECONDS = 1.0  # the elapsed time ticks on while one stage lasts minutes (16,000 drones)


class StageProgress:
    def __init__(self, stages: list[str], enabled: bool | None = None):
        self._stages = stages
        self._bar = None
        if enabled is None:
            enabled = sys.stderr.isatty()
        if enabled:
            from tqdm import tqdm

            self._bar = tqdm(
                total=len(stages),
                desc=stages[0],
                unit="stage",
                file=sys.stderr,
                leave=True,
                bar_format="{desc:<32} {bar} {n_fmt}/{total_fmt} stages, {elapsed}",
            )
            self._stop = threading.Event()
            self._ticker = threading.Thread(target=self._tick, name="stage-progress", daemon=True)
            self._ticker.start()

    def _tick(self) -> None:
        while not self._stop.wait(REFRESH_SECONDS):
            self._bar.refresh()

    def __call__(self, stage: str) -> None:
        """Stage `stage` begins: the stages before it are done."""
        if self._bar is None:
            return
        done = self._stages.index(stage) if stage in self._stages else self._bar.n
        self._bar.update(done - self._bar.n)
        self._bar.set_description_str(stage)

    def close(self, completed: bool = True) -> None:
        """Fill the bar when the command completed; otherwise leave it where it stopped."""
        if self._bar is not None:
            self._stop.set()
            self._ticker.join()
            if completed and self._bar.n < len(self._stages):
                self._bar.update(len(self._stages) - self._bar.n)
                self._bar.set_description_str("done")
            self._bar.close()
