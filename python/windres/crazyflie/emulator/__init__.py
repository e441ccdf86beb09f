"""A fake Crazyflie that speaks CRTP over UDP on 127.0.0.1, written from the protocol as cflib uses
it, so the swarm runtime can be tested end to end through the real cflib stack without hardware.

- `crtp`: packet codec (one UDP datagram = one CRTP packet)
- `tocs`: the log and param tables the fake firmware exposes
- `physics`: the simulated motion (high-level commander planner, uploaded trajectories)
- `handlers`: what each CRTP port answers
- `faults`: fault hooks (drop the link, stop answering, low battery)
- `server`: one drone per UDP port, all served by one thread
"""

from windres.crazyflie.emulator.server import EmulatedCrazyflie, EmulatorSwarm

__all__ = ["EmulatedCrazyflie", "EmulatorSwarm"]
