"""The solvers' section of ``python -m ridecli.bench`` (``--only solvers``): our solvers
against the solve_ivp baseline B measured in the same run.

Figures (wall time, medians, both cores): one 60 s nonlinear simulation; a 40-design batch, per
design; statlin f1..f5 of one design at one speed, and its error against a converged
fine-grid solution; statlin per design in a 20-design batch, by the low-rank update and by the
direct solve of every iteration (the method before issue 13) timed in the same run; the
optimisation problem's evaluations per second (20-design batches, statlin and time); and the
time kernel on one core (:mod:`ridecli.bench_kernel`).
"""

from __future__ import annotations

import time

import numpy as np

from ridecli.bench_common import SPEED, designs, median_time

#: Designs of the statlin batch figure (issue 13: batches of 20 or more).
STATLIN_DESIGNS = 20

#: The responses f1..f5 compared.
KEYS = ("aw_seat", "sws_front", "sws_rear", "dtl_front", "dtl_rear")

#: Speed at which statlin's responses are evaluated [km/h].
STATLIN_KMH = 55.0


def statlin_batch_figures(batch_designs, speed, road, repeats):
    """Statlin f1..f5 of a batch of designs at one speed, per design [s], by the low-rank
    update and by the direct solve of every iteration (``StatlinSettings(direct=True)``), and
    the largest relative difference of their f1..f5."""
    from ridecli.solvers import frequency, statlin
    from ridecli.solvers.batch import build_batch

    batch = build_batch(batch_designs, [speed], "nonlinear")
    nodes = frequency.batch_quadrature(batch, statlin.start_coefficients(batch))

    def responses(settings):
        solution, info = statlin.solve(batch, road, settings, nodes=nodes)
        return frequency.responses(batch, solution, STATLIN_KMH, info["mean_deflection"])

    fast, direct = statlin.StatlinSettings(), statlin.StatlinSettings(direct=True)
    seconds = median_time(lambda: responses(fast), repeats * 3) / len(batch_designs)
    direct_seconds = median_time(lambda: responses(direct), repeats) / len(batch_designs)
    ours, theirs = responses(fast), responses(direct)
    agreement = max(float(np.max(np.abs(ours[k] / theirs[k] - 1))) for k in KEYS)
    return seconds, direct_seconds, agreement


def _statlin_one(vehicle, road, repeats):
    """Statlin of one design at one speed: its median time [s] and its largest relative error
    on f1..f5 against the converged fixed point (tolerance 1e-10 on the fine grid)."""
    from ridecli.solvers import frequency, statlin
    from ridecli.solvers.batch import build_batch

    batch = build_batch([vehicle], [SPEED], "nonlinear")

    def responses(settings):
        solution, info = statlin.solve(batch, road, settings)
        return frequency.responses(batch, solution, STATLIN_KMH, info["mean_deflection"])

    default = statlin.StatlinSettings()
    seconds = median_time(lambda: responses(default), repeats)
    exact = responses(statlin.StatlinSettings(tolerance=1e-10, grid=frequency.FINE_GRID))
    fast = responses(default)
    return seconds, max(abs(fast[k][0] / exact[k][0] - 1) for k in KEYS)


def run(vehicle, road, dx, baseline, repeats=7):
    """Measure and print the solvers' figures; ``baseline``: B [s]. Returns the figures."""
    from ridecli.responses import road_profiles
    from ridecli.solvers import time as time_solver
    from ridecli.solvers.batch import build_batch

    settings = time_solver.TimeSettings(60.0, 5.0, 1e-3)
    single = build_batch([vehicle], [SPEED], "nonlinear")
    profile = road_profiles(road, time_solver.required_length(single, settings), dx, 0, 1)

    def simulate(batch):
        return time_solver.simulate(batch, profile, dx, np.zeros(batch.size, dtype=int),
                                    settings)

    start = time.perf_counter()
    simulate(single)
    first_call = time.perf_counter() - start
    ours_single = median_time(lambda: simulate(single), repeats)
    batch = build_batch(designs(vehicle, 40, np.random.default_rng(0)), [SPEED], "nonlinear")
    # as many repeats as the single run: a median of 3 moved with one slow call on a shared host
    ours_batch = median_time(lambda: simulate(batch), repeats) / 40
    ours_statlin, statlin_error = _statlin_one(vehicle, road, repeats * 3)
    per_design, direct_per_design, agreement = statlin_batch_figures(
        designs(vehicle, STATLIN_DESIGNS, np.random.default_rng(0)), SPEED, road, repeats)

    print(f"{'case':44s} {'ours [s]':>10s} {'x solve_ivp':>12s}")
    for name, seconds in (("one 60 s nonlinear simulation", ours_single),
                          ("40-design batch, per design (both cores)", ours_batch),
                          ("statlin f1..f5, one design at one speed", ours_statlin),
                          (f"statlin, {STATLIN_DESIGNS}-design batch, per design", per_design)):
        print(f"{name:44s} {seconds:10.5f} {baseline / seconds:12.0f}")
    print(f"time-domain throughput: single {settings.steps / ours_single / 1e6:.2f} M "
          f"steps/s, batch {settings.steps / ours_batch / 1e6:.2f} M system-steps/s (both "
          f"cores)")
    print(f"statlin, one design, error against the converged fixed point: {statlin_error:.1e}")
    print(f"statlin, {STATLIN_DESIGNS}-design batch: the direct solve of every iteration "
          f"(before issue 13) {direct_per_design * 1e3:.3f} ms per design in this run, "
          f"{direct_per_design / per_design:.1f}x ours; the two within {agreement:.0e}")
    print(f"first simulate call in this process (compiled kernel loaded from cache): "
          f"{first_call:.2f} s")
    figures = {"single": ours_single, "batch_per_design": ours_batch, "statlin": ours_statlin,
               "statlin_error": statlin_error, "first_call": first_call,
               "statlin_batch": per_design, "statlin_batch_direct": direct_per_design,
               "statlin_agreement": agreement}
    from ridecli import bench_kernel

    figures.update(bench_kernel.run(vehicle, road, dx, baseline))
    return figures


def problem_rates(baseline, repeats=7):
    """Evaluations per second of a 20-design batch of the optimisation problem (statlin and
    time objective, 60 km/h; statlin also with every vehicle built from its config), printed;
    returns the figures [1/s]."""
    from ridecli import studies
    from ridecli.studies import optimisation

    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
    rates = {}
    for method in ("statlin", "time"):
        problem = optimisation.build_problem(setup, method=method)
        batch = np.random.default_rng(1).uniform(problem.lower, problem.upper,
                                                 (20, len(problem.lower)))
        seconds = median_time(lambda problem=problem, batch=batch: problem.evaluate(batch),
                              repeats if method == "statlin" else 3)
        rates[f"{method}_rate"] = 20 / seconds
        if method == "statlin":  # every design's vehicle built from its config instead
            patcher, problem.patcher = problem.patcher, None
            rates["statlin_built_rate"] = 20 / median_time(
                lambda problem=problem, batch=batch: problem.evaluate(batch), repeats)
            problem.patcher = patcher
    print(f"optimisation problem, 20-design batch: statlin {rates['statlin_rate']:.0f} "
          f"evaluations/s ({baseline * rates['statlin_rate']:.0f}x solve_ivp; "
          f"{rates['statlin_built_rate']:.0f} with every vehicle built from its config), time "
          f"{rates['time_rate']:.1f} evaluations/s ({baseline * rates['time_rate']:.0f}x)")
    return rates
