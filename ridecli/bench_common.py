"""What the sections of ``python -m ridecli.bench`` share: timing by medians, the designs and
batches they time, the numba thread limit of the one-core figures, and the environment of
the interpreters they start (which import this very copy of ridecli).
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

#: The directory holding this copy of the ``ridecli`` package (a clone's root).
ROOT = Path(__file__).resolve().parents[1]

#: Speed of every timed drive [m/s] (60 km/h, the paper's optimisation speed).
SPEED = 60.0 / 3.6


def median_time(function, repeats):
    """Median wall time of ``repeats`` calls [s]."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def interleaved_cpu_times(functions, repeats):
    """Median CPU time of each of ``functions`` over ``repeats`` rounds, each round calling
    every function once [s]: a change of the host's load falls on every function alike
    instead of on the ones timed while it lasted."""
    times = np.empty((repeats, len(functions)))
    for round_times in times:
        for index, function in enumerate(functions):
            start = time.process_time()
            function()
            round_times[index] = time.process_time() - start
    return np.median(times, axis=0)


@contextlib.contextmanager
def one_thread():
    """numba limited to one thread inside the block: the cost on one core."""
    import numba

    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        yield
    finally:
        numba.set_num_threads(threads)


def default_case():
    """The built-in truck, class C road and its sample spacing ``(vehicle, road, dx)``; dx
    [m]."""
    from ridecli import config

    vehicle = config.to_vehicle(config.load("vehicle")[0])
    road_config, _ = config.load("road")
    return vehicle, config.to_road(road_config), road_config.dx


def shipped_vehicle(file_name):
    """The numeric vehicle of a configuration shipped in ``ridecli/configs``."""
    from ridecli import config

    vehicle_config, _ = config.load("vehicle", Path(__file__).parent / "configs" / file_name)
    return config.to_vehicle(vehicle_config)


def designs(vehicle, count, rng):
    """``count`` designs with suspension stiffness and damper parameters drawn within
    Table 2's +-10 % bounds."""
    drawn = []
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
        drawn.append(dataclasses.replace(vehicle, links=tuple(links)))
    return drawn


class BatchCase:
    """A batch of designs at 60 km/h on one road, ready to simulate by the time method.

    Parameters
    ----------
    vehicle : Vehicle
    count : int
        Designs drawn by :func:`designs` (seed 0).
    road : Road
    dx : float
        Road sample spacing [m]
    duration, transient : float
        [s]
    """

    def __init__(self, vehicle, count, road, dx, duration, transient=5.0):
        from ridecli.responses import road_profiles
        from ridecli.solvers import time as time_solver
        from ridecli.solvers.batch import build_batch

        self.solver = time_solver
        self.settings = time_solver.TimeSettings(duration, transient, 1e-3)
        self.batch = build_batch(designs(vehicle, count, np.random.default_rng(0)), [SPEED],
                                 "nonlinear")
        self.profiles = road_profiles(
            road, time_solver.required_length(self.batch, self.settings), dx, 0, 1)
        self.dx = dx

    def run(self):
        """Simulate the batch; the kernel's result."""
        return self.solver.simulate(self.batch, self.profiles, self.dx,
                                    np.zeros(self.batch.size, dtype=int), self.settings)

    def evaluate(self):
        """Simulate the batch and compute its responses (a record longer than the kernel's
        block has its seat statistics accumulated during the simulation)."""
        return self.solver.responses(self.batch, self.run())

    def cpu_seconds(self, repeats):
        """Median CPU time of ``repeats`` simulations [s]."""
        return float(interleaved_cpu_times([self.run], repeats)[0])

    @property
    def system_steps(self):
        """Systems times steps of one simulation."""
        return self.batch.size * self.settings.steps


def child_environment(root=ROOT):
    """This process's environment with ``root`` (default :data:`ROOT`) first on
    ``PYTHONPATH``."""
    environment = dict(os.environ)
    environment["PYTHONPATH"] = os.pathsep.join(
        [str(root)] + [p for p in environment.get("PYTHONPATH", "").split(os.pathsep) if p])
    return environment


def run_python(arguments, environment=None, cwd=None):
    """Run the interpreter with ``arguments`` (its output discarded); its wall time [s]. A
    failed run stops the benchmark with the end of its stderr."""
    start = time.perf_counter()
    run = subprocess.run([sys.executable, *map(str, arguments)],
                         env=child_environment() if environment is None else environment,
                         cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         check=False)
    seconds = time.perf_counter() - start
    if run.returncode != 0:
        raise SystemExit(f"python {' '.join(map(str, arguments))} failed "
                         f"(exit {run.returncode}): {run.stderr.decode()[-400:]}")
    return seconds


def median_wall(arguments, repeats, environment=None):
    """Median wall time of ``repeats`` runs of the interpreter with ``arguments``, after one
    unmeasured run [s]."""
    run_python(arguments, environment)
    return float(np.median([run_python(arguments, environment) for _ in range(repeats)]))
