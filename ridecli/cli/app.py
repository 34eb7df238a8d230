"""The ``ride`` app: its own options, its commands registered in order, the entry point.

Heavy modules (numpy, scipy, numba, pydantic) are imported inside the commands so that
``ride --help`` answers at once. Results go to stdout; notes, progress and "wrote" lines to
stderr (:mod:`ridecli.cli.progress`).
"""

from __future__ import annotations

import sys
from typing import Annotated

import typer

from ridecli.cli import (
    analysis,
    optimisation,
    options,
    reproduction,
    sensitivity,
    simulation,
    utilities,
)
from ridecli.cli.damper import damper_app
from ridecli.cli.invocation import _OUTPUT

app = typer.Typer(
    name="ride",
    help=options.help_text(
        "Ride comfort simulation and suspension optimisation of a commercial vehicle "
        "(He et al., Shock and Vibration 2019). Configs are YAML; speeds are km/h, all other "
        "quantities SI. Results go to stdout, notes and progress to stderr. Exit codes: 0 "
        "success, 1 bad input or failed run, 2 bad usage, 130 Ctrl-C, 143 SIGTERM."),
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    rich_markup_mode="rich",
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value):
    """``--version``: print it and stop."""
    if value:
        from ridecli import __version__

        typer.echo(f"ride {__version__}")
        raise typer.Exit()


@app.callback()
def _ride(
    version: Annotated[bool, typer.Option(
        "--version", callback=_version, is_eager=True, help="Print ride's version and exit.",
        metavar="")] = False,
    quiet: options.QuietOption = False,
    verbose: options.VerboseOption = False,
):
    """Options of every command, given before it."""
    _OUTPUT.update(quiet=quiet, verbose=verbose and not quiet)


#: The commands, in the order ``ride --help`` lists them; each parses its options, calls one
#: study function and renders its result.
app.command()(simulation.simulate)
app.command("compare-damping")(simulation.compare_damping)
app.command("optimise")(optimisation.optimise_command)
app.command()(simulation.sweep)
app.command()(reproduction.reproduce)
app.command()(sensitivity.sensitivity)
app.command("pareto")(optimisation.pareto_command)
app.command()(analysis.frf)
app.command()(analysis.modes)
app.command()(utilities.warmup)
app.command()(utilities.road)
app.command()(utilities.init)

app.add_typer(damper_app, name="damper")


#: The options of ``ride`` itself, also accepted after the command (``ride simulate -q``).
_GLOBAL_FLAGS = ("-q", "--quiet", "-v", "--verbose")

#: Narrowest table width: below it a number cell could not be printed whole.
MIN_COLUMNS = 20


def _arguments(argv):
    """The command line with the global flags moved before the command (what they are, in any
    place; an argument after ``--`` is left alone)."""
    end = argv.index("--") if "--" in argv else len(argv)
    flags = [a for a in argv[:end] if a in _GLOBAL_FLAGS]
    return flags + [a for a in argv[:end] if a not in _GLOBAL_FLAGS] + argv[end:]


def _columns():
    """A ``COLUMNS`` that is not a width of at least :data:`MIN_COLUMNS` (``0``, ``abc``) is
    dropped (the terminal's width, or 80, is used); a narrower one is widened to it, so that
    tables and help never come out empty or with a number cut."""
    import os

    text = os.environ.get("COLUMNS")
    if text is None:
        return
    try:
        width = int(text)
    except ValueError:
        width = 0
    if width <= 0:
        del os.environ["COLUMNS"]
    elif width < MIN_COLUMNS:
        os.environ["COLUMNS"] = str(MIN_COLUMNS)


def main():
    """Console-script entry point: the command, then the process's end (:func:`_exit_now`)."""
    _columns()
    try:
        app(args=_arguments(sys.argv[1:]))
    except SystemExit as stop:
        _exit_now(stop.code)
    _exit_now(0)


def _exit_now(code):
    """End the process with exit ``code`` (None: 0; a message: printed, 1, as ``sys.exit``
    does) once the exit handlers have run and stdout and stderr are flushed, without the
    interpreter's teardown of every module and object: 0.15-0.45 s after a command that
    loaded numpy, numba and matplotlib, longer than many commands' work (issue 13). Every
    output file is closed by then (written atomically, ``ridecli.output.storage``). While
    another thread still runs (none does when a command has returned), the interpreter ends
    as usual, waiting for it."""
    import atexit
    import os
    import threading

    if code is None:
        code = 0
    elif not isinstance(code, int):
        print(code, file=sys.stderr)
        code = 1
    if any(thread.is_alive() and not thread.daemon for thread in threading.enumerate()
           if thread is not threading.main_thread()):
        raise SystemExit(code)
    atexit._run_exitfuncs()  # what the interpreter's exit would run (multiprocessing's, ...)
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # the reader has gone (``| head``) or it is closed
            pass
    os._exit(code)
