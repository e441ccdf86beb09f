# windres fly --swarm: which Crazyflie flies which drone of the plan (docs/crazyflie.md).
# Keys are the plan's drone ids (0..n-1, the rows of the START csv); values are cflib URIs.
cache: ~/.cache/windres/cflib   # cflib TOC cache: reconnects skip the TOC download
drones:
  0: radio://0/80/2M/E7E7E7E701
  1: radio://0/80/2M/E7E7E7E702
  2: radio://0/80/2M/E7E7E7E703
  3: {uri: radio://0/80/2M/E7E7E7E704}
  # an emulated drone (windres emulate) listens on udp://127.0.0.1:PORT
  4: udp://127.0.0.1:19854
  5: udp://127.0.0.1:19855
