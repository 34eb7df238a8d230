"""The compiled RK4 kernel against scipy's adaptive RK45 on the same nonlinear model and road.

An independent integrator and an independent, plainly written right-hand side (the damper laws
evaluated by their numpy ``force``) must give the same seat acceleration history.
"""

import numpy as np
import pytest

from ridecli.bench_baseline import reference_derivative, reference_simulation
from ridecli.dampers import TableDamper
from ridecli.responses import road_profiles
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch

DX = 0.01  # the default road spacing


def kernel_and_reference(vehicle, road, speed, duration=1.5):
    settings = time_solver.TimeSettings(duration, 0.0, 1e-3)
    batch = build_batch([vehicle], [speed], "nonlinear")
    profile = road_profiles(road, time_solver.required_length(batch, settings), DX, 8, 1)
    result = time_solver.simulate(batch, profile, DX, np.zeros(1, int), settings)
    times, states = reference_simulation(vehicle, profile[0], DX, speed, duration)
    derivative, assembly = reference_derivative(vehicle, profile[0], DX, speed)
    n = assembly.mass.size
    reference = np.array([assembly.occupant_row @ derivative(t, y)[n:]
                          for t, y in zip(times, states.T, strict=True)])
    ours = result["acceleration"][0]
    return ours, reference[: ours.size]


@pytest.mark.slow
@pytest.mark.parametrize("name", ["quarter_car", "truck", "tandem"])
def test_seat_acceleration_history_matches_solve_ivp(name, request, class_c_road):
    """1.5 s at 60 km/h with the nonlinear dampers: the RMS difference of the two histories is
    below 0.2 % of the signal's RMS (RK4 at 1 ms against RK45 at rtol 1e-6; measured about
    1e-4 to 5e-4, the step-convergence level of test_time_domain)."""
    vehicle = request.getfixturevalue(name)
    ours, reference = kernel_and_reference(vehicle, class_c_road, 60 / 3.6)
    difference = np.sqrt(np.mean((ours - reference) ** 2)) / np.sqrt(np.mean(reference**2))
    assert difference < 2e-3


@pytest.mark.slow
def test_table_law_branch_of_the_kernel(truck, class_c_road):
    """Suspension dampers given as force-velocity tables take the kernel's table branch; the
    same tables evaluated by numpy in the reference give the same history."""
    import dataclasses

    velocity = (-2.0, -0.5, -0.05, 0.0, 0.05, 0.5, 2.0)
    links = []
    for link in truck.links:
        if link.role == "suspension":
            force = tuple(float(link.damper.force(v)) for v in velocity)
            link = dataclasses.replace(link, damper=TableDamper(velocity, force))
        links.append(link)
    tabulated = dataclasses.replace(truck, links=tuple(links))
    ours, reference = kernel_and_reference(tabulated, class_c_road, 60 / 3.6)
    difference = np.sqrt(np.mean((ours - reference) ** 2)) / np.sqrt(np.mean(reference**2))
    assert difference < 2e-3
