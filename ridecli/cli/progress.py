"""What a command tells its user on stderr besides the result: notes, progress, timings.

Results go to stdout; everything here goes to stderr, so ``ride ... --json | jq`` and
``ride simulate > table.txt`` hold the result alone. On a terminal the optimisers' progress is
a rich display of one bar per algorithm, open while its stage runs; elsewhere (a batch script,
CI, a cluster job) it is one plain line per tenth of an optimiser's budget. ``--quiet``
silences all of it (errors are printed by the command's error handler); ``--verbose`` adds
timings.
"""

from __future__ import annotations

import contextlib
import time

from rich.console import Console

#: Plain progress lines per optimiser run when stderr is not a terminal (one per 10 %).
STEPS = 10


class Reporter:
    """Everything a command writes to stderr but its errors.

    Parameters
    ----------
    quiet : bool
        Write nothing.
    verbose : bool
        Add timings.
    stages : int
        The number of stages :meth:`stage` counts to.
    """

    def __init__(self, quiet=False, verbose=False, stages=0):
        self.quiet, self.verbose, self.stages = quiet, verbose, stages
        self.console = Console(stderr=True)
        self.started = time.perf_counter()
        self._display = None
        self._tasks = {}
        self._reported = {}

    def say(self, text):
        """One line on stderr (not wrapped, so a path stays whole)."""
        if not self.quiet:
            self.console.print(text, markup=False, highlight=False, soft_wrap=True)

    def note(self, text):
        """A remark on the result, ``note: ...``."""
        self.say(f"note: {text}")

    @contextlib.contextmanager
    def timed(self, what):
        """With ``--verbose``, how long the block took: ``time: <what> 0.21 s``."""
        start = time.perf_counter()
        yield
        if self.verbose:
            self.say(f"time: {what} {time.perf_counter() - start:.2f} s")

    def optimiser(self, name, nfev, budget, best, best_feasible):
        """The optimiser's progress callback (:func:`ridecli.studies.optimisation.optimise`)."""
        if self.quiet:
            return
        text = (f"best {best_feasible:.5g}" if best_feasible == best_feasible
                else f"best {best:.5g} (infeasible)")
        if self.console.is_terminal:
            self._bar(name, nfev, budget, text)
            return
        step = min(STEPS, nfev * STEPS // max(budget, 1))
        if step > self._reported.get(name, 0):
            self._reported[name] = step
            timing = (f", {time.perf_counter() - self.started:.1f} s" if self.verbose
                      else "")
            self.say(f"optimise {name}: {100 * nfev // max(budget, 1)}% ({nfev}/{budget} "
                     f"evaluations), {text}{timing}")

    def _bar(self, name, nfev, budget, text):
        """Open the display at its first update; a bar per algorithm."""
        if self._display is None:
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

            self._display = Progress(TextColumn("{task.description}"), BarColumn(),
                                     MofNCompleteColumn(), TextColumn("{task.fields[best]}"),
                                     console=self.console)
            self._display.start()
        if name not in self._tasks:
            self._tasks[name] = self._display.add_task(name, total=budget, best="")
        self._display.update(self._tasks[name], completed=nfev, best=text)

    def close(self):
        """End the progress display of the stage that ended (its last state stays shown)."""
        if self._display is not None:
            self._display.stop()
        self._display, self._tasks, self._reported = None, {}, {}

    def stage(self, index, name, state, seconds):
        """``ride reproduce``'s stage callback: a line as a stage starts and ends."""
        total = f"[{index}/{self.stages}] {name}"
        if state == "start":
            self.say(f"{total} ...")
            return
        self.close()
        timing = f" in {seconds:.1f} s" if self.verbose else ""
        self.say(f"{total} done{timing}" if state == "done" else f"{total} already done")

    def __enter__(self):
        from ridecli.solvers import time as time_solver

        # the kernel's one-time compilation is announced here, silenced by --quiet
        self._announce, time_solver.on_compile = time_solver.on_compile, self.say
        return self

    def __exit__(self, *exception):
        from ridecli.solvers import time as time_solver

        time_solver.on_compile = self._announce
        self.close()
        if self.verbose and exception[0] is None:
            from ridecli.cli import STARTED

            self.say(f"time: total {time.perf_counter() - STARTED:.2f} s (imports included)")
