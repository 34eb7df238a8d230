"""The ``ride`` command line; the only package that imports typer and rich.

``app.py`` holds the commands, ``options.py`` every option and the option -> config field
table, ``render.py`` the tables, ``progress.py`` the notes and progress on stderr,
``templates.py`` what ``ride init`` writes.
"""

from ridecli.cli.app import app, main

__all__ = ["app", "main"]
