"""``python -m ridecli.bench``: speed of the solvers against the plain alternative, and of the
commands' start-up against the libraries they stand on.

The baseline is what a user would write: the same assembled model and road, integrated by
``scipy.integrate.solve_ivp`` (RK45, rtol 1e-6). Every ratio is measured in this run; times are
medians over repetitions. The baseline integrates the first ``--baseline-seconds`` of the drive
(default 20 s, three repetitions) and is scaled to 60 s: its cost is proportional to the
simulated time, since the random road keeps the step size statistically the same throughout.

The start-up section (``--only startup``) runs each command in a new interpreter, once to warm
the disk caches (and the compiled kernel's), then five times; the median is held against its
target (issue 10), in seconds and, since hosts differ up to 5x in speed, against a floor: the
bare import of the libraries the command cannot do without, measured in the same run.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from scipy import integrate

from ridecli import config
from ridecli.responses import road_profiles
from ridecli.solvers import frequency, statlin
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch
from ridecli.vehicle import assemble

#: Floors of the start-up section: the imports a command cannot avoid.
FLOORS = {
    "cli": "import typer, rich",
    "numeric": "import numpy, scipy.linalg, yaml, pydantic, typer, rich",
    "config": "import numpy, yaml; from pydantic import BaseModel, ConfigDict, Field, "
              "ValidationError, field_validator, model_validator",
}

#: Start-up cases: label, arguments after the interpreter, target [s], floor and its factor
#: (issue 10; ``import ridecli.config`` has no target there: its floor's 1.5x is ours).
STARTUP_CASES = (
    ("ride --help", ["-m", "ridecli", "--help"], 0.3, "cli", 1.5),
    ("ride simulate --method frequency --damping equivalent --speeds 60",
     ["-m", "ridecli", "simulate", "--method", "frequency", "--damping", "equivalent",
      "--speeds", "60"], 0.8, "numeric", 1.5),
    ("ride simulate (time, one 60 s road)", ["-m", "ridecli", "simulate"], 1.5, None, None),
    ("import ridecli", ["-c", "import ridecli"], 0.3, None, None),
    ("import ridecli.config", ["-c", "import ridecli.config"], None, "config", 1.5),
)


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
    derivative, assembly = reference_derivative(vehicle, profile, dx, speed)
    start = assembly.road_x - assembly.road_x[-1]
    q0 = np.interp(start, np.arange(profile.size) * dx, profile)
    z0 = np.linalg.solve(assembly.stiffness_matrix, assembly.road_stiffness @ q0)
    y0 = np.concatenate((z0, np.zeros_like(z0)))
    times = np.arange(0.0, duration + 0.5 * sample_step, sample_step)
    solution = integrate.solve_ivp(derivative, (0.0, duration), y0, method="RK45", rtol=1e-6,
                                   atol=1e-9, t_eval=times)
    return solution.t, solution.y


def median_time(function, repeats):
    """Median wall time of ``repeats`` calls [s]."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def _designs(vehicle, count, rng):
    """``count`` designs with suspension stiffness and damper parameters drawn within
    Table 2's +-10 % bounds."""
    designs = []
    for _ in range(count):
        links = []
        for link in vehicle.links:
            if link.role == "suspension":
                law = link.damper
                scale = rng.uniform(0.9, 1.1, 4)
                law = dataclasses.replace(law, c1=law.c1 * scale[1], c2=law.c2 * scale[2],
                                          c3=law.c3 * scale[3])
                link = dataclasses.replace(link, stiffness=link.stiffness * scale[0], damper=law)
            links.append(link)
        designs.append(dataclasses.replace(vehicle, links=tuple(links)))
    return designs


def run(baseline_seconds=20.0, repeats=7, baseline_repeats=3, optimise=True):
    """Measure and print the benchmark table; returns the measured figures."""
    vehicle_config, _ = config.load("vehicle")
    vehicle = config.to_vehicle(vehicle_config)
    road_config, _ = config.load("road")
    road = config.to_road(road_config)
    speed = 60.0 / 3.6
    dx = road_config.dx
    settings = time_solver.TimeSettings(60.0, 5.0, 1e-3)
    single = build_batch([vehicle], [speed], "nonlinear")
    profile = road_profiles(road, time_solver.required_length(single, settings), dx, 0, 1)
    road_of = np.zeros(1, dtype=int)

    start = time.perf_counter()
    time_solver.simulate(single, profile, dx, road_of, settings)
    first_call = time.perf_counter() - start
    ours_single = median_time(
        lambda: time_solver.simulate(single, profile, dx, road_of, settings), repeats)

    designs = _designs(vehicle, 40, np.random.default_rng(0))
    batch = build_batch(designs, [speed], "nonlinear")
    road_of_batch = np.zeros(batch.size, dtype=int)
    ours_batch = median_time(
        lambda: time_solver.simulate(batch, profile, dx, road_of_batch, settings), 3)

    statlin_batch = build_batch([vehicle], [speed], "nonlinear")

    def one_statlin():
        solution, info = statlin.solve(statlin_batch, road)
        return frequency.responses(statlin_batch, solution, 55.0, info["mean_deflection"])

    ours_statlin = median_time(one_statlin, repeats * 3)
    statlin_rows = statlin_batch_figures(designs[:STATLIN_DESIGNS], speed, road, repeats)
    reference_settings = statlin.StatlinSettings(tolerance=1e-10, grid=frequency.FINE_GRID)
    solution, info = statlin.solve(statlin_batch, road, reference_settings)
    exact = frequency.responses(statlin_batch, solution, 55.0, info["mean_deflection"])
    fast = one_statlin()
    keys = ("aw_seat", "sws_front", "sws_rear", "dtl_front", "dtl_rear")
    statlin_error = max(abs(fast[k][0] / exact[k][0] - 1) for k in keys)

    baseline = median_time(
        lambda: reference_simulation(vehicle, profile[0], dx, speed, baseline_seconds),
        baseline_repeats) * (60.0 / baseline_seconds)

    steps = settings.steps
    rows = [
        ("one 60 s nonlinear simulation", ours_single, baseline / ours_single, 1000),
        ("40-design batch, per design", ours_batch / 40, baseline / (ours_batch / 40), 8000),
        ("statlin f1..f5 at one speed", ours_statlin, baseline / ours_statlin, 5000),
    ]
    print(f"baseline solve_ivp RK45 rtol 1e-6: {baseline:.1f} s per 60 s of driving "
          f"(median of {baseline_repeats} x {baseline_seconds:g} s, scaled)")
    print(f"{'case':34s} {'ours [s]':>10s} {'ratio':>9s} {'target':>8s}")
    for name, seconds, ratio, target in rows:
        flag = "ok" if ratio >= target else "BELOW"
        print(f"{name:34s} {seconds:10.4f} {ratio:9.0f} {target:>7d}x {flag}")
    print(f"time-domain throughput: single {steps / ours_single / 1e6:.2f} M steps/s, "
          f"batch {40 * steps / ours_batch / 1e6:.2f} M system-steps/s (both cores)")
    print(f"statlin accuracy against a converged fine-grid solution: {statlin_error:.1e} "
          f"(target 1e-3; issue 13: 1e-4)")
    per_design, direct_per_design, agreement = statlin_rows
    flag = "ok" if direct_per_design / per_design >= 8 and per_design <= 4e-4 else "BELOW"
    print(f"statlin, {STATLIN_DESIGNS}-design batch at one speed: {per_design * 1e3:.3f} ms per "
          f"design ({baseline / per_design:.0f}x solve_ivp); the direct solve of every "
          f"iteration (before issue 13) {direct_per_design * 1e3:.3f} ms in this run: "
          f"{direct_per_design / per_design:.1f}x (target >= 8x and <= 0.4 ms; issue 13's "
          f"today: {STATLIN_TODAY * 1e3:g} ms) {flag}; the two within {agreement:.0e}")
    print(f"first simulate call in this process (compiled kernel loaded from cache): "
          f"{first_call:.2f} s")
    figures = {"baseline": baseline, "single": ours_single, "batch": ours_batch,
               "statlin": ours_statlin, "statlin_error": statlin_error,
               "first_call": first_call, "statlin_batch": per_design,
               "statlin_batch_direct": direct_per_design}
    from ridecli import bench_kernel

    figures.update(bench_kernel.run(vehicle, road, dx, baseline))
    if optimise:
        figures.update(optimisation_figures(baseline, repeats))
    return figures


#: Designs of the statlin batch figure (issue 13: batches of 20 or more).
STATLIN_DESIGNS = 20

#: Issue 13's statlin figure before it, per design and speed [s], printed beside ours.
STATLIN_TODAY = 3.4e-3


def statlin_batch_figures(designs, speed, road, repeats):
    """Statlin f1..f5 of a batch of designs at one speed, per design [s], by the low-rank
    update and by the direct solve of every iteration (``StatlinSettings(direct=True)``), and
    the largest relative difference of their f1..f5."""
    batch = build_batch(designs, [speed], "nonlinear")
    nodes = frequency.batch_quadrature(batch, statlin.start_coefficients(batch))

    def responses(settings):
        solution, info = statlin.solve(batch, road, settings, nodes=nodes)
        return frequency.responses(batch, solution, 55.0, info["mean_deflection"])

    fast, direct = statlin.StatlinSettings(), statlin.StatlinSettings(direct=True)
    seconds = median_time(lambda: responses(fast), repeats * 3) / len(designs)
    direct_seconds = median_time(lambda: responses(direct), repeats) / len(designs)
    ours, theirs = responses(fast), responses(direct)
    keys = ("aw_seat", "sws_front", "sws_rear", "dtl_front", "dtl_rear")
    agreement = max(float(np.max(np.abs(ours[k] / theirs[k] - 1))) for k in keys)
    return seconds, direct_seconds, agreement


def optimisation_figures(baseline, repeats):
    """Evaluations per second of a 20-design batch of the optimisation problem (statlin and
    time objective, 60 km/h), and the wall time of the four paper algorithms at the default
    budget (statlin), printed; returns the figures."""
    from ridecli import studies
    from ridecli.algorithms import PAPER_ALGORITHMS
    from ridecli.studies import optimisation

    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
    rates = {}
    for method in ("statlin", "time"):
        problem = optimisation.build_problem(setup, method=method)
        designs = np.random.default_rng(1).uniform(problem.lower, problem.upper, (20, 8))
        seconds = median_time(lambda problem=problem, designs=designs:
                               problem.evaluate(designs), repeats if method == "statlin" else 3)
        rates[method] = 20 / seconds
        if method == "statlin":  # every design's vehicle built from its config instead
            patcher, problem.patcher = problem.patcher, None
            rates["statlin_built"] = 20 / median_time(
                lambda problem=problem, designs=designs: problem.evaluate(designs), repeats)
            problem.patcher = patcher
    print(f"optimisation problem, 20-design batch: statlin {rates['statlin']:.0f} "
          f"evaluations/s ({baseline * rates['statlin']:.0f}x solve_ivp; "
          f"{rates['statlin_built']:.0f} with every vehicle built from its config), time "
          f"{rates['time']:.1f} evaluations/s ({baseline * rates['time']:.0f}x)")
    start = time.perf_counter()
    run = optimisation.optimise(setup, PAPER_ALGORITHMS)
    wall = time.perf_counter() - start
    flag = "ok" if wall < 60 else "ABOVE"
    print(f"ride optimise --algo all (CS, DIRECT, GA, PSO at {run.budget} evaluations "
          f"each, statlin, time-domain check included): {wall:.1f} s (target 60 s) {flag}")
    return {"statlin_rate": rates["statlin"], "statlin_built_rate": rates["statlin_built"],
            "time_rate": rates["time"],
            "optimise_all": wall}


def _wall(arguments, repeats, environment):
    """Median wall time of ``repeats`` runs of the interpreter with ``arguments``, after one
    unmeasured run [s]; a failed run stops the benchmark with its stderr."""
    times = []
    for index in range(repeats + 1):
        start = time.perf_counter()
        run = subprocess.run([sys.executable, *arguments], env=environment,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, check=False)
        if run.returncode != 0:
            raise SystemExit(f"{' '.join(arguments)} failed: {run.stderr.decode()[-400:]}")
        if index:
            times.append(time.perf_counter() - start)
    return float(np.median(times))


def startup(repeats=5):
    """Measure and print the start-up section; returns ``{label: seconds}`` (floors as
    ``floor: <imports>``)."""
    environment = dict(os.environ)  # the children import this very copy of ridecli
    root = str(Path(__file__).resolve().parents[1])
    environment["PYTHONPATH"] = os.pathsep.join(
        [root] + [p for p in environment.get("PYTHONPATH", "").split(os.pathsep) if p])
    floors = {key: _wall(["-c", code], repeats, environment) for key, code in FLOORS.items()}
    figures = {f"floor: {FLOORS[key]}": seconds for key, seconds in floors.items()}
    print(f"start-up, warm, medians of {repeats} (new interpreter each):")
    for key, seconds in floors.items():
        print(f"  floor python -c \"{FLOORS[key]}\": {seconds:.3f} s")
    print(f"  {'case':66s} {'wall [s]':>8s}  target")
    for label, arguments, target, floor, factor in STARTUP_CASES:
        seconds = _wall(arguments, repeats, environment)
        figures[label] = seconds
        limits = [] if target is None else [f"<= {target:g} s"]
        passed = target is not None and seconds <= target
        if floor is not None:
            limits.append(f"<= {factor:g}x floor ({factor * floors[floor]:.3f} s)")
            passed = passed or seconds <= factor * floors[floor]
        verdict = "ok" if passed else "ABOVE"
        print(f"  {label:66s} {seconds:8.3f}  {' or '.join(limits)} {verdict}")
    return figures


def main():
    """Command-line entry point."""
    parser = argparse.ArgumentParser(prog="python -m ridecli.bench", description=__doc__)
    parser.add_argument("--baseline-seconds", type=float, default=20.0,
                        help="simulated time of each baseline run [s] (default 20)")
    parser.add_argument("--repeats", type=int, default=7, help="repetitions of our cases")
    parser.add_argument("--no-optimise", action="store_true",
                        help="skip the optimisation figures (about 40 s)")
    parser.add_argument("--only", choices=("solvers", "startup", "optimisers", "dask"),
                        help="one section: the solvers against solve_ivp, the commands' "
                             "start-up (about 1 min), or every optimiser on the default and "
                             "CEC 2006 problems (ridecli.bench_optimisers; only this way), "
                             "or the Dask executor against local processes "
                             "(ridecli.bench_dask; only this way); default the first two")
    parser.add_argument("--seeds", type=int, default=10, help="seeds of the optimiser section")
    parser.add_argument("--workers", type=int, default=1,
                        help="processes of the optimiser section")
    arguments = parser.parse_args()
    if arguments.only == "optimisers":
        from ridecli.bench_optimisers import benchmark

        print(benchmark(seeds=arguments.seeds, workers=arguments.workers).table())
        return
    if arguments.only == "dask":
        from ridecli.bench_dask import run as dask_run

        dask_run()
        return
    if arguments.only != "startup":
        run(arguments.baseline_seconds, arguments.repeats, optimise=not arguments.no_optimise)
    if arguments.only != "solvers":
        startup()


if __name__ == "__main__":
    main()
