"""The project's exception types; ``cli.py`` maps them to exit codes."""


class RideError(Exception):
    """Base class of every error that ``ride`` reports to the user without a traceback."""

    exit_code = 1


class ConfigError(RideError):
    """A configuration file, a ``--set`` override or an input file is invalid."""


class ModelError(RideError):
    """A vehicle description cannot be assembled into a consistent model."""


class SimulationError(RideError):
    """A simulation diverged or produced non-finite values."""
