"""The time kernel's part of ``python -m ridecli.bench``: its throughput per core and its cost
against the work asked (issue 13).

Every time here is CPU time of the process (``time.process_time``) with numba limited to one
thread, so that a loaded, shared host changes it little: it is the cost on one core. Figures:

- throughput: system-steps per second of the 40-design batch (truck, 60 s);
- against simulated duration: seconds per simulated second at 15, 30 and 60 s (linear when
  they are equal);
- against the number of designs: 1 to 80 designs of 30 s, fitted as ``a + b N`` (``b`` the
  cost of one design), and the per-call overhead: 40 designs over 20 steps;
- against model size: quarter car (2 DOF), truck (7), tandem (8), 40 designs each;
- peak memory against duration: tracemalloc's peak of one design's simulation and responses
  at 30, 60 and 120 s, in bytes per simulated second (bounded when it falls with duration).
"""

from __future__ import annotations

import time
import tracemalloc
from pathlib import Path

import numpy as np

#: Figures of issue 13 on its host ("today"), printed beside ours: the kernel's
#: system-steps per second per core and the 40-design batch's ratio to solve_ivp.
ISSUE_THROUGHPUT = 1.9e6
ISSUE_BATCH_RATIO = 3400
#: Goals of issue 13.
GOAL_THROUGHPUT = 5e6
GOAL_BATCH_RATIO = 8000

#: Vehicles of the model-size figure: label and shipped configuration.
MODELS = (("quarter car", "quarter-car.yaml"), ("truck", "vehicle.yaml"),
          ("tandem", "tandem.yaml"))


def _vehicle(file_name):
    """The numeric vehicle of a shipped configuration."""
    from ridecli import config

    vehicle_config, _ = config.load("vehicle", Path(__file__).parent / "configs" / file_name)
    return config.to_vehicle(vehicle_config)


class _Case:
    """A batch of designs at 60 km/h on one road, ready to simulate."""

    def __init__(self, vehicle, count, road, dx, duration, transient=5.0):
        from ridecli.bench import _designs
        from ridecli.responses import road_profiles
        from ridecli.solvers import time as time_solver
        from ridecli.solvers.batch import build_batch

        self.solver = time_solver
        self.settings = time_solver.TimeSettings(duration, transient, 1e-3)
        self.batch = build_batch(_designs(vehicle, count, np.random.default_rng(0)),
                                 [60.0 / 3.6], "nonlinear")
        self.profiles = road_profiles(
            road, time_solver.required_length(self.batch, self.settings), dx, 0, 1)
        self.dx = dx

    def run(self):
        """Simulate the batch; the kernel's result."""
        return self.solver.simulate(self.batch, self.profiles, self.dx,
                                    np.zeros(self.batch.size, dtype=int), self.settings)

    def cpu_seconds(self, repeats):
        """Median CPU time of ``repeats`` simulations [s]."""
        times = []
        for _ in range(repeats):
            start = time.process_time()
            self.run()
            times.append(time.process_time() - start)
        return float(np.median(times))

    @property
    def system_steps(self):
        """Systems times steps of one simulation."""
        return self.batch.size * self.settings.steps


def _peak_bytes(case):
    """tracemalloc's peak over one simulation and its responses [bytes]."""
    tracemalloc.start()
    try:
        case.solver.responses(case.batch, case.run())
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def run(vehicle, road, dx, baseline, repeats=3):
    """Measure and print the kernel's figures; ``baseline``: solve_ivp's seconds per 60 s of
    driving measured in the same run [s]. Returns the figures."""
    import numba

    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        figures = _measure(vehicle, road, dx, baseline, repeats)
    finally:
        numba.set_num_threads(threads)
    return figures


def _measure(vehicle, road, dx, baseline, repeats):
    batch = _Case(vehicle, 40, road, dx, 60.0)
    batch.run()  # the kernel loaded or compiled
    seconds = batch.cpu_seconds(repeats)
    throughput = batch.system_steps / seconds
    ratio = baseline / (seconds / 40)
    print("time kernel, one core (CPU time, numba on 1 thread), truck at 60 km/h:")
    print(f"  throughput of a 40-design batch: {throughput / 1e6:.2f} M system-steps/s "
          f"(issue 13: {ISSUE_THROUGHPUT / 1e6:.1f} M, goal {GOAL_THROUGHPUT / 1e6:.0f} M) "
          f"{'ok' if throughput >= GOAL_THROUGHPUT else 'BELOW'}")
    print(f"  per design on one core: {seconds / 40 * 1e3:.2f} ms, {ratio:.0f}x solve_ivp "
          f"(issue 13: {ISSUE_BATCH_RATIO}x on two cores, goal {GOAL_BATCH_RATIO}x)")
    figures = {"kernel_throughput": throughput, "kernel_batch_ratio": ratio}

    durations = (15.0, 30.0, 60.0)
    per_second = []
    for duration in durations:
        case = _Case(vehicle, 40, road, dx, duration)
        per_second.append(case.cpu_seconds(repeats) / duration)
    spread = max(per_second) / min(per_second) - 1.0
    print("  against simulated duration (40 designs): "
          + ", ".join(f"{d:g} s: {s * 1e3:.2f} ms" for d, s in zip(durations, per_second,
                                                                    strict=True))
          + f" per simulated second (spread {spread:.0%}; linear when ~0)")
    figures["cost_per_simulated_second"] = dict(zip(durations, per_second, strict=True))

    counts = np.array([1, 10, 20, 40, 80])
    cost = np.array([_Case(vehicle, int(count), road, dx, 30.0).cpu_seconds(repeats)
                     for count in counts])
    slope, overhead = np.polyfit(counts, cost, 1)
    worst = np.max(np.abs(overhead + slope * counts - cost) / cost)
    call = _Case(vehicle, 40, road, dx, 0.02, 0.0).cpu_seconds(repeats)  # 20 steps
    print("  against designs (30 s each): "
          + ", ".join(f"{c}: {s * 1e3:.0f} ms" for c, s in zip(counts, cost, strict=True))
          + f"; fit {overhead * 1e3:.1f} ms + {slope * 1e3:.2f} ms per design (worst "
          f"deviation {worst:.0%}: groups are padded to whole vectors of 8 systems, one "
          f"system alone runs as scalar code); per-call overhead measured with 20 steps of "
          f"40 designs: {call * 1e3:.1f} ms")
    figures["per_call"] = call
    figures["per_design"] = slope

    sizes = []
    for label, file_name in MODELS:
        case = _Case(_vehicle(file_name), 40, road, dx, 30.0)
        rate = case.system_steps / case.cpu_seconds(repeats)
        sizes.append(f"{label} ({case.batch.mass.shape[1]} DOF) {rate / 1e6:.2f} M")
        figures[f"throughput_{label.replace(' ', '_')}"] = rate
    print("  against model size (40 designs, system-steps/s): " + ", ".join(sizes))

    memory = []
    for duration in (30.0, 60.0, 120.0):
        peak = _peak_bytes(_Case(vehicle, 1, road, dx, duration))
        memory.append(peak / duration)
        figures[f"peak_bytes_{duration:g}s"] = peak
    print("  peak memory of one design, simulation and responses: "
          + ", ".join(f"{d:g} s: {b / 1e3:.0f} kB" for d, b in zip(
              (30, 60, 120), memory, strict=True))
          + " per simulated second (proportional to the duration: the occupant's "
          "acceleration is kept whole for its spectrum)")
    return figures
