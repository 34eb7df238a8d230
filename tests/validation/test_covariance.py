"""Frequency-domain solution against closed forms and Lyapunov covariances (issue 2, tests 1, 2, 8).

The frequency method integrates |H|^2 G numerically (Gauss-Legendre panels plus a power-law
tail); the references below are exact for the same linear model, so agreement to 1e-6 shows the
assembly of D(w), the road input, the quadrature and the tail are right.
"""

import numpy as np
import pytest
from statespace import covariance_model, output_std, pade_phase

from ridecli.road import OrnsteinUhlenbeckRoad, RoadSpectrum
from ridecli.solvers import frequency
from ridecli.solvers.batch import build_batch
from ridecli.vehicle import assemble, static_wheel_loads

# The quadrature's own error on FINE_GRID is about 1e-9 (checked against a finer grid when it
# was chosen), far below the 1e-6 the issue asks for.
RELATIVE = 1e-6


def newland_i4(b, a):
    """integral_{-inf}^{inf} |H(w)|^2 dw for H = (b0 + b1 s + b2 s^2 + b3 s^3) /
    (a0 + a1 s + a2 s^2 + a3 s^3 + a4 s^4), s = i w.

    D. E. Newland, An Introduction to Random Vibrations, Spectral and Wavelet Analysis, 3rd ed.
    (Longman, 1993), Appendix 1, the n = 4 entry of the table of integrals.
    """
    b0, b1, b2, b3 = b
    a0, a1, a2, a3, a4 = a
    numerator = (b0**2 / a0 * (a2 * a3 - a1 * a4) + (b1**2 - 2 * b0 * b2) * a3
                 + (b2**2 - 2 * b1 * b3) * a1 + b3**2 / a4 * (a1 * a2 - a0 * a3))
    return np.pi * numerator / (a1 * (a2 * a3 - a1 * a4) - a0 * a3**2)


def test_quarter_car_against_closed_form_white_velocity_input(quarter_car):
    """Quarter car on the ISO line without cut-off (nq = 0): the road velocity is white noise of
    one-sided PSD S1 = 4 pi^2 Gq(n0) n0^2 u, and each variance is S1/(4 pi) times Newland's
    I4 of the velocity-to-response transfer function."""
    speed = 20.0
    spectrum = RoadSpectrum(256e-6, nq=0.0)
    road = OrnsteinUhlenbeckRoad(spectrum)
    links = {link.role: link for link in quarter_car.links}
    ms, mu = (body.mass for body in quarter_car.bodies)
    ks, cs = links["suspension"].stiffness, links["suspension"].damping
    kt = links["tyre"].stiffness
    a = (kt * ks, kt * cs, ks * (ms + mu) + kt * ms, cs * (ms + mu), ms * mu)
    s1 = 4 * np.pi**2 * spectrum.gq_n0 * spectrum.n0**2 * speed
    variance = {
        "body_acceleration": s1 / (4 * np.pi) * newland_i4((0.0, kt * ks, kt * cs, 0.0), a),
        "suspension_travel": s1 / (4 * np.pi) * newland_i4((0.0, -kt * ms, 0.0, 0.0), a),
        "tyre_deflection": s1 / (4 * np.pi) * newland_i4(
            (0.0, -ks * (ms + mu), -cs * (ms + mu), -ms * mu), a),
    }
    batch = build_batch([quarter_car], [speed], "equivalent")
    solution = frequency.solve(batch, road, grid=frequency.FINE_GRID)
    result = frequency.responses(batch, solution, duration=55.0)
    wheel_load = (quarter_car.static_load["front"] + mu) * quarter_car.gravity
    assert result["seat_rms"][0] == pytest.approx(np.sqrt(variance["body_acceleration"]),
                                                  rel=RELATIVE)
    assert result["sws_front"][0] == pytest.approx(1e3 * np.sqrt(variance["suspension_travel"]),
                                                   rel=RELATIVE)
    assert result["dtl_front"][0] == pytest.approx(
        kt * np.sqrt(variance["tyre_deflection"]) / wheel_load, rel=RELATIVE)


@pytest.mark.parametrize("name", ["quarter_car", "truck", "tandem"])
@pytest.mark.parametrize("speed_kmh", [30.0, 100.0])
def test_frequency_equals_lyapunov_covariance(name, speed_kmh, request, class_c_road):
    """Same state-space model both ways: the rear inputs' delays as an [4/4] Pade approximant
    in the frequency method and as Pade states in the Lyapunov model (order 4: higher orders
    make the companion-form Lyapunov problem ill-conditioned, not the frequency side)."""
    vehicle = request.getfixturevalue(name)
    speed = speed_kmh / 3.6
    order = 4
    assembly = assemble(vehicle, "equivalent")
    model = covariance_model(assembly, class_c_road.spectrum, speed, order)
    batch = build_batch([vehicle], [speed], "equivalent")
    solution = frequency.solve(batch, class_c_road, grid=frequency.FINE_GRID,
                               phase=pade_phase(order))
    result = frequency.responses(batch, solution, duration=55.0)
    assert result["seat_rms"][0] == pytest.approx(
        output_std(model, model["occupant_acceleration"]), rel=RELATIVE)
    for side, link in batch.suspension.items():
        assert result[f"sws_{side}"][0] == pytest.approx(
            1e3 * output_std(model, model["deflection"][link]), rel=RELATIVE)
    loads = static_wheel_loads(vehicle)
    by_axle = {}
    for column, (link, axle) in enumerate(batch.tyres):
        force = assembly.stiffness[link] * model["deflection"][link]
        by_axle.setdefault(axle, []).append(output_std(model, force) / loads[column])
    for axle, values in by_axle.items():
        assert result[f"dtl_{axle}"][0] == pytest.approx(max(values), rel=RELATIVE)


def test_default_grid_is_accurate_to_1e_5(truck, class_c_road):
    """The production quadrature against FINE_GRID on the 7-DOF truck at three speeds: the
    default grid is chosen for speed, and must still be far below the 0.1 % target."""
    batch = build_batch([truck], np.array([30.0, 60.0, 100.0]) / 3.6, "equivalent")
    default = frequency.responses(batch, frequency.solve(batch, class_c_road), 55.0)
    fine = frequency.responses(
        batch, frequency.solve(batch, class_c_road, grid=frequency.FINE_GRID), 55.0)
    for key in ("aw_seat", "aw_seat_wk", "seat_rms", "sws_front", "sws_rear", "dtl_front",
                "dtl_rear"):
        np.testing.assert_allclose(default[key], fine[key], rtol=1e-5, err_msg=key)
