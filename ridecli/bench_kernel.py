"""The time kernel's throughput per core, in ``python -m ridecli.bench`` (issue 13).

The time is CPU time of the process (``time.process_time``) with numba limited to one thread,
so that a loaded, shared host changes it little: it is the cost on one core. Figures: the
system-steps per second of the 40-design batch (truck, 60 s at 60 km/h), and its cost per
design as a ratio to solve_ivp's B measured in the same run. Its cost against the work asked
is :mod:`ridecli.bench_scaling`'s.
"""

from __future__ import annotations

from ridecli.bench_common import BatchCase, one_thread


def run(vehicle, road, dx, baseline, repeats=3):
    """Measure and print the kernel's figures; ``baseline``: B [s]. Returns the figures."""
    batch = BatchCase(vehicle, 40, road, dx, 60.0)
    with one_thread():
        batch.run()  # the kernel loaded or compiled
        seconds = batch.cpu_seconds(repeats)
    throughput = batch.system_steps / seconds
    ratio = baseline / (seconds / 40)
    print(f"time kernel, one core (CPU time, numba on 1 thread), 40-design batch of the "
          f"truck at 60 km/h: {throughput / 1e6:.2f} M system-steps/s, {seconds / 40 * 1e3:.2f}"
          f" ms per design, {ratio:.0f}x solve_ivp")
    return {"kernel_throughput": throughput, "kernel_batch_ratio": ratio}
