"""Emulated Crazyflies on UDP ports of 127.0.0.1, one drone per port, all served by one thread
(a selector over the sockets; physics and log blocks are advanced between datagrams)."""

from __future__ import annotations

import logging
import selectors
import socket
import threading
import time

import numpy as np

from windres.crazyflie.emulator import crtp
from windres.crazyflie.emulator.faults import LOW_BATTERY_V, Faults
from windres.crazyflie.emulator.handlers import Event, Firmware
from windres.crazyflie.emulator.physics import DronePhysics

TICK_S = 0.01  # physics step when nothing else happens
log = logging.getLogger(__name__)


class EmulatedCrazyflie:
    """One fake drone: a UDP socket, its firmware state and fault hooks."""

    def __init__(self, position, host: str = "127.0.0.1", port: int = 0, name: str = ""):
        self.faults = Faults()
        self.physics = DronePhysics(position)
        self.firmware = Firmware(self.physics, self.faults)
        self.sock: socket.socket | None = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind((host, port))
        self.sock.setblocking(False)
        self.host, self.port = self.sock.getsockname()
        self.name = name or f"cf@{self.port}"
        self.client: tuple | None = None
        self.lock = threading.RLock()  # the server thread and fault hooks/inspectors share the state

    @property
    def uri(self) -> str:
        return f"udp://{self.host}:{self.port}"

    # ---- fault hooks -----------------------------------------------------------------------
    def drop_link(self) -> None:
        """Close the socket: the client's next datagram is refused, which cflib reports as a lost link."""
        with self.lock:
            self.faults.link_dropped = True

    def stop_answering(self, silent: bool = True) -> None:
        with self.lock:
            self.faults.silent = silent

    def push(self, offset) -> None:
        """Displace the flying drone by `offset` (m) from its setpoint, e.g. to trip the deviation rule."""
        with self.lock:
            self.physics.offset = np.asarray(offset, dtype=float).copy()

    def set_battery(self, volts: float | None = LOW_BATTERY_V) -> None:
        with self.lock:
            self.faults.battery_v = volts

    # ---- inspection (thread safe copies) ----------------------------------------------------
    def position(self) -> np.ndarray:
        with self.lock:
            self.physics.step(time.monotonic())
            return self.physics.position.copy()

    def events(self, kind: str | None = None) -> list[Event]:
        with self.lock:
            return [e for e in self.firmware.events if kind is None or e.kind == kind]

    def memory(self) -> bytes:
        with self.lock:
            return bytes(self.firmware.memory)

    def defined_pieces(self, traj_id: int = 1):
        with self.lock:
            return self.firmware.trajectory_pieces(traj_id)

    # ---- server side ---------------------------------------------------------------------------
    def _send(self, packets) -> None:
        if self.sock is None or self.client is None or self.faults.silent:
            return
        for pk in packets:
            try:
                self.sock.sendto(pk.encode(), self.client)
            except OSError:
                pass  # the client went away; a real drone does not care either

    def _close(self) -> None:
        if self.sock is not None:
            self.sock.close()
            self.sock = None


class EmulatorSwarm:
    """N emulated Crazyflies. Use as a context manager; `uris` lists their cflib URIs."""

    def __init__(self, positions, host: str = "127.0.0.1", base_port: int = 0):
        positions = np.asarray(positions, dtype=float).reshape(-1, 3)
        self.drones = [
            EmulatedCrazyflie(p, host, base_port + i if base_port else 0, name=f"cf{i}")
            for i, p in enumerate(positions)
        ]
        self._selector = selectors.DefaultSelector()
        for d in self.drones:
            self._selector.register(d.sock, selectors.EVENT_READ, d)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, name="crazyflie-emulator", daemon=True)

    @property
    def uris(self) -> list[str]:
        return [d.uri for d in self.drones]

    def start(self) -> EmulatorSwarm:
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(timeout=5)
        for d in self.drones:
            with d.lock:
                d._close()
        self._selector.close()

    def __enter__(self) -> EmulatorSwarm:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    def _serve(self) -> None:
        while not self._stop.is_set():
            try:
                self._serve_once()
            except Exception:  # an emulator bug must not silence every drone: log it and go on
                log.exception("emulator step failed")
                time.sleep(TICK_S)

    def _serve_once(self) -> None:
        now = time.monotonic()
        wake = now + TICK_S
        for d in self.drones:
            due = d.firmware.next_log_due()
            if due is not None:
                wake = min(wake, due)
        for key, _ in self._selector.select(timeout=max(wake - now, 0.0)):
            self._receive(key.data)
        now = time.monotonic()
        for d in self.drones:
            with d.lock:
                if d.faults.link_dropped and d.sock is not None:
                    self._selector.unregister(d.sock)
                    d._close()
                d.physics.step(now)
                d._send(d.firmware.due_log_packets(now))

    def _receive(self, d: EmulatedCrazyflie) -> None:
        while True:  # drain the socket: replies go out before the next wait
            with d.lock:
                if d.sock is None:
                    return
                try:
                    datagram, addr = d.sock.recvfrom(64)
                except (BlockingIOError, InterruptedError):
                    return
                except OSError:
                    return
                now = time.monotonic()
                if d.faults.silent or d.faults.link_dropped:
                    continue
                d.client = addr
                pk = crtp.Packet.decode(datagram)
                if pk is not None:
                    d._send(d.firmware.handle(pk, now))
