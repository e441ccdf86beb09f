"""The downwash model reproduces the real Crazyflie sink of the Neural-Swarm swap flight."""

import numpy as np
import pytest

from windres.sim import calibration

DATA = calibration.default_data_dir()


@pytest.fixture(scope="module")
def report():
    return calibration.run_calibration(calibration.load_flight(DATA))


def test_flight_has_the_documented_geometry():
    f = calibration.load_flight(DATA)
    assert f.setpoint_z == pytest.approx(0.52, abs=0.01)
    assert len(f.crossings) == 4  # the upper drones pass over the lowest four times
    gaps = np.median(f.positions[:, 1:, 2], axis=0) - f.setpoint_z
    assert gaps[0] == pytest.approx(0.29, abs=0.02)


def test_measured_peak_is_the_documented_one(report):
    assert report.measured_peak == pytest.approx(0.13, abs=0.005)


def test_simulated_peak_sink_within_30_percent(report):
    assert report.peak_error < 0.30, report.lines()
    for measured, simulated in report.event_peaks:  # every crossing, not just the largest
        assert abs(simulated - measured) / measured < 0.30


def test_sink_shape_over_time_within_30_percent(report):
    assert report.shape_error < 0.30, report.lines()
    # the sink happens after the crossing, not before: the minima are within 0.6 s after it
    f = calibration.load_flight(DATA)
    for c in f.crossings:
        w = (report.times > c - 0.3) & (report.times < c + 1.2)
        t_meas = report.times[w][np.argmin(report.measured_sink[w])]
        t_sim = report.times[w][np.argmin(report.simulated_sink[w])]
        assert 0.0 < t_sim - c < 0.6
        assert abs(t_sim - t_meas) < 0.25


def test_without_wind_there_is_no_sink():
    from windres.sim import default_config

    rep = calibration.run_calibration(calibration.load_flight(DATA), default_config(wind=False))
    assert rep.simulated_peak < 0.01
