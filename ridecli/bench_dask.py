"""``python -m ridecli.bench --only dask``: what a Dask cluster costs and gives (issue 14).

Three figures, each measured in this run: the overhead of one Dask task (a task that does
nothing, on a local cluster of one worker process: submit, schedule, run, gather), the cost
of one design by statlin and by the time method (the paper's optimisation problem at 60 km/h,
in this process), and the throughput of a batch on 1 and 2 Dask workers and on 1 and 2 local
processes (``--workers``), as a ratio against the serial run of the same batch. The numbers
feed docs/scaling.md's predictions.
"""

from __future__ import annotations

import numpy as np

from ridecli.bench_common import median_time

#: Designs per measured batch, by method: a population of ``ride optimise`` (40) and a
#: batch of the time method long enough (about 2 s serial) for the per-batch overhead to show.
BATCH = {"statlin": 40, "time": 16}

#: Tasks of the overhead measurement, and the repetitions of each timing (median).
OVERHEAD_TASKS = 200
REPEATS = 3


class NullProblem:
    """A problem that costs nothing: ``evaluate`` returns zeros (the overhead's task)."""

    def evaluate(self, designs):
        """One zero per design."""
        return (np.zeros(len(designs)),)


def task_overhead(executor):
    """Seconds per task of :data:`OVERHEAD_TASKS` empty tasks on ``executor``'s cluster,
    submitted at once (the scheduler's pipelined cost) and one after the other (a round
    trip, what a batch of one task pays)."""
    from ridecli.algorithms.dask_executor import evaluate_chunk

    client, name = executor.client, executor.name
    chunk = np.zeros((2, 1))

    def pipelined():
        client.gather(client.map(evaluate_chunk, [name] * OVERHEAD_TASKS,
                                 [chunk] * OVERHEAD_TASKS, pure=False))

    def round_trips():
        for _ in range(20):
            client.submit(evaluate_chunk, name, chunk, pure=False).result()

    pipelined()  # the first tasks import the task's module on the worker
    return (median_time(pipelined, REPEATS) / OVERHEAD_TASKS,
            median_time(round_trips, REPEATS) / 20)


def throughput(problem, designs, workers):
    """Seconds of one batch by each executor: serial, ``processes`` and ``dask`` (a local
    cluster) with 1 and 2 workers; each executor is started (and warmed by one batch) first.
    """
    from ridecli.algorithms.executors import SerialExecutor, make_executor

    serial = SerialExecutor()
    serial.evaluate(problem, designs)  # the kernel compiled or loaded, in this process
    seconds = {"serial": median_time(lambda: serial.evaluate(problem, designs), REPEATS)}
    for kind in ("processes", "dask"):
        for count in workers:
            executor = (make_executor(problem, "processes", count) if kind == "processes"
                        else make_executor(problem, "dask", count))
            try:
                executor.evaluate(problem, designs)
                seconds[f"{kind} {count}"] = median_time(
                    lambda executor=executor: executor.evaluate(problem, designs), REPEATS)
            finally:
                executor.close()
    return seconds


def run(workers=(1, 2)):
    """Measure and print the Dask section; returns the figures."""
    from ridecli import studies
    from ridecli.algorithms.dask_executor import DaskExecutor
    from ridecli.studies import optimisation

    executor = DaskExecutor(NullProblem(), workers=1)
    try:
        pipelined, round_trip = task_overhead(executor)
    finally:
        executor.close()
    print(f"dask task overhead (local cluster, 1 worker): {pipelined * 1e3:.2f} ms per task "
          f"submitted together, {round_trip * 1e3:.2f} ms per round trip")
    figures = {"task_overhead": pipelined, "round_trip": round_trip}
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
    print(f"{'batch':28s} {'serial [s]':>10s} " + " ".join(
        f"{kind + ' ' + str(count):>12s}" for kind in ("processes", "dask")
        for count in workers) + "   (speed-up against serial)")
    for method, size in BATCH.items():
        problem = optimisation.build_problem(setup, method=method)
        designs = np.random.default_rng(1).uniform(problem.lower, problem.upper,
                                                   (size, len(problem.lower)))
        seconds = throughput(problem, designs, workers)
        figures[method] = {"per_design": seconds["serial"] / size, **seconds}
        print(f"{f'{method}, {size} designs':28s} {seconds['serial']:10.3f} " + " ".join(
            f"{seconds['serial'] / seconds[f'{kind} {count}']:11.2f}x"
            for kind in ("processes", "dask") for count in workers))
    print(f"per design (serial): statlin {figures['statlin']['per_design'] * 1e3:.2f} ms, "
          f"time {figures['time']['per_design'] * 1e3:.1f} ms; this machine has 2 cores, "
          "shared with other jobs while measured")
    return figures
