"""CRTP packet codec for the UDP link (cflib >= 0.1.32): one datagram is one CRTP packet, byte 0
is the header (port in bits 7..4, two legacy bits 3..2 set, channel in bits 1..0), then 0..30
payload bytes. No checksum, no extra framing."""

from __future__ import annotations

from dataclasses import dataclass

MAX_PAYLOAD = 30

# Ports (the firmware's crtp.h numbering)
CONSOLE = 0x0
PARAM = 0x2
COMMANDER = 0x3
MEM = 0x4
LOGGING = 0x5
LOCALIZATION = 0x6
COMMANDER_GENERIC = 0x7
SETPOINT_HL = 0x8
SUPERVISOR = 0x9
PLATFORM = 0xD
LINKCTRL = 0xF


@dataclass(frozen=True)
class Packet:
    port: int
    channel: int
    data: bytes

    def encode(self) -> bytes:
        if len(self.data) > MAX_PAYLOAD:
            raise ValueError(f"CRTP payload of {len(self.data)} bytes exceeds {MAX_PAYLOAD}")
        return bytes([header(self.port, self.channel)]) + bytes(self.data)

    @staticmethod
    def decode(datagram: bytes) -> Packet | None:
        if not datagram:
            return None
        h = datagram[0]
        return Packet((h >> 4) & 0x0F, h & 0x03, bytes(datagram[1:]))


def header(port: int, channel: int) -> int:
    return ((port & 0x0F) << 4) | 0x0C | (channel & 0x03)
