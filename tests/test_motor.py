"""The wheel drive model (omniwheel.sim.motor) against the paper's measured runs
and against closed forms."""

import math

import pytest

from omniwheel.sim.motor import PAPER_OPEN_LOOP, RPM, Encoder, fitted_drive, rise_time, step_response


def test_the_open_loop_speeds_and_rise_are_the_papers():
    d = fitted_drive()
    for duty, rpm in PAPER_OPEN_LOOP:
        run = step_response(d, duty=duty)
        # three points, two parameters: the paper's "approximately 45, 30 and 15 rpm" within 2 rpm
        assert run.rpm[-1] == pytest.approx(rpm, abs=2.0)
        assert run.rpm[-1] == pytest.approx(d.steady_rpm(duty), abs=0.05)  # the simulation settles on the closed form
        # 80 % in 0.1 s (Fig. 18), to the 10 ms of the loop
        assert rise_time(run.t, run.rpm) == pytest.approx(0.1, abs=0.011)
    # a dead zone: the gearbox's friction takes some duty before the wheel turns
    assert d.steady_rpm(3.0) == 0.0


def test_the_pi_loop_reaches_80_percent_in_about_a_second_without_spinning():
    """Not fitted: the paper's KP, KI and 1.42 %/rpm on the fitted motor give its
    closed-loop behaviour (Fig. 21: 80 % of the speed in more than 1 s; a first-order
    reading of the loop gives t80 = ln 5 / (KI 1.42 %/rpm x the motor's rpm per %))."""
    d = fitted_drive()
    gain = d.free_speed / RPM / 100  # rpm per % of duty
    by_hand = math.log(5) / (1.50 * 1.42 * gain)
    for target in (44.0, 29.0, 15.0):  # the paper's Figs. 22-24
        run = step_response(d, target_rpm=target, seconds=6.0)
        assert run.rpm[-1] == pytest.approx(target, abs=0.5)
        assert 0.75 <= rise_time(run.t, run.rpm) <= 1.2
        assert rise_time(run.t, run.rpm) == pytest.approx(by_hand, rel=0.15)
        assert run.duty.max() <= 95.0 and not run.spun


def test_a_hard_open_loop_start_asks_more_than_the_floor_takes():
    d = fitted_drive()
    # mu N r: a third of 35 kg at friction 1 on a 150 mm wheel
    assert d.traction_torque == pytest.approx(35 / 3 * 9.81 * 0.150)
    assert d.torque(62.0, 0.0) > d.traction_torque and step_response(d, duty=62.0).spun
    assert d.torque(25.0, 0.0) < d.traction_torque and not step_response(d, duty=25.0).spun


def test_the_encoder_counts_129_pulses_a_turn_and_reads_a_steady_speed_exactly():
    enc = Encoder()
    assert enc.pulses_per_wheel_turn == 129
    w = 30 * RPM
    for k in range(1, 2000):
        t = k * 1e-4
        enc.update(w * t, t)
    # from the time between pulses, quantised to the 0.1 ms steps it was sampled at
    assert enc.speed == pytest.approx(w, rel=0.03)
