"""windres plan shows its stages on a terminal, and nothing otherwise or with --quiet."""

import fcntl
import os
import pty
import struct
import subprocess
import sys
import termios

from conftest import write_csv

from windres.formations import ground_grid


def run_on_terminal(cwd, *args) -> tuple[int, str]:
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 40, 120, 0, 0))  # a terminal 120 columns wide
    proc = subprocess.Popen([sys.executable, "-m", "windres", *args], cwd=cwd, stdout=slave, stderr=slave)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 4096)
        except OSError:  # the child closed the terminal
            break
        if not data:
            break
        chunks.append(data)
    os.close(master)
    return proc.wait(timeout=300), b"".join(chunks).decode(errors="replace")


def formations(tmp_path):
    s = ground_grid(12, spacing=0.5, z=0.5)
    write_csv(tmp_path / "s.csv", s)
    write_csv(tmp_path / "g.csv", s[::-1] + [0.2, 0.1, 1.2])


def test_terminal_shows_the_stages_with_elapsed_time(tmp_path):
    formations(tmp_path)
    code, out = run_on_terminal(tmp_path, "plan", "s.csv", "g.csv", "-o", "plan.json")
    assert code == 0, out
    assert "4/4 stages" in out and "assigning goals" in out and "validating" in out
    assert "planned 12 drones" in out


def test_no_progress_when_not_a_terminal_or_quiet(tmp_path, run_cli):
    formations(tmp_path)
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json")
    assert code == 0 and "planned 12 drones" in out
    assert "stages" not in out + err
    code, out = run_on_terminal(tmp_path, "plan", "s.csv", "g.csv", "-o", "quiet.json", "--quiet")
    assert code == 0 and "planned 12 drones" in out
    assert "stages" not in out


def test_elapsed_time_ticks_during_a_long_stage(monkeypatch):
    # One stage of a 16,000-drone plan lasts minutes: the bar's clock must move meanwhile.
    import io
    import time

    from windres.cli import progress as progress_module

    out = io.StringIO()
    monkeypatch.setattr(sys, "stderr", out)
    monkeypatch.setattr(progress_module, "REFRESH_SECONDS", 0.05)
    bar = progress_module.StageProgress(["first", "second"], enabled=True)
    bar("first")
    time.sleep(1.3)  # no stage begins meanwhile: only the ticker redraws
    shown = out.getvalue()
    bar.close()
    assert "first" in shown and "00:01" in shown


def test_the_planning_stage_tells_its_long_steps():
    # The demo's straight flights end late, so smooth trajectories are tried: horizon by horizon.
    import windres
    from windres.formations import demo_scenario
    from windres.planner import PLAN_STAGES

    s, g, arena = demo_scenario()
    told = []
    plan = windres.plan(windres.Problem(s, g, arena=arena), assign="identity", progress=told.append)
    assert told[:2] == list(PLAN_STAGES)
    horizons = [m for m in told[2:] if m.startswith("smooth trajectories, ") and m.endswith("x bound")]
    assert len(horizons) == len(plan.extra["planner"]["smooth"]["tried"])
