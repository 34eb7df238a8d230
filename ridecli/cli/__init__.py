"""The ``ride`` command line; the only package that imports typer and rich.

``app.py`` holds the app and registers the commands, which live one module per family
(``simulation.py``: simulate, compare-damping, sweep; ``optimisation.py``: optimise, pareto;
``sensitivity.py``; ``reproduction.py``: reproduce; ``analysis.py``: frf, modes;
``utilities.py``: warmup, road, init; ``damper.py``: the damper sub-app), ``invocation.py``
what they share, ``options.py`` every option, ``render.py`` the tables,
``progress.py`` the notes and progress on stderr, ``running.py`` errors, signals and exit
codes, ``templates.py`` what ``ride init`` writes. Which config field an option sets is
:mod:`ridecli.studies.settings`, shared with the Python API.
"""

import time

#: When this command line started (its imports included), for ``--verbose``'s total [s].
STARTED = time.perf_counter()

from ridecli.cli.app import app, main  # noqa: E402  (after STARTED: their import counts)

__all__ = ["STARTED", "app", "main"]
