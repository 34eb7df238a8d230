"""Cost against the work asked, in ``python -m ridecli.bench`` (``--only scaling``; issue 13):
the time kernel's CPU time on one core (numba on one thread) against the simulated duration,
the number of designs and the model's size, each fitted or stated; peak memory against
duration is :mod:`ridecli.bench_memory`'s.

- duration: 40 designs over 15, 30, 60 and 120 s (transient included), simulation and
  responses (a record longer than the kernel's block of 2^16 samples has its seat statistics
  accumulated during the simulation, a shorter one after it: only the two together compare
  across durations), fitted as ``offset + slope T``; linear when every point is within
  :data:`LINEAR_WITHIN` of the fit;
- long drives: the same over 120, 240 and 480 s, every record streamed, fitted alike (stated
  beside the duration figure, whose verdict it does not change);
- designs: 1, 8, 20, 40 and 80 designs of 30 s, fitted as ``overhead + per_design N`` over
  the batches of whole vectors (8 systems and more: the kernel pads a group to a multiple of
  8, and one system alone runs as scalar code, whose cost is stated beside the fit); the
  per-call overhead also measured directly, 40 designs over 20 steps;
- model size: quarter car (2 DOF), truck (7), tandem (8), 40 designs each, in system-steps/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ridecli.bench_common import BatchCase, interleaved_cpu_times, one_thread, shipped_vehicle

#: Largest relative deviation of a point from the straight-line fit for the cost to count as
#: linear: 10 %, the spread of repeated benchmark runs on a shared host (README).
LINEAR_WITHIN = 0.10

#: Simulated durations of the duration figure [s].
DURATIONS = (15.0, 30.0, 60.0, 120.0)

#: Simulated durations of the long drives' figure [s]: each record longer than the kernel's
#: block of 2^16 samples, so all of them streamed (seat statistics accumulated block by block),
#: the regime of long drives; timed in fewer rounds, each round costing ~15 s of CPU.
LONG_DURATIONS = (120.0, 240.0, 480.0)
LONG_REPEATS = 3

#: Batch sizes of the designs figure; the smallest batch of whole vectors fitted.
COUNTS = (1, 8, 20, 40, 80)
VECTOR = 8

#: Vehicles of the model-size figure: label and shipped configuration.
MODELS = (("quarter car", "quarter-car.yaml"), ("truck", "vehicle.yaml"),
          ("tandem", "tandem.yaml"))


@dataclass(frozen=True)
class LinearFit:
    """Least-squares line ``offset + slope x`` through measured costs.

    Attributes
    ----------
    offset : float
        The cost at x = 0 (per call) [s]
    slope : float
        The cost per unit of x [s]
    worst : float
        Largest relative deviation of a measured point from the line [-]
    """

    offset: float
    slope: float
    worst: float

    @property
    def linear(self):
        """Whether every point lies within :data:`LINEAR_WITHIN` of the line."""
        return self.worst <= LINEAR_WITHIN


def linear_fit(x, cost):
    """The least-squares line through ``(x, cost)``, cost [s]."""
    x, cost = np.asarray(x, dtype=float), np.asarray(cost, dtype=float)
    slope, offset = np.polyfit(x, cost, 1)
    worst = float(np.max(np.abs(offset + slope * x - cost) / cost))
    return LinearFit(float(offset), float(slope), worst)


def run(vehicle, road, dx, repeats=5):
    """Measure and print the cost against duration, designs and model size on one core;
    returns the figures."""
    with one_thread():
        return _measure(vehicle, road, dx, repeats)


def _against_duration(vehicle, road, dx, durations, repeats, what):
    """CPU time of 40 designs simulated with their responses over each of ``durations`` [s],
    printed in a line that names the figure by ``what``; the :class:`LinearFit`."""
    cost = interleaved_cpu_times([BatchCase(vehicle, 40, road, dx, duration).evaluate
                                  for duration in durations], repeats)
    fit = linear_fit(durations, cost)
    print(f"  against simulated duration{what}: "
          + ", ".join(f"{d:g} s: {c * 1e3:.0f} ms" for d, c in zip(durations, cost, strict=True))
          + f"; fit {fit.slope * 1e3:.2f} ms per simulated second, "
          f"{fit.offset * 1e3:+.1f} ms per call (worst deviation {fit.worst:.1%})")
    return fit


def _measure(vehicle, road, dx, repeats):
    BatchCase(vehicle, 1, road, dx, 0.02, 0.0).run()  # the kernel loaded
    print("cost against the work asked, one core (CPU time, numba on 1 thread), truck at "
          "60 km/h:")
    by_duration = _against_duration(
        vehicle, road, dx, DURATIONS, repeats, " (40 designs, simulation and responses)")
    by_long_duration = _against_duration(
        vehicle, road, dx, LONG_DURATIONS, min(repeats, LONG_REPEATS),
        ", long drives (every record streamed)")

    cost = interleaved_cpu_times([BatchCase(vehicle, count, road, dx, 30.0).run
                                  for count in COUNTS], repeats)
    vectors = np.asarray(COUNTS) >= VECTOR
    by_designs = linear_fit(np.asarray(COUNTS)[vectors], cost[vectors])
    alone = float(cost[~vectors][0])
    call = BatchCase(vehicle, 40, road, dx, 0.02, 0.0).cpu_seconds(repeats)  # 20 steps
    print("  against designs (30 s each): "
          + ", ".join(f"{n}: {c * 1e3:.0f} ms" for n, c in zip(COUNTS, cost, strict=True))
          + f"; fit over {VECTOR}+ designs {by_designs.slope * 1e3:.2f} ms per design, "
          f"{by_designs.offset * 1e3:+.1f} ms per batch (worst deviation "
          f"{by_designs.worst:.1%}; groups are padded to whole vectors of {VECTOR}); one "
          f"design alone (scalar code) {alone * 1e3:.1f} ms = "
          f"{alone / by_designs.slope:.1f} designs of a batch; per-call overhead measured "
          f"with 20 steps of 40 designs: {call * 1e3:.1f} ms")

    cases = {label: BatchCase(shipped_vehicle(file_name), 40, road, dx, 30.0)
             for label, file_name in MODELS}
    seconds = interleaved_cpu_times([case.run for case in cases.values()], repeats)
    rates = {f"{label} ({case.batch.mass.shape[1]} DOF)": case.system_steps / cost
             for (label, case), cost in zip(cases.items(), seconds, strict=True)}
    print("  against model size (40 designs, 30 s): " + ", ".join(
        f"{label} {rate / 1e6:.2f} M" for label, rate in rates.items()) + " system-steps/s")
    return {"by_duration": by_duration, "by_long_duration": by_long_duration,
            "by_designs": by_designs, "one_design_alone": alone,
            "per_call": call, "by_model": rates}
