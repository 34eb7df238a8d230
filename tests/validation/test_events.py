"""Discrete road events, time histories and ISO 2631-1 shock measures.

Sources: the quarter car over a half-sine bump integrated by scipy's solve_ivp from its
equations of motion written here (the analytic road, the power-law damper of eq. 5 by hand);
closed forms of VDV and the running RMS for sine signals (ISO 2631-1:1997 clauses 6.3.1-6.3.2);
the definitions of the reported RMS values applied to the saved series.
"""

import numpy as np
import pytest
from conftest import CONFIGS
from scipy.integrate import solve_ivp

import ridecli
from ridecli.comfort import maximum_transient_vibration_value, running_rms, vibration_dose_value
from ridecli.events import EventRoad, event_elevation
from ridecli.histories import named_histories
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch

#: The quarter car's data (configs/quarter-car.yaml), written out for the reference equations.
BODY, WHEEL = 2000.0, 303.5  # [kg]
SPRING, TYRE = 205000.0, 900000.0  # [N/m]
C1, C2, C3, BLEED = 18.27, 1.487, 0.5996, 1e-3  # eq. (5) in N and mm/s; bleed [m/s]
GRAVITY = 9.81

HEIGHT, LENGTH, START = 0.03, 0.6, 5.0  # the bump [m]
SPEED = 36 / 3.6  # [m/s]


def damper_force(velocity):
    """Eq. (5), F = c1 (1 + c2 sgn v) |v|^c3 with v in mm/s (c2 > 1: the sign comes from
    1 + c2 sgn v), continued linearly in |v| below the bleed velocity [N]."""
    speed, bleed = abs(velocity) * 1e3, BLEED * 1e3
    gain = C1 * (1 + C2 * np.sign(velocity))
    return gain * speed**C3 if speed >= bleed else gain * bleed ** (C3 - 1) * speed


def road(t):
    """The half-sine bump under the wheel at time t [m]."""
    return HEIGHT * np.sin(np.pi * (SPEED * t - START) / LENGTH) if (
        START <= SPEED * t <= START + LENGTH) else 0.0


def right_hand_side(t, y):
    """Body and wheel heave from static equilibrium: link extension d = upper - lower,
    tension T = k d + F(d'), acting down on the upper body and up on the lower one."""
    body, wheel, body_rate, wheel_rate = y
    suspension = SPRING * (body - wheel) + damper_force(body_rate - wheel_rate)
    tyre = TYRE * (wheel - road(t))
    return [body_rate, wheel_rate, -suspension / BODY, (suspension - tyre) / WHEEL]


def reference(times):
    """solve_ivp (RK45, rtol 1e-10) in three pieces: before, on and after the bump, so that
    no step straddles the road's kinks."""
    kinks = [START / SPEED, (START + LENGTH) / SPEED]
    edges = [0.0, *kinks, times[-1]]
    state, pieces = np.zeros(4), []
    for begin, end in zip(edges[:-1], edges[1:], strict=True):
        last = end == times[-1]
        inside = times[(times >= begin) & ((times <= end) if last else (times < end))]
        solution = solve_ivp(right_hand_side, (begin, end), state, rtol=1e-10, atol=1e-13,
                             t_eval=np.unique(np.append(inside, end)), max_step=1e-3)
        pieces.append(solution.y[:, : inside.size])
        state = solution.y[:, -1]
    return np.concatenate(pieces, axis=1)


@pytest.mark.parametrize(("time_step", "dx", "tolerance"), [(1e-3, 0.01, 1e-3),
                                                         (2.5e-4, 0.001, 2e-4)])
def test_quarter_car_over_a_half_sine_bump_matches_solve_ivp(quarter_car, time_step, dx,
                                                             tolerance):
    """The kernel's histories (RK4, the road interpolated linearly between samples) against
    solve_ivp of the equations above, as the largest difference anywhere relative to each
    series' peak. At the defaults (1 ms, 1 cm) the road's interpolation dominates: the chords
    of the sine lower it by up to h (pi dx / L)^2 / 8 = 1.4e-4 h, and the wheel sees the
    chord's slope; measured 2.3e-4 to 3.1e-4 of the peak, tolerance 1e-3. At 0.25 ms and
    1 mm both errors shrink (RK4 by 4^4, the chords by 100): measured 7.5e-6 to 8.2e-6 for
    the motions and the tyre force, 6.0e-5 for the acceleration (the damper force, whose
    slope jumps at the bleed velocity, 45 kN s/m inside it: no fixed step passes that kink
    at fourth order); tolerance 2e-4, five times below the default's, so the agreement
    converges to the independent solution rather than sitting on a shared bias. A sign
    error, a wrong stiffness or damper unit moves them by 1e-1 or more (the first draft of
    this test had the damper's sign wrong: 0.34)."""
    duration = 1.5
    settings = time_solver.TimeSettings(duration, 0.0, time_step)
    batch = build_batch([quarter_car], [SPEED], "nonlinear")
    bump = EventRoad("bump", HEIGHT, LENGTH, START)  # one contact: no lead
    length = time_solver.required_length(batch, settings)
    profile = bump.generate(length, dx, np.random.default_rng(0))
    result = time_solver.simulate(batch, profile, dx, np.zeros(1, int), settings,
                                  histories=True)
    series, units, static = named_histories(batch, result)
    times = np.arange(settings.steps) * settings.time_step
    body, wheel, body_rate, wheel_rate = reference(times)
    suspension = SPRING * (body - wheel) + np.array(
        [damper_force(v) for v in body_rate - wheel_rate])
    expected = {
        "body_z": body, "wheel_z": wheel, "seat_acceleration": -suspension / BODY,
        "suspension_deflection_front": body - wheel,
        "tyre_force_front": static["tyre_force_front"] - TYRE * (
            wheel - np.array([road(t) for t in times])),
    }
    assert static["tyre_force_front"] == pytest.approx((BODY + WHEEL) * GRAVITY, rel=1e-12)
    assert units["tyre_force_front"] == "N" and units["body_z"] == "m"
    for key, value in expected.items():
        peak = np.max(np.abs(value - static.get(key, 0.0)))
        assert np.max(np.abs(series[key][0] - value)) < tolerance * peak, key
    assert np.max(series["road_front"][0]) == pytest.approx(HEIGHT, rel=1e-3)  # sampled crest


def test_event_shapes():
    """Each shape by its definition: the half sine and the 1 - cos bump peak at mid-length,
    the pothole is a flat hole, the step a ramp that stays."""
    x = np.array([-0.1, 0.0, 0.25, 0.5, 0.75, 1.0, 1.5])
    assert np.allclose(event_elevation("bump", 0.1, 1.0, x),
                       [0, 0, 0.1 * np.sin(np.pi / 4), 0.1, 0.1 * np.sin(np.pi / 4), 0, 0],
                       atol=1e-15)
    assert np.allclose(event_elevation("cosine", 0.1, 1.0, x), [0, 0, 0.05, 0.1, 0.05, 0, 0],
                       atol=1e-15)
    assert np.allclose(event_elevation("pothole", 0.1, 1.0, x),
                       [0, -0.1, -0.1, -0.1, -0.1, -0.1, 0])
    assert np.allclose(event_elevation("step", -0.1, 1.0, x),
                       [0, 0, -0.025, -0.05, -0.075, -0.1, -0.1])


def test_event_is_placed_ahead_of_the_trailing_contact_and_adds_to_its_base(truck):
    """The profile starts under the trailing contact: the front one, ``lead`` ahead, meets
    the event after ``start`` metres; a base road is added sample by sample."""
    from dataclasses import replace

    wheels = [link.lower.x for link in truck.links if link.lower.on_road]
    lead = EventRoad("bump", 0.1, 1.0, 3.0).placed(truck).lead
    assert lead == pytest.approx(max(wheels) - min(wheels))  # the wheelbase
    flat = replace(EventRoad("cosine", 0.1, 1.0, 3.0), lead=2.0)
    profile = flat.generate(10.0, 0.5, np.random.default_rng(0))[0]
    assert np.flatnonzero(profile)[[0, -1]].tolist() == [11, 11]  # only s = 5.5 m inside
    assert profile[11] == pytest.approx(0.1)
    base = ridecli.load_road({"class": "C"})
    from ridecli import config as configuration

    random = configuration.to_road(base)
    on_base = replace(EventRoad("cosine", 0.1, 1.0, 3.0, random), lead=2.0)
    together = on_base.generate(10.0, 0.5, np.random.default_rng(4))[0]
    alone = random.generate(10.0, 0.5, np.random.default_rng(4))[0]
    assert np.array_equal(together - alone, profile)


def test_vdv_and_running_rms_of_sines():
    """ISO 2631-1 clause 6.3.2: VDV = (integral a^4 dt)^(1/4) = (3/8)^(1/4) A T^(1/4) for a
    sine over whole cycles; clause 6.3.1: the 1 s running RMS of a sine of whole cycles per
    second is A / sqrt(2) everywhere, so MTVV = A / sqrt(2). The sums of sin^2 and sin^4 over
    whole periods of 4+ samples are exactly N/2 and 3N/8: only rounding, 1e-12."""
    rate, amplitude, seconds = 1000.0, 1.7, 10.0
    t = np.arange(int(seconds * rate)) / rate
    sine = amplitude * np.sin(2 * np.pi * 2.0 * t)
    assert vibration_dose_value(sine, rate) == pytest.approx(
        (3 / 8) ** 0.25 * amplitude * seconds**0.25, rel=1e-12)
    running = running_rms(sine, rate)
    assert running.shape == (t.size - 999,)
    assert np.allclose(running, amplitude / np.sqrt(2), rtol=1e-12)
    # a burst of 0.5 s (one whole cycle) in 10 s of rest: MTVV = A sqrt(0.25 / 1 s) = A / 2
    burst = np.where((t >= 4.0) & (t < 4.5), amplitude * np.sin(2 * np.pi * 2.0 * t), 0.0)
    assert maximum_transient_vibration_value(burst, rate) == pytest.approx(amplitude / 2,
                                                                           rel=1e-12)


def test_saved_series_give_the_reported_values():
    """The RMS (and mean) of the saved series are simulate's rows, per realisation then
    averaged over the two roads (a bump on a class C road); the shock section's MTVV is the
    largest 1 s mean square of the saved Wk series, computed here by a convolution, and
    lift-off is the share of samples with a tyre pulling. Exact up to rounding: 1e-9."""
    result = ridecli.simulate(
        vehicle=CONFIGS / "quarter-car.yaml",
        road={"method": "event", "event": {"shape": "bump", "height": 0.04, "length": 0.4,
                                           "start": 20.0}, "base": {"class": "C"}},
        speeds=[40], duration=4, transient=1, realisations=2, histories=True)
    columns, units = result.histories.columns()
    assert units["time"] == "s" and units["seat_acceleration_wk"] == "m/s^2"
    row = result.rows[0]
    static = {record["key"]: record["static_value"] for record in result.to_dict()[
        "history_series"] if record["static_value"] is not None}

    def per_road(key, function):
        return np.mean([function(columns[key][columns["realisation"] == r]) for r in (0, 1)])

    def rms(values):
        return np.sqrt(np.mean(values**2))

    checks = {
        "seat_rms": ("seat_acceleration", rms),
        "aw_seat_wk": ("seat_acceleration_wk", rms),
        "sws_front": ("suspension_deflection_front", lambda v: 1e3 * rms(v)),
        "sws_front_mean": ("suspension_deflection_front", lambda v: 1e3 * np.mean(v)),
        "vdv": ("seat_acceleration_wk", lambda v: (np.sum(v**4) / 1000.0) ** 0.25),
        "dtl_front": ("tyre_force_front",
                      lambda v: rms(v - static["tyre_force_front"]) / static["tyre_force_front"]),
        "lift_off": ("tyre_force_front", lambda v: np.mean(v < 0.0)),
    }
    for name, (key, function) in checks.items():
        assert per_road(key, function) == pytest.approx(row[name], rel=1e-9, abs=1e-15), name
    for shock in result.shocks:
        weighted = columns["seat_acceleration_wk"][columns["realisation"] == shock[
            "realisation"]]
        mean_square = np.convolve(weighted**2, np.ones(1000) / 1000.0, mode="valid")
        assert shock["mtvv"] == pytest.approx(np.sqrt(mean_square.max()), rel=1e-9)
        assert shock["mtvv_ratio"] == pytest.approx(shock["mtvv"] / shock["aw_seat_wk"])
        assert shock["mtvv_ratio_exceeded"] == (shock["mtvv_ratio"] > 1.5)
        assert shock["vdv_ratio"] == pytest.approx(shock["vdv"] / (shock["aw_seat_wk"] *
                                                                   3.0**0.25))
