"""Numerical safety (issue 9): each check against something independent of it.

- RK4's stability boundary against the closed forms on the axes; the step limit of the
  eigen-analysis against the compiled kernel itself (a step just below it stays bounded, just
  above it diverges), and the step a refusal suggests runs.
- The kernel's own divergence detection names its cause; a batch can report per-system failures
  without changing the others' values (bit for bit).
- Undamped modes: the frequency named against the undamped natural frequency.
- Zero excitation: zero responses and the bleed-slope coefficient in closed form.
- Non-finite responses are refused, never returned.
- The SuspensionProblem ranks a failed design infeasible and goes on.
"""

import warnings
from dataclasses import replace

import numpy as np
import pytest
from conftest import ride

from ridecli import stability, studies
from ridecli.algorithms.base import deb_better, deb_order, violation
from ridecli.dampers import PowerLawDamper
from ridecli.errors import SimulationError
from ridecli.responses import RunSettings, evaluate, road_profiles
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch
from ridecli.studies import optimisation
from ridecli.vehicle import assemble, natural_frequencies


def _linear(vehicle):
    """The vehicle with every nonlinear damper replaced by its link's linear coefficient."""
    return replace(vehicle, links=tuple(replace(link, damper=None) for link in vehicle.links))


def _settings(method="time", speeds_kmh=(60.0,), duration=3.0, transient=1.0, time_step=1e-3,
              damping="nonlinear"):
    return RunSettings(np.asarray(speeds_kmh) / 3.6, duration, transient, time_step, 0, 1,
                       method, damping)


def test_rk4_stability_radius_matches_the_closed_forms():
    # imaginary axis: |R(iy)|^2 = 1 - y^6/72 + y^8/576 = 1 at y = 2 sqrt 2; real axis (R > 0
    # there): R(x) = 1 at x = 0 and at the real root of 1 + x/2 + x^2/6 + x^3/24, from numpy
    roots = np.roots([1 / 24, 1 / 6, 1 / 2, 1])
    real_root = next(r.real for r in roots if abs(r.imag) < 1e-9)
    radius = stability.rk4_stability_radius(np.array([np.pi / 2, np.pi]))
    # the table interpolates a bisected boundary: 2e-6 is its measured worst error
    assert radius[0] == pytest.approx(2 * np.sqrt(2), abs=2e-6)
    assert radius[1] == pytest.approx(-real_root, abs=2e-6)


def test_step_limit_is_the_kernels_stability_limit(quarter_car, class_c_road, monkeypatch):
    """A linear quarter car with a stiff tyre: its eigen-analysis is exact, so 2 % below the
    boundary the kernel stays bounded and 2 % above it diverges (|R| - 1 ~ 1e-2 per step grows
    the fast mode by 1e6 within a few thousand of the 3 s run's steps)."""
    monkeypatch.setattr(stability, "RK4_SAFETY", 1.0)  # the bare boundary, no margin
    tyre = next(i for i, link in enumerate(quarter_car.links) if link.role == "tyre")
    links = list(_linear(quarter_car).links)
    links[tyre] = replace(links[tyre], stiffness=1e8)
    vehicle = replace(quarter_car, links=tuple(links))
    batch = build_batch([vehicle], [60 / 3.6], "nonlinear")
    limit = stability.time_step_limits(batch)[0][0]
    monkeypatch.setattr(stability, "RK4_SAFETY", 10.0)  # let the kernel meet the boundary
    profiles = road_profiles(class_c_road, 200.0, 0.01, 1, 1)
    for factor, diverges in ((0.98, False), (1.02, True)):
        settings = time_solver.TimeSettings(3.0, 1.0, limit * factor)
        result = time_solver.simulate(batch, profiles, 0.01, np.zeros(1, int), settings,
                                      failures="report")
        assert bool(result["failed"][0]) is diverges, factor
        if diverges:
            assert "diverged" in result["reasons"][0]


def test_stiff_link_is_refused_with_a_step_that_works():
    result = ride("simulate", "--set", "tyre.front.stiffness=1e10", "--set", "run.duration=3",
                  "--set", "run.transient=1", "--json")
    assert result.returncode == 1
    assert len(result.stderr.strip().splitlines()) == 1 and "Traceback" not in result.stderr
    line = result.stderr.strip()
    # the tyre on the 607 kg front axle: sqrt(1.8e6 + 1e10 ...) / 607 -> about 646 Hz
    assert "646 Hz" in line and "front_axle.z" in line
    suggested = float(line.split("run.time_step <= ")[1].split(" s")[0])
    assert suggested < 1e-3
    again = ride("simulate", "--set", "tyre.front.stiffness=1e10", "--set", "run.duration=3",
                 "--set", "run.transient=1", "--time-step", str(suggested), "--json")
    assert again.returncode == 0, again.stderr


def test_shipped_vehicles_keep_a_wide_margin_at_the_default_step(truck, quarter_car, tandem):
    for vehicle in (truck, quarter_car, tandem):
        batch = build_batch([vehicle], np.array([30.0, 100.0]) / 3.6, "nonlinear")
        limits = stability.time_step_limits(batch)[0]
        # measured 9.3-10.4 ms: the 1 ms default is 9 times inside the (halved) limit
        assert np.all(limits > 9e-3)


def test_kernel_divergence_names_its_cause(truck, class_c_road, monkeypatch):
    """With the pre-check's margin lifted, a 50 ms step (beyond the 20.8 ms boundary of the
    truck's axle hop with the bleed slope; the step that diverged on main) reaches the kernel,
    whose own detection must stop it and say what to change."""
    monkeypatch.setattr(stability, "RK4_SAFETY", 10.0)
    batch = build_batch([truck], [70 / 3.6], "nonlinear")
    settings = time_solver.TimeSettings(8.0, 2.0, 0.05)
    profiles = road_profiles(class_c_road, 200.0, 0.01, 1, 1)
    with pytest.raises(SimulationError) as error:
        time_solver.simulate(batch, profiles, 0.01, np.zeros(1, int), settings)
    message = str(error.value)
    assert "diverged for design 0 at 70 km/h after" in message
    assert "run.time_step (now 0.05 s)" in message


def test_a_failed_system_leaves_the_others_bit_identical(truck, class_c_road):
    links = list(truck.links)
    tyre = next(i for i, link in enumerate(links) if link.role == "tyre")
    links[tyre] = replace(links[tyre], stiffness=1e10)
    stiff = replace(truck, links=tuple(links))
    settings = time_solver.TimeSettings(3.0, 1.0, 1e-3)
    profiles = road_profiles(class_c_road, 200.0, 0.01, 1, 1)
    both = build_batch([truck, stiff], [60 / 3.6], "nonlinear")
    result = time_solver.simulate(both, profiles, 0.01, np.zeros(2, int), settings,
                                  failures="report")
    assert result["failed"].tolist() == [False, True]
    assert result["reasons"][0] is None and "too large for RK4" in result["reasons"][1]
    alone = time_solver.simulate(build_batch([truck], [60 / 3.6], "nonlinear"), profiles,
                                 0.01, np.zeros(1, int), settings)
    assert np.array_equal(result["acceleration"][0], alone["acceleration"][0])
    with pytest.raises(SimulationError, match="too large for RK4 for design 1"):
        time_solver.simulate(both, profiles, 0.01, np.zeros(2, int), settings)


def test_undamped_mode_is_refused_with_its_frequency(quarter_car, class_c_road):
    links = tuple(replace(link, damping=0.0) for link in _linear(quarter_car).links)
    undamped = replace(quarter_car, links=links)
    with pytest.raises(SimulationError) as error:
        evaluate([undamped], class_c_road, _settings("frequency", damping="equivalent"))
    message = str(error.value)
    # without damping the modes are the undamped natural frequencies (an eigvalsh of K and M)
    lowest = natural_frequencies(assemble(undamped, "equivalent"))[0]
    assert f"undamped mode at {lowest:.4g} Hz" in message
    assert "mostly body.z" in message
    assert "suspension.front (0 N s/m)" in message and "tyre.front (0 N s/m)" in message


def test_undamped_tandem_beam_and_truck_cab_are_refused():
    beam = ride("simulate", "--vehicle", "configs/tandem.yaml", "--method", "frequency",
                "--set", "tyre.rear_lead.damping=0", "--set", "tyre.rear_trail.damping=0")
    assert beam.returncode == 1 and "rear_bogie.theta" in beam.stderr
    assert len(beam.stderr.strip().splitlines()) == 1
    cab = ride("simulate", "--method", "statlin", "--set", "cab_mount.front.damping=0",
               "--set", "cab_mount.rear.damping=0", "--set", "seat.damping=0")
    assert cab.returncode == 1 and "undamped mode" in cab.stderr and "cab" in cab.stderr
    for name in ("vehicle", "quarter-car", "tandem"):  # the shipped vehicles pass
        for method in ("frequency", "statlin"):
            result = ride("simulate", "--vehicle", f"configs/{name}.yaml", "--method", method)
            assert result.returncode == 0, (name, method, result.stderr)


def test_zero_velocity_linearisation_is_the_bleed_slope():
    law = PowerLawDamper.from_paper(36.54, 1.487, 0.5996, 1.0)
    bleed = law.c1 * law.c2 * law.v_bleed ** (law.c3 - 1.0)  # odd part's slope in the band
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        c_eq, mean = law.gaussian_linearisation(np.array([0.0, 1e-200, 1e-9]))
    # sigma = 1e-9 m/s is a millionth of the bleed velocity: P(|v| > v_bleed) = 0 in double
    # precision, so the closed form equals the limit to rounding (1e-12)
    assert c_eq == pytest.approx([bleed] * 3, rel=1e-12)
    # the even part inside the band: c1 v_bleed^(c3-1) E|v|, E|v| = sigma sqrt(2/pi)
    in_band = law.c1 * law.v_bleed ** (law.c3 - 1.0) * 1e-9 * np.sqrt(2 / np.pi)
    assert mean == pytest.approx([0.0, 0.0, in_band], rel=1e-12, abs=1e-300)


def test_flat_road_gives_zero_responses_without_warnings(tmp_path):
    profile = tmp_path / "flat.csv"
    distance = np.arange(0.0, 3000.0, 0.5)
    profile.write_text("distance [m],elevation [m]\n" + "".join(f"{d},0\n" for d in distance))
    road = tmp_path / "road.yaml"
    road.write_text(f"method: file\nfile: {profile}\n")
    import json

    for method in ("statlin", "frequency", "time"):
        result = ride("simulate", "--road", road, "--method", method, "--set", "run.duration=3",
                      "--set", "run.transient=1", "--json")
        assert result.returncode == 0, (method, result.stderr)
        assert result.stderr == "", method  # no numpy warnings
        row = json.loads(result.stdout)["rows"][0]
        for key in ("aw_seat", "aw_seat_wk", "seat_rms", "vdv", "sws_front", "dtl_front",
                    "lift_off"):
            assert row[key] == 0.0, (method, key)  # no excitation, no response: exactly
        if method == "statlin":
            records = json.loads(result.stdout)["statlin"]
            law = PowerLawDamper.from_paper(36.54, 1.487, 0.5996, 1.0)
            bleed = law.c1 * law.c2 * law.v_bleed ** (law.c3 - 1.0)
            front = next(r for r in records if r["link"] == "suspension.front")  # 60 km/h
            assert front["c_eq"] == pytest.approx(bleed, rel=1e-12)


def test_non_finite_response_is_refused(truck, class_c_road):
    links = tuple(replace(link, damping=1e300) if link.name == "suspension.front" else link
                  for link in _linear(truck).links)
    extreme = replace(truck, links=links)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # and no overflow warnings on the way
        with pytest.raises(SimulationError, match="non-finite aw_seat .* design 0 at 60 km/h"):
            evaluate([extreme], class_c_road, _settings("frequency", damping="equivalent"))


def test_a_diverging_candidate_is_infeasible_and_the_run_goes_on():
    setup = studies.load_setup(overrides=("optimise.objective.method=time", "run.duration=3",
                                        "run.transient=1"),
                             sections=("vehicle", "road", "run", "optimise"))
    problem = optimisation.build_problem(setup)
    names = list(setup.optimise.variables)
    failing = problem.original.copy()
    failing[names.index("cf3")] = 4.0  # c3 = 4, the most the config allows: a damper that locks
    objectives, constraints = problem.evaluate(np.stack([problem.original, failing]))
    alone = problem.details(problem.original[None])
    assert objectives[0] == alone["objective"][0]  # the other design: bit for bit
    assert objectives[1] == np.inf and np.all(constraints[1] == np.inf)
    assert "too large for RK4" in problem.failures[tuple(failing)]
    totals = violation(constraints)
    assert deb_order(objectives, totals)[-1] == 1
    assert deb_better(objectives[0], totals[0], objectives[1], totals[1])
    assert not deb_better(objectives[1], totals[1], objectives[0], totals[0])
    with pytest.raises(SimulationError):  # reporting paths still refuse it
        problem.details(failing[None])


def test_statlin_failure_names_design_speed_and_what_to_change():
    result = ride("simulate", "--method", "statlin", "--set", "suspension.front.damper.c3=4")
    assert result.returncode == 1 and len(result.stderr.strip().splitlines()) == 1
    assert "did not converge" in result.stderr and "design 0 at 60 km/h" in result.stderr
    assert "c3" in result.stderr


def test_a_failing_statlin_candidate_is_infeasible_and_the_others_keep_their_values():
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
    problem = optimisation.build_problem(setup)
    names = list(setup.optimise.variables)
    failing = problem.original.copy()
    failing[names.index("cf3")] = 4.0  # statlin cannot converge (see the test above)
    designs = np.stack([problem.original, failing, problem.original])
    objectives, constraints = problem.evaluate(designs)
    alone, _ = problem.evaluate(problem.original[None])
    # the survivors are evaluated one at a time on this path: a one-design batch may differ
    # from a batch by rounding (2e-16, see optimise/executors.py), hence 1e-14
    assert objectives[[0, 2]] == pytest.approx([alone[0]] * 2, rel=1e-14)
    assert objectives[1] == np.inf and np.all(constraints[1] == np.inf)
    assert "did not converge" in problem.failures[tuple(failing)]


def test_messages_name_the_callers_design_with_several_realisations(truck, class_c_road):
    links = list(truck.links)
    tyre = next(i for i, link in enumerate(links) if link.role == "tyre")
    links[tyre] = replace(links[tyre], stiffness=1e10)
    stiff = replace(truck, links=tuple(links))
    settings = replace(_settings(), realisations=3)
    # main named the repeated batch's index (design x realisations): "design 3"
    with pytest.raises(SimulationError, match="for design 1 at 60 km/h"):
        evaluate([truck, stiff], class_c_road, settings)
