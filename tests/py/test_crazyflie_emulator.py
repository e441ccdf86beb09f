"""The CRTP emulator against the real cflib stack (UDP link on 127.0.0.1). Each test runs under a
watchdog: a hang raises instead of blocking the suite."""

from __future__ import annotations

import signal
import socket
import threading
import time

import numpy as np
import pytest

pytest.importorskip("cflib")

import cflib.crtp  # noqa: E402
from cflib.crazyflie import Crazyflie  # noqa: E402
from cflib.crazyflie.log import LogConfig  # noqa: E402
from cflib.crazyflie.mem import MemoryElement, Poly4D  # noqa: E402
from cflib.crazyflie.syncCrazyflie import SyncCrazyflie  # noqa: E402
from cflib.crtp.crtpstack import CRTPPacket  # noqa: E402

from windres.crazyflie import poly4d  # noqa: E402
from windres.crazyflie.emulator import EmulatorSwarm, crtp  # noqa: E402
from windres.crazyflie.emulator.physics import DronePhysics  # noqa: E402
from windres.timed_plan import Piece  # noqa: E402

cflib.crtp.init_drivers()


@pytest.fixture(autouse=True)
def watchdog():
    """Fail a test that runs over 30 s (SIGALRM interrupts the blocking wait in the main thread)."""

    def expired(signum, frame):
        raise TimeoutError("watchdog: test took over 30 s")

    old = signal.signal(signal.SIGALRM, expired)
    signal.alarm(30)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, old)


@pytest.fixture
def emu():
    with EmulatorSwarm([[0.5, -0.5, 0.0]]) as sw:
        yield sw


def _when(pred, timeout=5.0, what="condition"):
    deadline = time.monotonic() + timeout
    while not pred():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.01)


def _connect(uri, cache=None):
    scf = SyncCrazyflie(uri, cf=Crazyflie(rw_cache=cache))
    opener = threading.Thread(target=scf.open_link, daemon=True)  # cflib's open_link has no timeout
    opener.start()
    opener.join(10)
    assert scf.is_link_open(), "cflib did not connect to the emulator"
    return scf


def test_header_codec_matches_cflib():
    for port in (0, 2, 4, 5, 8, 9, 13, 15):
        for ch in range(4):
            pk = CRTPPacket()
            pk.set_header(port, ch)
            assert crtp.header(port, ch) == pk.header
            dec = crtp.Packet.decode(bytes([pk.header, 1, 2]))
            assert (dec.port, dec.channel, dec.data) == (port, ch, b"\x01\x02")
    with pytest.raises(ValueError):
        crtp.Packet(5, 1, bytes(31)).encode()


def test_cflib_connects_reads_tocs_params_and_uses_the_cache(emu, tmp_path):
    scf = _connect(emu.uris[0], str(tmp_path))
    try:
        cf = scf.cf
        scf.wait_for_params()
        assert cf.platform.get_protocol_version() == 12
        assert cf.log.toc.get_element_by_complete_name("stateEstimate.x").ctype == "float"
        assert cf.log.toc.get_element_by_complete_name("supervisor.info").ctype == "uint16_t"
        assert float(cf.param.get_value("pm.lowVoltage")) == pytest.approx(3.2)
        assert int(cf.param.get_value("firmware.revision0")) == 0x57494E44
        cf.param.set_value("kalman.resetEstimation", "1")
        _when(lambda: emu.drones[0].events("param"), what="param write")
        assert emu.drones[0].events("param")[0].details == {"name": "kalman.resetEstimation", "value": 1}
        assert emu.drones[0].firmware.estimator_reset_at is not None  # variance is large until it converges
        with pytest.raises(AttributeError, match="read-only"):
            cf.param.set_value("firmware.revision0", "1")
        mems = cf.mem.get_mems(MemoryElement.TYPE_TRAJ)
        assert len(mems) == 1 and mems[0].size == poly4d.MEMORY_BYTES
    finally:
        scf.close_link()
    assert len(list(tmp_path.glob("*.json"))) == 2  # log and param TOCs cached by CRC

    def n_items():
        received = emu.drones[0].firmware.received
        return sum(1 for _, p in received if p.port in (2, 5) and p.channel == 0 and p.data[0] == 2)

    before = n_items()
    scf = _connect(emu.uris[0], str(tmp_path))
    scf.close_link()
    assert n_items() == before  # the second connection read no TOC item


def test_log_blocks_stream_the_simulated_state(emu):
    scf = _connect(emu.uris[0])
    try:
        samples = []
        lc = LogConfig("t", 20)
        for name in ("stateEstimate.x", "stateEstimate.y", "stateEstimate.z", "pm.vbat"):
            lc.add_variable(name, "float")
        lc.add_variable("kalman.varPX", "FP16")
        lc.add_variable("supervisor.info", "uint16_t")
        scf.cf.log.add_config(lc)
        lc.data_received_cb.add_callback(lambda ts, data, conf: samples.append(data))
        lc.start()
        _when(lambda: len(samples) >= 3, what="log data")
        s = samples[-1]
        assert (s["stateEstimate.x"], s["stateEstimate.y"], s["stateEstimate.z"]) == pytest.approx((0.5, -0.5, 0.0))
        assert s["pm.vbat"] == pytest.approx(4.1) and s["kalman.varPX"] == pytest.approx(1e-4, rel=0.01)
        assert s["supervisor.info"] & 1  # can be armed
        emu.drones[0].set_battery(3.0)
        _when(lambda: samples[-1]["pm.vbat"] == pytest.approx(3.0), what="low battery reported")
        e = next(e for e in emu.drones[0].events("log_block"))
        assert e.details["variables"][-1] == "supervisor.info"
    finally:
        scf.close_link()


def test_trajectory_upload_and_high_level_flight(emu):
    scf = _connect(emu.uris[0])
    d = emu.drones[0]
    try:
        cf = scf.cf
        c = np.zeros((4, 8))
        c[0, :2] = [0.5, 1.0]  # x = 0.5 + t
        c[1, 0] = -0.5
        c[2, 0] = 0.4
        pieces = [Piece(0.4, c), Piece(0.2, np.vstack([[0.9] + [0] * 7, [-0.5] + [0] * 7, [0.4] + [0] * 7, [0] * 8]))]
        mem = cf.mem.get_mems(MemoryElement.TYPE_TRAJ)[0]
        mem.trajectory = [
            Poly4D(p.duration, *(Poly4D.Poly(list(map(float, p.coeffs[a]))) for a in range(4))) for p in pieces
        ]
        assert mem.write_data_sync()
        # cflib's packing and ours agree byte for byte, and the emulator stored exactly that
        assert d.memory()[:264] == b"".join(p.pack() for p in mem.trajectory) == poly4d.pack_pieces(pieces)
        hl = cf.high_level_commander
        hl.define_trajectory(1, 0, 2)
        hl.takeoff(0.4, 0.3)  # not armed: the motors stay off
        time.sleep(0.4)
        assert d.position()[2] == 0.0 and not d.events("takeoff")[0].details["ok"]
        cf.supervisor.send_arming_request(True)
        _when(lambda: cf.supervisor.is_armed, what="armed")
        hl.takeoff(0.4, 0.3)
        _when(lambda: abs(d.position()[2] - 0.4) < 1e-6, what="takeoff")
        hl.start_trajectory(1)
        _when(lambda: d.physics.trajectory_finished, what="trajectory end")
        np.testing.assert_allclose(d.position(), [0.9, -0.5, 0.4], atol=1e-6)
        hl.go_to(1.0, 0.0, 0.5, 0.0, 0.3)
        _when(lambda: np.allclose(d.position(), [1.0, 0.0, 0.5], atol=1e-6), what="go_to")
        hl.land(0.0, 0.3)
        _when(lambda: not d.physics.flying, what="landed")
        np.testing.assert_allclose(d.position(), [1.0, 0.0, 0.0], atol=1e-6)
        kinds = [e.kind for e in d.events() if e.kind != "mem_write"]
        assert kinds == ["define_trajectory", "takeoff", "arm", "takeoff", "start_trajectory", "go_to", "land"]
    finally:
        scf.close_link()


def test_dropped_link_is_reported_by_cflib(emu):
    scf = _connect(emu.uris[0])
    lost = threading.Event()
    scf.cf.connection_lost.add_callback(lambda uri, msg: lost.set())
    emu.drones[0].drop_link()
    assert lost.wait(5), "cflib never noticed the dropped link"
    scf.close_link()


def test_silent_drone_stops_all_traffic(emu):
    scf = _connect(emu.uris[0])
    try:
        samples = []
        lc = LogConfig("t", 20)
        lc.add_variable("stateEstimate.x", "float")
        scf.cf.log.add_config(lc)
        lc.data_received_cb.add_callback(lambda ts, data, conf: samples.append(time.monotonic()))
        lc.start()
        _when(lambda: len(samples) >= 2, what="log data")
        emu.drones[0].stop_answering()
        time.sleep(0.1)
        n = len(samples)
        time.sleep(0.3)
        assert len(samples) == n
        emu.drones[0].stop_answering(False)
        _when(lambda: len(samples) > n, what="log data to resume")
    finally:
        scf.close_link()


def test_null_packet_probe_is_answered(emu):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.settimeout(2)
    s.sendto(b"\xff", (emu.drones[0].host, emu.drones[0].port))
    assert s.recv(64)[0] == 0xFF
    s.close()


def test_physics_land_turns_motors_off_and_emergency_stop_locks():
    p = DronePhysics([0, 0, 0])
    assert not p.takeoff(0.0, 1.0, None, 1.0)  # unarmed
    p.arm(True)
    assert p.takeoff(0.0, 1.0, None, 1.0)
    p.step(0.5)
    assert 0.0 < p.position[2] < 1.0 and p.velocity[2] > 0
    p.step(1.0)
    assert p.position[2] == pytest.approx(1.0)
    assert p.land(1.0, 0.0, None, 1.0)
    p.step(2.0)
    assert not p.flying and p.position[2] == 0.0
    p.takeoff(2.0, 1.0, None, 1.0)
    p.emergency_stop()
    assert p.locked and not p.armed and p.position[2] == 0.0 and not p.arm(True)


def test_windres_emulate_serves_n_drones(tmp_path):
    import os
    import random
    import subprocess
    import sys

    import windres.crazyflie
    from windres.crazyflie.swarm_file import load_swarm

    root = os.path.dirname(os.path.dirname(os.path.abspath(windres.crazyflie.__file__)))
    env = {**os.environ, "PYTHONPATH": os.path.dirname(root) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    base = random.randint(30000, 60000)
    swarm_file, record = tmp_path / "swarm.yaml", tmp_path / "record.json"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-X",
            "faulthandler",
            "-c",
            "import sys; from windres.cli import main; sys.exit(main(sys.argv[1:]))",
            "emulate",
            "--drones",
            "3",
            "--base-port",
            str(base),
            "--swarm-out",
            str(swarm_file),
            "--duration",
            "4",
            "--record",
            str(record),
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        _when(lambda: swarm_file.exists() or proc.poll() is not None, 15, "swarm file")
        uris = load_swarm(swarm_file).uris
        assert uris == {i: f"udp://127.0.0.1:{base + i}" for i in range(3)}
        scf = _connect(uris[2])
        scf.cf.supervisor.send_arming_request(True)
        _when(lambda: scf.cf.supervisor.is_armed, what="armed")
        scf.close_link()
        out, err = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 0, err
    assert "drone 2: udp://127.0.0.1:" in out
    import json

    drones = json.loads(record.read_text())["drones"]
    assert [e["kind"] for e in drones[2]["events"]] == ["arm"] and drones[0]["events"] == []
    assert drones[1]["position"] == [0.5, 0.0, 0.0]


def test_malformed_packets_are_ignored_and_recorded(emu):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.settimeout(2)
    addr = (emu.drones[0].host, emu.drones[0].port)
    for junk in (
        bytes([crtp.header(crtp.SETPOINT_HL, 0), 7, 0]),  # truncated takeoff
        bytes([crtp.header(crtp.MEM, 2), 0]),  # write without an address
        bytes([crtp.header(crtp.PARAM, 2), 0xFF, 0xFF, 1]),
    ):  # unknown param id
        s.sendto(junk, addr)
    s.sendto(bytes([crtp.header(crtp.LINKCTRL, 0), 42]), addr)
    assert s.recv(64) == bytes([crtp.header(crtp.LINKCTRL, 0), 42])  # still answering
    s.close()
    assert len(emu.drones[0].events("malformed")) == 2 and emu.drones[0].position()[2] == 0.0
