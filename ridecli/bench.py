"""``python -m ridecli.bench``: the speed of ride against the plain alternative, every figure of
issue 13 in one run, ending with a summary table: figure, the issue's baseline, this run's
value, the goal and the verdict.

The yardstick B is ``scipy.integrate.solve_ivp`` on the same model and road, measured in the
same run (:mod:`ridecli.bench_baseline`); times are medians over repetitions. Sections, each
also alone with ``--only``:

- ``solvers``: our solvers against B, and the time kernel on one core
  (:mod:`ridecli.bench_solvers`, :mod:`ridecli.bench_kernel`);
- ``scaling``: cost against simulated duration, designs and model size, and peak memory
  against duration (:mod:`ridecli.bench_scaling`, :mod:`ridecli.bench_memory`);
- ``commands``: ``ride reproduce`` and ``ride optimise --algo all`` warm, against B; with
  ``--suite`` also the test suite (minutes; :mod:`ridecli.bench_commands`);
- ``startup``: the commands' start-up against their floors (:mod:`ridecli.bench_startup`);
- only with ``--only``: ``optimisers`` (every optimiser on the default and CEC 2006
  problems, :mod:`ridecli.bench_optimisers`) and ``dask`` (:mod:`ridecli.bench_dask`).
"""

from __future__ import annotations

import argparse
import os

#: The sections of a default run, in their order.
SECTIONS = ("solvers", "scaling", "commands", "startup")

#: Sections that need B.
NEEDS_BASELINE = ("solvers", "commands")


def run(sections=SECTIONS, baseline_seconds=20.0, repeats=7, baseline_repeats=3,
        optimise=True, suite=False):
    """Measure and print ``sections`` (and the test suite when ``suite``), then the summary
    table of issue 13's figures; returns the figures.

    Parameters
    ----------
    sections : sequence of str
        Among :data:`SECTIONS`.
    baseline_seconds : float
        Simulated time of each baseline run [s]
    repeats, baseline_repeats : int
        Repetitions of our cases and of the baseline.
    optimise : bool
        Include the optimisation problem's rates and ``ride optimise --algo all``.
    suite : bool
        Time ``python -m pytest -q`` too.
    """
    from ridecli import bench_commands, bench_summary
    from ridecli.bench_common import default_case

    figures = {}
    vehicle, road, dx = default_case()
    load = os.getloadavg()[0]  # the host's load while B is measured, for the summary
    if suite or any(section in NEEDS_BASELINE for section in sections):
        from ridecli import bench_baseline

        figures["baseline"] = bench_baseline.measure(vehicle, road, dx, baseline_seconds,
                                                     baseline_repeats)
        load = max(load, os.getloadavg()[0])
    if "solvers" in sections:
        from ridecli import bench_solvers

        figures.update(bench_solvers.run(vehicle, road, dx, figures["baseline"], repeats))
        if optimise:
            figures.update(bench_solvers.problem_rates(figures["baseline"], repeats))
    if "scaling" in sections:
        from ridecli import bench_memory, bench_scaling

        figures.update(bench_scaling.run(vehicle, road, dx))
        figures.update(bench_memory.run())
    if "commands" in sections:
        figures.update(bench_commands.run(figures["baseline"], optimise))
    if suite:
        figures.update(bench_commands.suite(figures["baseline"]))
    if "startup" in sections:
        from ridecli import bench_startup

        figures.update(bench_startup.run())
    if set(sections) - {"startup"} or suite:
        measured = (f"B measured in this run, load average up to {load:.1f} while it was, "
                    if "baseline" in figures else "")
        print(f"\nissue 13's figures ({measured}{os.getloadavg()[0]:.1f} at the end, "
              f"{os.cpu_count()} cores; a load that changed moves the ratios):")
        print(bench_summary.table(bench_summary.rows(figures)))
    return figures


def parser():
    """The command line's parser."""
    options = argparse.ArgumentParser(prog="python -m ridecli.bench", description=__doc__,
                                      formatter_class=argparse.RawDescriptionHelpFormatter)
    options.add_argument("--baseline-seconds", type=float, default=20.0,
                         help="simulated time of each baseline run [s] (default 20)")
    options.add_argument("--repeats", type=int, default=7, help="repetitions of our cases")
    options.add_argument("--no-optimise", action="store_true",
                         help="skip the optimisation problem's rates and ride optimise")
    options.add_argument("--only", choices=(*SECTIONS, "optimisers", "dask"),
                         help="one section (default: " + ", ".join(SECTIONS) + ")")
    options.add_argument("--suite", action="store_true",
                         help="also time the test suite, python -m pytest -q, in a clean clone "
                         "of this checkout's HEAD (minutes)")
    options.add_argument("--seeds", type=int, default=10, help="seeds of the optimiser section")
    options.add_argument("--workers", type=int, default=1,
                         help="processes of the optimiser section")
    return options


def main():
    """Command-line entry point."""
    arguments = parser().parse_args()
    if arguments.only == "optimisers":
        from ridecli.bench_optimisers import benchmark

        print(benchmark(seeds=arguments.seeds, workers=arguments.workers).table())
        return
    if arguments.only == "dask":
        from ridecli.bench_dask import run as dask_run

        dask_run()
        return
    run((arguments.only,) if arguments.only else SECTIONS, arguments.baseline_seconds,
        arguments.repeats, optimise=not arguments.no_optimise, suite=arguments.suite)


if __name__ == "__main__":
    main()
