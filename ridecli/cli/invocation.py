"""What the commands of one ``ride`` invocation share: ``--quiet`` and ``--verbose``, the
reporter on stderr, the results console, the JSON on stdout and the ``--resume`` refusal.

Their names keep the leading underscore of the commands' helpers: no API, only for
``ridecli.cli``'s command modules.
"""

from __future__ import annotations

import sys

import typer

from ridecli.studies import settings

#: ``--quiet`` and ``--verbose`` of this invocation (options of ``ride`` itself, before the
#: command, so that every command has them alike).
_OUTPUT = {"quiet": False, "verbose": False}


def _reporter(stages=0):
    """The stderr side of this command (notes, progress, timings)."""
    from ridecli.cli.progress import Reporter

    return Reporter(_OUTPUT["quiet"], _OUTPUT["verbose"], stages)


def _console():
    """The console of the results: stdout at its real width (``COLUMNS``, the terminal's, or
    80 when there is none)."""
    from rich.console import Console

    return Console()


def _refuse_with_resume(command, record, arguments):
    """With ``--resume`` every setting comes from the run's record: refuse any other given."""
    given = settings.given_settings(command, arguments)
    if given:
        raise typer.BadParameter(f"--resume takes every setting from {record}; drop "
                                 f"{', '.join(given)}")


def _json(document):
    from ridecli.output import storage

    sys.stdout.write(storage.json_text(document))
