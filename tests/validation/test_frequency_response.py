"""``ride frf`` against independent results: (1) the integral of each reported PSD against the
RMS that ``ride simulate`` reports by the frequency method (equivalent dampers) and by statlin
(nonlinear dampers), (2) the quarter car's gains and phases against the closed-form 2-DOF
transfer functions, (3) the truck's, with its rear wheels' delay, against a state-space solve
written here."""

import numpy as np
import pytest
from conftest import CONFIGS

import ridecli
from ridecli.comfort import wk_response
from ridecli.vehicle import assemble, static_wheel_loads

#: A grid wide enough to integrate over: 1e-3 Hz is far below every mode and the road's
#: cut-off (nq u = 0.18 Hz at 60 km/h), 2e4 Hz far above the tyre-hop modes (~10 Hz).
WIDE = (1e-3, 2e4, 8000)


def _complex(rows, response):
    """A response's transfer function from its reported gain and phase [deg]."""
    gain = np.array([row[f"{response}_gain"] for row in rows])
    phase = np.radians([row[f"{response}_phase"] for row in rows])
    return gain * np.exp(1j * phase)


def _integral(rows, key):
    """Trapezoid integral over the reported frequencies of a reported column."""
    frequency = np.array([row["frequency"] for row in rows])
    return np.trapezoid([row[key] for row in rows], frequency)


@pytest.mark.parametrize("damping, method", [("equivalent", "frequency"),
                                             ("nonlinear", "statlin")])
def test_the_psds_integrate_to_the_rms_simulate_reports(truck, damping, method):
    result = ridecli.frf(damping=damping, frequencies=WIDE)
    simulated = ridecli.simulate(method=method, damping=damping).rows[0]
    rows = result.rows
    tyre_stiffness = [link.stiffness for link in truck.links if link.role == "tyre"]
    load = static_wheel_loads(truck)
    # Beyond 2e4 Hz a tyre's deflection is the road's (the wheel stands still: gain k_t), and
    # the road's PSD falls as f^-2 (ISO 8608, waviness 2), so the tyre load's PSD g(f) does:
    # its tail is g(f_high) f_high in closed form (7e-5 of the variance), added here. The
    # other responses fall at least as f^-4 there: tails below 1e-12 of their variance.
    top = rows[-1]
    tail = []
    for axle, k in zip(("front", "rear"), tyre_stiffness, strict=True):
        assert top[f"tyre_load_{axle}_gain"] == pytest.approx(k, rel=1e-3)
        tail.append(top[f"tyre_load_{axle}_psd"] * WIDE[1])
    computed = {
        "seat_rms": np.sqrt(_integral(rows, "seat_acceleration_psd")),
        "aw_seat_wk": np.sqrt(_integral(rows, "seat_acceleration_wk_psd")),
        "sws_front": 1e3 * np.sqrt(_integral(rows, "sws_front_psd")),
        "sws_rear": 1e3 * np.sqrt(_integral(rows, "sws_rear_psd")),
        "dtl_front": np.sqrt(_integral(rows, "tyre_load_front_psd") + tail[0]) / load[0],
        "dtl_rear": np.sqrt(_integral(rows, "tyre_load_rear_psd") + tail[1]) / load[1],
    }
    for key, value in computed.items():
        expected = simulated[key]
        if key.startswith("sws_"):  # statlin's mean offset is static, not in the PSD
            expected = np.sqrt(expected**2 - simulated[f"{key}_mean"] ** 2)
        # the trapezoid on a log grid of ratio 1.0021 against resonances of damping ratio
        # 0.1 or more: relative error below (0.0021 / 0.1)^2 / 12 = 4e-5 of the variance,
        # 2e-5 of the RMS, less where the damping is higher (measured: 3e-7 to 1.2e-6); the
        # method's own quadrature is within 1e-7 (docs/model.md). Leaving out the tyre's tail
        # (2e-5 of dtl_rear) fails this.
        assert value == pytest.approx(expected, rel=1e-5), key
    # and the summary's RMS is the method's (the same quadrature as simulate: to rounding)
    summary = {record["response"]: record["rms"] for record in result.summary}
    assert summary["seat_acceleration_wk"] == pytest.approx(simulated["aw_seat_wk"], rel=1e-12)
    assert summary["tyre_load_rear"] / load[1] == pytest.approx(simulated["dtl_rear"],
                                                                rel=1e-12)


def test_quarter_car_matches_the_closed_form_transfer_functions(quarter_car):
    body, wheel = (b.mass for b in quarter_car.bodies)
    suspension, tyre = quarter_car.links
    k_s, c_s, k_t = suspension.stiffness, suspension.damping, tyre.stiffness
    result = ridecli.frf(vehicle=CONFIGS / "quarter-car.yaml", frequencies=(0.1, 80, 41))
    rows = result.rows
    omega = 2 * np.pi * np.array([row["frequency"] for row in rows])
    # m_s z_s'' = -(k_s + i w c_s)(z_s - z_u); m_u z_u'' = (k_s + i w c_s)(z_s - z_u)
    # - k_t (z_u - q): Cramer's rule on the 2x2 system (e.g. Gillespie, Fundamentals of
    # Vehicle Dynamics, ch. 5; tyre damping 0 in the config)
    spring = k_s + 1j * omega * c_s
    determinant = (spring - body * omega**2) * (spring + k_t - wheel * omega**2) - spring**2
    body_motion = k_t * spring / determinant
    wheel_motion = k_t * (spring - body * omega**2) / determinant
    expected = {"seat_acceleration": -(omega**2) * body_motion,
                "seat_acceleration_wk": -(omega**2) * body_motion * wk_response(omega / 2 / np.pi),
                "sws_front": body_motion - wheel_motion,
                "tyre_load_front": k_t * (wheel_motion - 1.0)}
    assert sorted(expected) == sorted(result.responses)
    for response, transfer in expected.items():
        # one 2x2 solve against Cramer's rule: rounding only (condition number < 1e3)
        np.testing.assert_allclose(_complex(rows, response), transfer, rtol=1e-9,
                                   err_msg=response)
    np.testing.assert_allclose([row["transmissibility"] for row in rows], np.abs(body_motion),
                               rtol=1e-9)


def _state_space_transfer(vehicle, damping, speed, frequency, delayed=True):
    """Seat acceleration, working spaces and tyre loads per unit front-wheel road elevation,
    by ``(i w I - A)^-1 B u`` of the first-order model ``x = (z, z')``, each contact's input
    ``exp(-i w tau)`` with ``tau`` its distance behind the front contact over the speed."""
    assembly = assemble(vehicle, "equivalent")
    g, e = assembly.geometry, assembly.road_selection
    k = assembly.stiffness
    mass, n = assembly.mass, assembly.mass.size
    stiffness = g.T @ (k[:, None] * g)
    damper = g.T @ (damping[:, None] * g)
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-stiffness / mass[:, None], -damper / mass[:, None]]])
    tau = (assembly.road_x[0] - assembly.road_x) / speed if delayed else 0 * assembly.road_x
    out = {}
    for f in frequency:
        w = 2 * np.pi * f
        road = np.exp(-1j * w * tau)
        force = (g.T @ (k[:, None] * e) + 1j * w * g.T @ (damping[:, None] * e)) @ road
        state = np.linalg.solve(1j * w * np.eye(2 * n) - a,
                                np.concatenate([np.zeros(n), force / mass]))
        z = state[:n]
        deflection = g @ z - e @ road
        values = {"seat_acceleration": -(w**2) * assembly.occupant_row @ z}
        for j, link in enumerate(vehicle.links):
            kind, name = link.name.split(".", 1)
            if kind == "suspension":
                values[f"sws_{name}"] = deflection[j]
            if kind == "tyre":
                values[f"tyre_load_{name}"] = k[j] * deflection[j]
        for key, value in values.items():
            out.setdefault(key, []).append(value)
    return {key: np.array(value) for key, value in out.items()}


@pytest.mark.parametrize("name, damping", [("vehicle", "equivalent"), ("vehicle", "nonlinear"),
                                           ("tandem", "equivalent")])
def test_truck_with_rear_delay_matches_a_state_space_solve(name, damping, request):
    vehicle = request.getfixturevalue({"vehicle": "truck", "tandem": "tandem"}[name])
    result = ridecli.frf(vehicle=CONFIGS / f"{name}.yaml", damping=damping, speed=50,
                         frequencies=(0.5, 15, 7))
    coefficients = np.array([link.damping for link in vehicle.links])
    if damping == "nonlinear":  # H is that of the linearised model: statlin's c_eq
        names = [link.name for link in vehicle.links]
        for record in result.statlin:
            coefficients[names.index(record["link"])] = record["c_eq"]
    frequency = [row["frequency"] for row in result.rows]
    expected = _state_space_transfer(vehicle, coefficients, 50 / 3.6, frequency)
    assert set(expected) == set(result.responses) - {"seat_acceleration_wk"}
    for response, transfer in expected.items():
        # two solves of one linear system of condition number < 1e6: rounding only
        np.testing.assert_allclose(_complex(result.rows, response), transfer, rtol=1e-7,
                                   err_msg=response)
    # the delay matters: without it the seat's response differs by far more than the above
    undelayed = _state_space_transfer(vehicle, coefficients, 50 / 3.6, frequency, False)
    difference = np.abs(undelayed["seat_acceleration"] / expected["seat_acceleration"] - 1)
    assert difference.max() > 0.1


def test_the_band_rms_is_the_part_of_the_rms_within_the_grid():
    """``rms_in_grid`` is the method's quadrature restricted to the grid's band (review of
    issue 12: a trapezoid over the 200 display points exceeded the whole RMS at the rear's
    sharp peaks). Never above the RMS; over 1e-3-1e4 Hz within 1e-3 of it, the share above
    1e4 Hz (only the tyre loads' f^-2 tail reaches there: below 1e-3 of their variance)."""
    narrow = ridecli.frf(damping="nonlinear")
    wide = ridecli.frf(frequencies=(1e-3, 1e4, 50))
    for record in narrow.summary:
        assert 0 < record["rms_in_grid"] <= record["rms"], record
    for record in wide.summary:
        assert record["rms_in_grid"] == pytest.approx(record["rms"], rel=1e-3), record
