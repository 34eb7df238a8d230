"""The ``ride`` command line; the only package that imports typer and rich.

``app.py`` holds the commands, ``options.py`` every option, ``render.py`` the tables,
``progress.py`` the notes and progress on stderr, ``running.py`` errors, signals and exit
codes, ``templates.py`` what ``ride init`` writes. Which config field an option sets is
:mod:`ridecli.studies.settings`, shared with the Python API.
"""

import time

#: When this command line started (its imports included), for ``--verbose``'s total [s].
STARTED = time.perf_counter()

from ridecli.cli.app import app, main  # noqa: E402  (after STARTED: their import counts)

__all__ = ["STARTED", "app", "main"]
