"""The studies: each command of ``ride`` as a library function returning a typed result.

One module per study (``simulation``, ``comparison``, ``speed_sweep``, ``optimisation``,
``reproduction``), the setup they run on (``loading``), which config field each option sets
(``settings``), how evaluations become records (``records``), the optimisation problem
(``problem``), the result types (``results``) and what each command writes (``writers``).
The names below are the ones the CLI and the API call; each is imported on first use, so that
importing one light module of the package (``settings``) does not load the numerics.
"""

import importlib

#: Public name -> the module of this package that defines it.
_HOMES = {
    "SWEEP_DEFAULTS": "loading", "Setup": "loading", "check_checkpoint_folder": "loading",
    "check_record": "loading", "load_resolved": "loading", "load_setup": "loading",
    "road_profile": "simulation", "simulate": "simulation",
    "compare_damping": "comparison", "compare_damping_figures": "comparison",
    "paired_ratio": "comparison",
    "TABLE4_TERMS": "speed_sweep", "fall_ratio": "speed_sweep", "sweep": "speed_sweep",
}

__all__ = sorted(_HOMES)


def __getattr__(name):
    if name in _HOMES:
        return getattr(importlib.import_module(f"ridecli.studies.{_HOMES[name]}"), name)
    raise AttributeError(f"module 'ridecli.studies' has no attribute {name!r}")
