"""The studies: each command of ``ride`` as a library function returning a typed result.

One module per study (``simulation``, ``comparison``, ``speed_sweep``, ``optimisation``,
``reproduction``), the setup they run on (``loading``), how evaluations become records
(``records``), the optimisation problem (``problem``), the result types (``results``) and what
each command writes (``writers``). The names below are the ones the CLI and the API call.
"""

from ridecli.studies.comparison import compare_damping, compare_damping_figures, paired_ratio
from ridecli.studies.loading import (
    SWEEP_DEFAULTS,
    Setup,
    check_checkpoint_folder,
    check_record,
    load_resolved,
    load_setup,
)
from ridecli.studies.simulation import road_profile, simulate
from ridecli.studies.speed_sweep import TABLE4_TERMS, fall_ratio, sweep

__all__ = ["SWEEP_DEFAULTS", "TABLE4_TERMS", "Setup", "check_checkpoint_folder", "check_record",
           "compare_damping", "compare_damping_figures", "fall_ratio", "load_resolved",
           "load_setup", "paired_ratio", "road_profile", "simulate", "sweep"]
