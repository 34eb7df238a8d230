"""ride: ride comfort simulation and optimisation of a commercial vehicle."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("ridecli")
except PackageNotFoundError:  # running from a source tree that was not installed
    __version__ = "0.0.0+unknown"
