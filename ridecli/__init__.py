"""ride: ride comfort simulation and optimisation of a commercial vehicle.

The public API (``docs/api.md``): the commands as functions returning typed results, loaded on
first use so that ``import ridecli`` stays light (neither numpy-heavy modules nor pydantic).
"""

from importlib import import_module

#: Public name -> the module that defines it.
_EXPORTS = {
    "load_vehicle": "ridecli.api",
    "load_road": "ridecli.api",
    "simulate": "ridecli.api",
    "compare_damping": "ridecli.api",
    "sweep": "ridecli.api",
    "optimise": "ridecli.api",
    "pareto": "ridecli.api",
    "suspension_problem": "ridecli.api",
    "sensitivity": "ridecli.api",
    "SensitivityResult": "ridecli.studies.sensitivity",
    "Problem": "ridecli.api",
    "Result": "ridecli.studies.results",
    "SimulationResult": "ridecli.studies.results",
    "ComparisonResult": "ridecli.studies.results",
    "SweepResult": "ridecli.studies.results",
    "OptimisationResult": "ridecli.studies.optimisation_results",
    "OptimiseResult": "ridecli.studies.optimisation_results",
    "ParetoResult": "ridecli.studies.pareto_results",
    "frf": "ridecli.api",
    "FrequencyResponseResult": "ridecli.studies.frequency_response",
    "modes": "ridecli.api",
    "ModesResult": "ridecli.studies.modes",
    "damper_fit": "ridecli.api",
    "damper_plot": "ridecli.api",
    "DamperFitResult": "ridecli.studies.damper_results",
    "DamperPlotResult": "ridecli.studies.damper_results",
    "ConfigError": "ridecli.errors",
    "RideError": "ridecli.errors",
}

__all__ = ["__version__", *_EXPORTS]


def _version():
    """The installed distribution's version (importlib.metadata costs 50 ms: on first use)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("ridecli")
    except PackageNotFoundError:  # running from a source tree that was not installed
        return "0.0.0+unknown"


def __getattr__(name):
    """Import a public name's module on first use (PEP 562)."""
    if name == "__version__":
        globals()[name] = value = _version()
        return value
    if name not in _EXPORTS:
        raise AttributeError(f"module 'ridecli' has no attribute {name!r}")
    value = getattr(import_module(_EXPORTS[name]), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)
