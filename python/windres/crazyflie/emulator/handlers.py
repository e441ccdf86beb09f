"""The emulated firmware: what each CRTP port answers, in the packet layouts cflib >= 0.1.32 sends
and expects (platform/link service, log and param TOCs v2, memory subsystem with a trajectory
memory, log blocks, param reads/writes, supervisor, high-level commander)."""

from __future__ import annotations

import errno
import math
import struct
import time
from dataclasses import dataclass, field

from windres.crazyflie import poly4d
from windres.crazyflie.emulator import crtp
from windres.crazyflie.emulator.faults import Faults
from windres.crazyflie.emulator.physics import DronePhysics
from windres.crazyflie.emulator.tocs import (
    LOG_TYPES,
    LOG_VARS,
    PARAM_TYPES,
    PARAM_VARS,
    log_toc_item,
    param_toc_item,
    toc_crc,
)

PROTOCOL_VERSION = 12  # >= 4: v2 TOCs; >= 12: supervisor port (what cflib 0.1.3x expects of current firmware)
MAGIC = b"Bitcraze Crazyflie"
MAX_LOG_BLOCKS = 16
MAX_LOG_BLOCK_BYTES = 26
TRAJECTORY_MEM_ID = 0
TRAJECTORY_MEM_TYPE = 0x12
HEALTHY_BATTERY_V = 4.1
ESTIMATOR_CONVERGENCE_S = 0.3  # after a Kalman reset the position variance is large for this long

# high-level commander command ids
HL_SET_GROUP_MASK, HL_STOP, HL_GO_TO, HL_START_TRAJECTORY, HL_DEFINE_TRAJECTORY = 0, 3, 4, 5, 6
HL_TAKEOFF_2, HL_LAND_2, HL_GO_TO_2, HL_START_TRAJECTORY_2 = 7, 8, 12, 13
# supervisor
SUP_GET_STATE, SUP_ARM, SUP_RECOVER, SUP_ESTOP = 0x0C, 0x01, 0x02, 0x03


@dataclass
class LogBlock:
    variables: list[tuple[int, int]]  # (fetch/storage type byte, index into LOG_VARS)
    period_s: float = 0.1
    running: bool = False
    next_due: float = 0.0


@dataclass
class Event:
    t: float  # monotonic arrival time of the packet that caused it
    kind: str
    details: dict = field(default_factory=dict)


class Firmware:
    """One emulated drone's firmware. `handle` returns the packets to send back."""

    def __init__(self, physics: DronePhysics, faults: Faults | None = None, clock=time.monotonic):
        self.physics = physics
        self.faults = faults or Faults()
        self.boot = clock()
        self.memory = bytearray(poly4d.MEMORY_BYTES)
        self.trajectories: dict[int, tuple[int, int, int]] = {}  # id -> (type, offset, n_pieces)
        self.params = {k: v.default for k, v in enumerate(PARAM_VARS)}
        self.log_blocks: dict[int, LogBlock] = {}
        self.group_mask = 0
        self.events: list[Event] = []
        self.received: list[tuple[float, crtp.Packet]] = []  # every packet but pings and setpoints
        self.n_pings = 0
        self.estimator_reset_at: float | None = None
        self.now = self.boot
        self._log_crc = toc_crc(LOG_VARS)
        self._param_crc = toc_crc(PARAM_VARS)
        self._ports = {
            crtp.LINKCTRL: self._linkctrl,
            crtp.PLATFORM: self._platform,
            crtp.LOGGING: self._logging,
            crtp.PARAM: self._param,
            crtp.MEM: self._mem,
            crtp.SETPOINT_HL: self._high_level,
            crtp.SUPERVISOR: self._supervisor,
            crtp.LOCALIZATION: self._localization,
        }

    # ---- entry points --------------------------------------------------------------------
    def handle(self, pk: crtp.Packet, now: float) -> list[crtp.Packet]:
        if pk.port == crtp.LINKCTRL and pk.channel == 0:
            self.n_pings += 1
        elif pk.port not in (crtp.COMMANDER, crtp.COMMANDER_GENERIC):
            self.received.append((now, pk))
        self.now = now
        self.physics.step(now)
        handler = self._ports.get(pk.port)
        if handler is None or not pk.data:
            return self._linkctrl(pk, now) if pk.port == crtp.LINKCTRL else []
        try:
            return handler(pk, now)
        except (struct.error, IndexError, KeyError, ValueError) as exc:  # malformed: a real drone ignores it too
            self._event(now, "malformed", port=pk.port, channel=pk.channel, data=pk.data.hex(), error=str(exc))
            return []

    def next_log_due(self) -> float | None:
        due = [b.next_due for b in self.log_blocks.values() if b.running]
        return min(due) if due else None

    def due_log_packets(self, now: float) -> list[crtp.Packet]:
        out = []
        values = None
        for block_id, b in self.log_blocks.items():
            if not b.running or now < b.next_due:
                continue
            if values is None:
                self.now = now
                self.physics.step(now)
                values = self._log_values()
            ts = int((now - self.boot) * 1000) & 0xFFFFFF
            payload = bytes([block_id]) + ts.to_bytes(3, "little")
            for fetch, idx in b.variables:
                payload += _pack_value(LOG_TYPES[fetch & 0x0F], values[idx])
            out.append(crtp.Packet(crtp.LOGGING, 2, payload))
            b.next_due = max(b.next_due + b.period_s, now - b.period_s)  # no burst after a stall
        return out

    # ---- state exposed through logging ---------------------------------------------------
    @property
    def battery_v(self) -> float:
        return HEALTHY_BATTERY_V if self.faults.battery_v is None else self.faults.battery_v

    def supervisor_bits(self) -> int:
        p = self.physics
        bits = int(not p.armed and not p.locked) << 0
        bits |= int(p.armed) << 1 | int(p.armed) << 3 | int(p.flying) << 4 | int(p.locked) << 6
        bits |= int(p.hl_active) << 8 | int(p.trajectory_finished) << 9
        return bits

    def _log_values(self) -> list[float]:
        p = self.physics
        resetting = self.estimator_reset_at is not None and self.now - self.estimator_reset_at < ESTIMATOR_CONVERGENCE_S
        var = 1.0 if resetting else 1e-4
        by_name = {
            "stateEstimate.x": p.position[0],
            "stateEstimate.y": p.position[1],
            "stateEstimate.z": p.position[2],
            "stateEstimate.vx": p.velocity[0],
            "stateEstimate.vy": p.velocity[1],
            "stateEstimate.vz": p.velocity[2],
            "stateEstimate.yaw": math.degrees(p.yaw),
            "kalman.varPX": var,
            "kalman.varPY": var,
            "kalman.varPZ": var,
            "pm.vbat": self.battery_v,
            "pm.state": 3 if self.battery_v < 3.2 else 0,
            "supervisor.info": self.supervisor_bits(),
        }
        return [by_name[v.full_name] for v in LOG_VARS]

    # ---- ports ---------------------------------------------------------------------------
    def _linkctrl(self, pk, now):
        if pk.channel == 0:  # echo (cflib's latency ping)
            return [pk]
        if pk.channel == 1:  # link service source: identifies a protocol-versioned firmware
            return [crtp.Packet(crtp.LINKCTRL, 1, MAGIC)]
        return [crtp.Packet(crtp.LINKCTRL, 3, b"")]  # null packet (scan probe)

    def _platform(self, pk, now):
        if pk.channel == 1 and pk.data[0] == 0:
            return [crtp.Packet(crtp.PLATFORM, 1, bytes([0, PROTOCOL_VERSION]))]
        if pk.channel == 0 and pk.data[0] == 1:  # legacy arming request
            self._arm(now, bool(pk.data[1]))
        return []

    def _logging(self, pk, now):
        d = pk.data
        cmd = d[0]
        if pk.channel == 0:
            return self._toc(crtp.LOGGING, cmd, d, len(LOG_VARS), self._log_crc, log_toc_item)
        if pk.channel != 1:
            return []

        def reply(block_id, err):
            return [crtp.Packet(crtp.LOGGING, 1, bytes([cmd, block_id, err]))]

        if cmd == 5:  # reset
            self.log_blocks.clear()
            return reply(0, 0)
        block_id = d[1]
        if cmd in (0, 1, 6, 7):  # create / append, v1 and v2
            v2 = cmd in (6, 7)
            step = 3 if v2 else 2
            variables = []
            for k in range(2, len(d) - step + 1, step):
                ident = d[k + 1] | (d[k + 2] << 8) if v2 else d[k + 1]
                if ident >= len(LOG_VARS):
                    return reply(block_id, errno.ENOENT)
                variables.append((d[k], ident))
            if cmd in (0, 6):
                if block_id in self.log_blocks:
                    return reply(block_id, errno.EEXIST)
                if len(self.log_blocks) >= MAX_LOG_BLOCKS:
                    return reply(block_id, errno.ENOMEM)
                block = LogBlock([])
            else:
                block = self.log_blocks.get(block_id)
                if block is None:
                    return reply(block_id, errno.ENOENT)
            size = sum(struct.calcsize(LOG_TYPES[f & 0x0F]) for f, _ in block.variables + variables)
            if size > MAX_LOG_BLOCK_BYTES:
                return reply(block_id, errno.E2BIG)
            block.variables += variables
            self.log_blocks[block_id] = block
            self._event(now, "log_block", id=block_id, variables=[LOG_VARS[i].full_name for _, i in block.variables])
            return reply(block_id, 0)
        block = self.log_blocks.get(block_id)
        if block is None:
            return reply(block_id, errno.ENOENT)
        if cmd == 3:  # start: period in 10 ms units
            block.period_s = max(d[2], 1) * 0.01
            block.running = True
            block.next_due = now
        elif cmd == 4:
            block.running = False
        elif cmd == 2:
            del self.log_blocks[block_id]
        return reply(block_id, 0)

    def _toc(self, port, cmd, d, count, crc, item):
        if cmd == 3:  # info v2: count (u16), crc (u32), max packets, max operations
            return [crtp.Packet(port, 0, struct.pack("<BHIBB", 3, count, crc, MAX_LOG_BLOCKS, 128))]
        if cmd == 2:  # item v2
            ident = d[1] | (d[2] << 8)
            return [crtp.Packet(port, 0, bytes([2]) + item(ident))] if ident < count else []
        if cmd == 1:  # info v1
            return [crtp.Packet(port, 0, struct.pack("<BBI", 1, min(count, 255), crc))]
        if cmd == 0 and d[1] < count:  # item v1: one-byte id
            return [crtp.Packet(port, 0, bytes([0, d[1]]) + item(d[1])[2:])]
        return []

    def _param(self, pk, now):
        d = pk.data
        if pk.channel == 0:
            return self._toc(crtp.PARAM, d[0], d, len(PARAM_VARS), self._param_crc, param_toc_item)
        if pk.channel in (1, 2):
            ident = d[0] | (d[1] << 8)
            if ident >= len(PARAM_VARS):
                return []
            var = PARAM_VARS[ident]
            fmt = PARAM_TYPES[var.type_id]
            if pk.channel == 2:
                if not var.read_only:
                    (value,) = struct.unpack(fmt, d[2 : 2 + struct.calcsize(fmt)])
                    self.params[ident] = value
                    self._event(now, "param", name=var.full_name, value=value)
                    if var.full_name == "kalman.resetEstimation" and value:
                        self.estimator_reset_at = now
                return [crtp.Packet(crtp.PARAM, 2, d[:2] + _pack_value(fmt, self.params[ident]))]
            return [crtp.Packet(crtp.PARAM, 1, d[:2] + b"\0" + _pack_value(fmt, self.params[ident]))]
        return []  # misc channel: set-by-name / persistence are not emulated

    def _mem(self, pk, now):
        d = pk.data
        if pk.channel == 0:
            if d[0] == 1:  # number of memories
                return [crtp.Packet(crtp.MEM, 0, bytes([1, 1]))]
            if d[0] == 2 and d[1] == TRAJECTORY_MEM_ID:
                info = struct.pack("<BBBI", 2, TRAJECTORY_MEM_ID, TRAJECTORY_MEM_TYPE, len(self.memory)) + bytes(8)
                return [crtp.Packet(crtp.MEM, 0, info)]
            return []
        mem_id, addr = struct.unpack_from("<BI", d)
        if pk.channel == 2:  # write
            chunk = d[5:]
            ok = mem_id == TRAJECTORY_MEM_ID and addr + len(chunk) <= len(self.memory)
            if ok:
                self.memory[addr : addr + len(chunk)] = chunk
            self._event(now, "mem_write", addr=addr, length=len(chunk), ok=ok)
            return [crtp.Packet(crtp.MEM, 2, struct.pack("<BIB", mem_id, addr, 0 if ok else errno.EIO))]
        if pk.channel == 1:  # read
            length = d[5]
            ok = mem_id == TRAJECTORY_MEM_ID and addr + length <= len(self.memory) and length <= 24
            body = bytes(self.memory[addr : addr + length]) if ok else b""
            return [crtp.Packet(crtp.MEM, 1, struct.pack("<BIB", mem_id, addr, 0 if ok else errno.EIO) + body)]
        return []

    def _high_level(self, pk, now):
        d = pk.data
        cmd = d[0]
        p = self.physics
        if cmd == HL_SET_GROUP_MASK:
            self.group_mask = d[1]
        elif cmd in (HL_TAKEOFF_2, HL_LAND_2):
            _, group, height, yaw, use_current, duration = struct.unpack("<BBff?f", d[:15])
            yaw_arg = None if use_current else yaw
            takeoff = cmd == HL_TAKEOFF_2
            at = p.position.tolist()
            ok = p.takeoff(now, height, yaw_arg, duration) if takeoff else p.land(now, height, yaw_arg, duration)
            self._event(now, "takeoff" if takeoff else "land", height=height, duration=duration, ok=ok, position=at)
        elif cmd == HL_STOP:
            p.stop()
            self._event(now, "stop")
        elif cmd in (HL_GO_TO, HL_GO_TO_2):
            if cmd == HL_GO_TO_2:
                _, group, relative, linear, x, y, z, yaw, duration = struct.unpack("<BBBBfffff", d[:24])
            else:
                _, group, relative, x, y, z, yaw, duration = struct.unpack("<BBBfffff", d[:23])
            at = p.position.tolist()
            ok = p.go_to(now, (x, y, z), yaw, duration, bool(relative))
            self._event(
                now, "go_to", target=[x, y, z], yaw=yaw, duration=duration, relative=bool(relative), ok=ok, position=at
            )
        elif cmd == HL_DEFINE_TRAJECTORY:
            _, traj_id, location, ttype, offset, n = struct.unpack("<BBBBIB", d[:10])
            self.trajectories[traj_id] = (ttype, offset, n)
            self._event(now, "define_trajectory", id=traj_id, type=ttype, offset=offset, n_pieces=n)
        elif cmd in (HL_START_TRAJECTORY, HL_START_TRAJECTORY_2):
            if cmd == HL_START_TRAJECTORY_2:
                _, group, relative, relative_yaw, reverse, traj_id, scale = struct.unpack("<BBBBBBf", d[:10])
            else:
                _, group, relative, reverse, traj_id, scale = struct.unpack("<BBBBBf", d[:9])
            pieces = self.trajectory_pieces(traj_id)
            at = p.position.tolist()
            ok = pieces is not None and p.start_trajectory(now, pieces, scale, bool(relative), bool(reverse))
            self._event(
                now,
                "start_trajectory",
                id=traj_id,
                time_scale=scale,
                relative=bool(relative),
                reversed=bool(reverse),
                ok=ok,
                position=at,
            )
        return []

    def trajectory_pieces(self, traj_id: int):
        """The pieces of a defined Poly4D trajectory, decoded from the trajectory memory."""
        if traj_id not in self.trajectories:
            return None
        ttype, offset, n = self.trajectories[traj_id]
        if ttype != 0 or offset + n * poly4d.PIECE_BYTES > len(self.memory):
            return None  # compressed trajectories are not emulated
        return poly4d.unpack_pieces(bytes(self.memory), offset, n)

    def _supervisor(self, pk, now):
        d = pk.data
        cmd = d[0]
        if pk.channel == 0 and cmd == SUP_GET_STATE:
            return [crtp.Packet(crtp.SUPERVISOR, 0, struct.pack("<BH", 0x80 | cmd, self.supervisor_bits()))]
        if pk.channel != 1:
            return []
        if cmd == SUP_ARM:
            ok = self._arm(now, bool(d[1]))
            return [crtp.Packet(crtp.SUPERVISOR, 1, bytes([0x80 | cmd, int(ok), int(self.physics.armed)]))]
        if cmd == SUP_RECOVER:
            return [crtp.Packet(crtp.SUPERVISOR, 1, bytes([0x80 | cmd, 1, 1]))]
        if cmd == SUP_ESTOP:
            self.physics.emergency_stop()
            self._event(now, "emergency_stop")
        return []

    def _localization(self, pk, now):
        if pk.channel == 1 and pk.data[0] == 3:  # legacy emergency stop
            self.physics.emergency_stop()
            self._event(now, "emergency_stop")
        return []

    def _arm(self, now, on: bool) -> bool:
        ok = self.physics.arm(on)
        self._event(now, "arm" if on else "disarm", ok=ok)
        return ok

    def _event(self, now, kind, **details):
        self.events.append(Event(now, kind, details))


def _pack_value(fmt: str, value) -> bytes:
    if fmt[-1] in "fde":
        return struct.pack(fmt, float(value))
    return struct.pack(fmt, int(round(value)))
