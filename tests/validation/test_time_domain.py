"""The compiled time-domain solver against the exact frequency-domain solution (issue 2, test 3),
against statistical linearisation for the nonlinear model (test 4), and its step convergence.

Both comparisons use the same seeded road realisations for every speed (common random numbers),
so the results are deterministic; the tolerances are in standard errors of the time-domain
means, which is what the issue asks for.
"""

import numpy as np
import pytest

from ridecli.responses import RunSettings, evaluate, road_profiles
from ridecli.road import RoadSpectrum, SpectralRoad
from ridecli.solvers import frequency, statlin
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch

RESPONSES = ("aw_seat", "aw_seat_wk", "seat_rms", "sws_front", "sws_rear", "dtl_front",
             "dtl_rear")
PAPER_F = ("aw_seat", "sws_front", "sws_rear", "dtl_front", "dtl_rear")  # f1..f5


def run_settings(speeds_kmh, realisations, method="time", damping="equivalent", seed=11,
                 duration=60.0, time_step=1e-3):
    return RunSettings(np.asarray(speeds_kmh, dtype=float) / 3.6, duration, 5.0, time_step,
                       seed, realisations, method, damping)


def assert_pooled_agreement(timed, exact, speeds):
    """Per response, the mean over speeds of the relative deviation of the time-domain means
    from the exact values, in units of its standard error, lies within 3."""
    for key in RESPONSES:
        if key not in exact:
            continue
        relative = timed.mean(key)[0] / exact[key] - 1.0
        relative_se = timed.standard_error(key)[0] / exact[key]
        pooled = relative.mean()
        pooled_se = np.sqrt(np.sum(relative_se**2)) / speeds.size
        assert abs(pooled) < 3 * pooled_se, (key, pooled, pooled_se)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["truck", "tandem", "quarter_car"])
def test_time_matches_frequency_for_the_linear_model(name, request, class_c_road):
    """Equivalent dampers, speeds 30-100 km/h, 16 realisations of 55 s each, pooled over the
    eight speeds (issue 2, test 3). A bias of the time method (step, road interpolation, tail
    of the tyre force) of 1 % would show as about 2.5 standard errors. The tandem adds tyre
    damping (the road's rate as input) and three road contacts."""
    vehicle = request.getfixturevalue(name)
    speeds = np.arange(30.0, 101.0, 10.0)
    settings = run_settings(speeds, 16)
    timed = evaluate([vehicle], class_c_road, settings)
    batch = build_batch([vehicle], settings.speeds, "equivalent")
    exact = frequency.responses(batch, frequency.solve(batch, class_c_road), 55.0)
    assert_pooled_agreement(timed, exact, speeds)


@pytest.mark.slow
def test_time_matches_frequency_on_a_spectral_road(truck):
    """The spectral road's band-limited ISO PSD, as the frequency method uses it, is the PSD of
    the profiles it generates: 4 speeds x 16 realisations, pooled as above."""
    road = SpectralRoad(RoadSpectrum(256e-6, waviness=2.5), n_min=0.011, n_max=10.0)
    speeds = np.array([30.0, 50.0, 70.0, 90.0])
    settings = run_settings(speeds, 16)
    timed = evaluate([truck], road, settings)
    batch = build_batch([truck], settings.speeds, "equivalent")
    exact = frequency.responses(batch, frequency.solve(batch, road), 55.0)
    assert_pooled_agreement(timed, exact, speeds)


@pytest.mark.slow
@pytest.mark.parametrize("speed_kmh", [30.0, 60.0, 100.0])
def test_statlin_within_5_percent_of_nonlinear_time_domain(truck, class_c_road, speed_kmh):
    """Nonlinear dampers (eq. 5): statlin against the time domain over 64 realisations.

    The issue asks for 5 % with at least 16 realisations; with 64 the time-domain standard error
    is about 1.3 %, so the test can tell a 5 % error from noise. Measured (2026-12-13, this
    seed): within 1.3 % at 30 and 60 km/h; at 100 km/h 3.0 % high on aw and 2.4 % on the front
    working space (2.5 and 2.2 standard errors), within 0.7 % on the rest.
    """
    settings = run_settings([speed_kmh], 64, damping="nonlinear")
    timed = evaluate([truck], class_c_road, settings)
    linearised = evaluate([truck], class_c_road,
                          run_settings([speed_kmh], 1, method="statlin", damping="nonlinear"))
    for key in PAPER_F:
        reference = timed.mean(key)[0, 0]
        assert linearised.mean(key)[0, 0] == pytest.approx(reference, rel=0.05), key
    # the asymmetric dampers' mean force shifts the equilibrium (K z_bar = -G^T F_bar); the
    # simulated mean deflection has a standard error below 1 %; measured agreement within 1.3 %
    for key in ("sws_front_mean", "sws_rear_mean"):
        reference = timed.mean(key)[0, 0]
        assert linearised.mean(key)[0, 0] == pytest.approx(reference, rel=0.05), key


def test_default_time_step_is_converged(truck, class_c_road):
    """The step convergence study that chose the default 1 ms step.

    At 100 km/h (the highest road frequencies) on one fixed road at the default 1 cm spacing,
    against a 0.125 ms reference: the 1 ms step changes no response by more than 0.1 %
    (measured up to 5.4e-4 over two roads and 30-100 km/h), a twentieth of the standard error
    of one 60 s run, while 4 ms errs by up to 5e-3. The errors do not fall at a clean order:
    RK4 samples the piecewise-linear road at step-dependent points, so they behave like small
    noise.
    """
    batch = build_batch([truck], [100.0 / 3.6], "nonlinear")
    steps = (1.25e-4, 1e-3, 4e-3)
    settings = {dt: time_solver.TimeSettings(20.0, 5.0, dt) for dt in steps}
    profiles = road_profiles(class_c_road, time_solver.required_length(batch, settings[steps[0]]),
                             0.01, 3, 1)
    values = {}
    for dt, setting in settings.items():
        result = time_solver.simulate(batch, profiles, 0.01, np.zeros(1, int), setting)
        values[dt] = time_solver.responses(batch, result)
    reference = values[steps[0]]
    change_default = max(abs(values[1e-3][k][0] / reference[k][0] - 1) for k in RESPONSES)
    change_coarse = max(abs(values[4e-3][k][0] / reference[k][0] - 1) for k in RESPONSES)
    assert change_default < 1e-3
    assert change_coarse > 2 * change_default


def test_default_road_spacing_keeps_the_interpolation_loss_small(truck, quarter_car,
                                                                 class_c_road):
    """Why dx = 1 cm: the time method drives over the linear interpolation of the sampled OU
    road, whose PSD is ``2 dx sinc^4(n dx) S(n)`` with ``S`` the spectrum of the AR(1) samples,
    ``var (1 - rho^2) / abs(1 - rho exp(-2 pi i n dx))^2``: less short-wavelength content than
    the continuous road, which lowers the dynamic tyre load. With this closed form in the exact
    frequency method the loss at 1 cm is at most 0.35 % (quarter car, 30 km/h; measured), and
    it grows in proportion to dx (0.7 % at 2 cm). A finer road is not better with a 1 ms step:
    RK4 sees the road only at its stages, u dt / 2 = 1.4 cm apart at 100 km/h."""
    dx = 0.01
    rho = np.exp(-2 * np.pi * class_c_road.spectrum.nq * dx)

    class InterpolatedRoad:
        def psd(self, n):
            samples = class_c_road.variance * (1 - rho**2) / np.abs(
                1 - rho * np.exp(-2j * np.pi * n * dx)) ** 2
            return 2 * dx * np.sinc(n * dx) ** 4 * samples

    for vehicle in (truck, quarter_car):
        batch = build_batch([vehicle], np.array([30.0, 60.0, 100.0]) / 3.6, "equivalent")
        continuous = frequency.responses(batch, frequency.solve(batch, class_c_road), 55.0)
        interpolated = frequency.responses(batch, frequency.solve(batch, InterpolatedRoad()),
                                           55.0)
        for key in RESPONSES:
            if key in continuous:
                np.testing.assert_array_less(
                    np.abs(interpolated[key] / continuous[key] - 1), 4e-3, err_msg=key)


def test_statlin_fixed_point_is_self_consistent(truck, class_c_road):
    """At convergence each damper's c_eq equals E[dF/dv] at the velocity RMS its own linear
    solution gives (the definition of the Gaussian linearisation)."""
    batch = build_batch([truck], [60 / 3.6], "nonlinear")
    solution, info = statlin.solve(batch, class_c_road)
    sigma = frequency.damper_velocity_std(solution, batch.nonlinear)
    for j, law in enumerate(batch.laws[0]):
        c_eq, _ = law.gaussian_linearisation(sigma[0, j])
        assert info["c_eq"][0, j] == pytest.approx(c_eq, rel=1e-5)
