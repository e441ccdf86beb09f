"""The log and param tables (TOCs) the emulated firmware exposes, with the type codes cflib's
LogTocElement / ParamTocElement decode. Names are those of the real Crazyflie firmware, so a
program written against a real drone finds the same variables here."""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass

# Log variable type codes -> struct format
LOG_TYPES = {1: "<B", 2: "<H", 3: "<I", 4: "<b", 5: "<h", 6: "<i", 7: "<f", 8: "<e"}
LOG_UINT8, LOG_UINT16, LOG_FLOAT = 1, 2, 7

# Param type codes (low nibble of the metadata byte) -> struct format
PARAM_TYPES = {0x08: "<B", 0x09: "<H", 0x0A: "<I", 0x00: "<b", 0x01: "<h", 0x02: "<i", 0x06: "<f"}
PARAM_UINT8, PARAM_UINT32, PARAM_FLOAT = 0x08, 0x0A, 0x06
PARAM_READ_ONLY = 0x40


@dataclass(frozen=True)
class LogVar:
    group: str
    name: str
    type_id: int

    @property
    def full_name(self) -> str:
        return f"{self.group}.{self.name}"


@dataclass(frozen=True)
class ParamVar:
    group: str
    name: str
    type_id: int
    default: float
    read_only: bool = False

    @property
    def full_name(self) -> str:
        return f"{self.group}.{self.name}"


LOG_VARS: tuple[LogVar, ...] = (
    LogVar("stateEstimate", "x", LOG_FLOAT),
    LogVar("stateEstimate", "y", LOG_FLOAT),
    LogVar("stateEstimate", "z", LOG_FLOAT),
    LogVar("stateEstimate", "vx", LOG_FLOAT),
    LogVar("stateEstimate", "vy", LOG_FLOAT),
    LogVar("stateEstimate", "vz", LOG_FLOAT),
    LogVar("stateEstimate", "yaw", LOG_FLOAT),
    LogVar("kalman", "varPX", LOG_FLOAT),
    LogVar("kalman", "varPY", LOG_FLOAT),
    LogVar("kalman", "varPZ", LOG_FLOAT),
    LogVar("pm", "vbat", LOG_FLOAT),
    LogVar("pm", "state", LOG_UINT8),
    LogVar("supervisor", "info", LOG_UINT16),
)

PARAM_VARS: tuple[ParamVar, ...] = (
    ParamVar("commander", "enHighLevel", PARAM_UINT8, 1),
    ParamVar("stabilizer", "estimator", PARAM_UINT8, 2),
    ParamVar("kalman", "resetEstimation", PARAM_UINT8, 0),
    ParamVar("pm", "lowVoltage", PARAM_FLOAT, 3.2),
    ParamVar("firmware", "revision0", PARAM_UINT32, 0x57494E44, read_only=True),
)


def toc_crc(entries) -> int:
    """A CRC over the table layout, so cflib's TOC cache (keyed by CRC) changes when the table does."""
    text = ";".join(f"{e.group}.{e.name}:{e.type_id}:{int(getattr(e, 'read_only', False))}" for e in entries)
    return zlib.crc32(text.encode()) & 0xFFFFFFFF


def log_toc_item(ident: int) -> bytes:
    """V2 TOC item payload after the command byte: id (u16), type, group NUL name NUL."""
    v = LOG_VARS[ident]
    return struct.pack("<HB", ident, v.type_id) + v.group.encode() + b"\0" + v.name.encode() + b"\0"


def param_toc_item(ident: int) -> bytes:
    v = PARAM_VARS[ident]
    meta = v.type_id | (PARAM_READ_ONLY if v.read_only else 0)
    return struct.pack("<HB", ident, meta) + v.group.encode() + b"\0" + v.name.encode() + b"\0"
