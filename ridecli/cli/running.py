"""How every command runs: the project's errors as one line on stderr with exit code 1,
Ctrl-C and SIGTERM as interruptions (130, 143), and the output directories it holds released
at its end."""

from __future__ import annotations

import functools

import typer


class Terminated(KeyboardInterrupt):
    """SIGTERM (what a batch scheduler sends), handled like Ctrl-C: checkpoints kept, the
    resume command printed, exit 143 (128 + 15)."""


def _terminate(signum, frame):
    raise Terminated()


def interrupt_code(error):
    """Exit code of an interruption: 143 for SIGTERM, 130 for Ctrl-C."""
    return 143 if isinstance(error, Terminated) else 130


#: Output directories this command holds (``ridecli.output.directories.claim``), released at
#: its end.
_CLAIMS = []


def claim(out):
    """Create, check and lock an output directory before the work starts."""
    from ridecli.output import directories

    directories.claim(out)
    _CLAIMS.append(out)


def reports_errors(command):
    """Turn the project's errors into one line on stderr and exit code 1; SIGTERM into an
    interruption like Ctrl-C (exit 143)."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        import signal

        from ridecli.errors import RideError

        previous = signal.signal(signal.SIGTERM, _terminate)
        try:
            return command(*args, **kwargs)
        except RideError as error:
            typer.echo(f"error: {error}", err=True)
            raise typer.Exit(error.exit_code) from None
        except KeyboardInterrupt as error:
            typer.echo("interrupted", err=True)
            raise typer.Exit(interrupt_code(error)) from None
        finally:
            from ridecli.output import directories

            while _CLAIMS:
                directories.release(_CLAIMS.pop())
            signal.signal(signal.SIGTERM, previous)

    return wrapper
