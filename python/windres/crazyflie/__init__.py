"""Crazyflie support: trajectory export (Poly4D, Crazyswarm CSV), the swarm runtime (cflib) and a
CRTP emulator to test it without hardware (docs/crazyflie.md).

Nothing here imports cflib at module level: only `runtime` needs it, and it imports it when run.
"""
