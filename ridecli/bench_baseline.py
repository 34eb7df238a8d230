"""The yardstick B of ``python -m ridecli.bench``: what a user would write, the same assembled
model and road integrated by ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-6), in seconds per
60 s of driving.

Every ratio and every wall-time goal of the benchmark (issue 13 states them against B, since
hosts differ up to 5x in speed) is taken against the B measured in the same run. The baseline
integrates the first ``seconds`` of the drive and is scaled to 60 s: its cost is proportional
to the simulated time, since the random road keeps the step size statistically the same
throughout.
"""

from __future__ import annotations

import numpy as np

from ridecli.bench_common import SPEED, median_time
from ridecli.vehicle import assemble


def reference_derivative(vehicle, profile, dx, speed):
    """Right-hand side ``f(t, y)`` of the model, written plainly for ``solve_ivp``.

    ``y = [z, z']``; link force ``T = k d + c d' + F(d')`` with ``d = G z - E q``, and
    ``M z'' = -G^T T``, the road under contact ``i`` at distance ``s_i + u t``.
    """
    assembly = assemble(vehicle, "nonlinear")
    g, e = assembly.geometry, assembly.road_selection
    k, c = assembly.stiffness, assembly.damping
    laws = {j: vehicle.links[j].damper for j in assembly.nonlinear}
    start = assembly.road_x - assembly.road_x[-1]
    distance = np.arange(profile.size) * dx
    n = assembly.mass.size

    def derivative(t, y):
        z, v = y[:n], y[n:]
        position = start + speed * t
        q = np.interp(position, distance, profile)
        index = np.clip((position / dx).astype(int), 0, profile.size - 2)
        q_rate = speed * (profile[index + 1] - profile[index]) / dx
        deflection = g @ z - e @ q
        rate = g @ v - e @ q_rate
        force = k * deflection + c * rate
        for j, law in laws.items():
            force[j] += law.force(rate[j])
        return np.concatenate((v, -(g.T @ force) / assembly.mass))

    return derivative, assembly


def reference_simulation(vehicle, profile, dx, speed, duration, sample_step=1e-3):
    """Integrate with solve_ivp (RK45, rtol 1e-6, atol 1e-9) from the quasi-static start.

    Returns
    -------
    times : ndarray
        [s]
    states : ndarray (2n, n_times)
    """
    from scipy import integrate

    derivative, assembly = reference_derivative(vehicle, profile, dx, speed)
    start = assembly.road_x - assembly.road_x[-1]
    q0 = np.interp(start, np.arange(profile.size) * dx, profile)
    z0 = np.linalg.solve(assembly.stiffness_matrix, assembly.road_stiffness @ q0)
    y0 = np.concatenate((z0, np.zeros_like(z0)))
    times = np.arange(0.0, duration + 0.5 * sample_step, sample_step)
    solution = integrate.solve_ivp(derivative, (0.0, duration), y0, method="RK45", rtol=1e-6,
                                   atol=1e-9, t_eval=times)
    return solution.t, solution.y


def measure(vehicle, road, dx, seconds=20.0, repeats=3):
    """B: solve_ivp's median wall time over the first ``seconds`` of the default 60 s drive at
    60 km/h, scaled to 60 s [s]; printed."""
    from ridecli.responses import road_profiles
    from ridecli.solvers import time as time_solver
    from ridecli.solvers.batch import build_batch

    settings = time_solver.TimeSettings(60.0, 5.0, 1e-3)
    single = build_batch([vehicle], [SPEED], "nonlinear")
    profile = road_profiles(road, time_solver.required_length(single, settings), dx, 0, 1)[0]
    baseline = median_time(lambda: reference_simulation(vehicle, profile, dx, SPEED, seconds),
                           repeats) * (60.0 / seconds)
    print(f"baseline B, solve_ivp RK45 rtol 1e-6: {baseline:.1f} s per 60 s of driving "
          f"(median of {repeats} x {seconds:g} s, scaled)")
    return baseline
