"""Memory and work budgets: a request is estimated before anything is allocated for it.

The memory budget is ``min(MEMORY_FRACTION * MemAvailable, MEMORY_CAP)``: half of what the
kernel reports as available (``/proc/meminfo``), so that a run leaves room to the rest of the
machine and to Python's own overhead, and at most 8 GiB, so that on a large host one request
still cannot take everything. Without ``/proc/meminfo`` (not Linux) the cap alone applies.

The work budget refuses only the absurd: more than ``MAX_SYSTEM_STEPS`` RK4 steps summed over
the systems of a run (the kernel does about 2-4e6 system-steps per second and core: 1e12 is
days of computing).

This module is numeric: it imports no config or CLI code.
"""

from __future__ import annotations

import time

from ridecli.errors import SimulationError

#: Fraction of the available memory a run may plan to use [-].
MEMORY_FRACTION = 0.5

#: Largest memory budget whatever the host [bytes].
MEMORY_CAP = 8 * 2**30

#: Largest number of RK4 system-steps a run may ask for [-].
MAX_SYSTEM_STEPS = 1e12


#: How long a reading of the available memory is reused [s]: an optimisation checks its
#: budget at every evaluation, thousands a second, and each reading took about 10 us.
READING_LIFETIME = 1.0

#: The last reading: (time.monotonic() when read [s], bytes or None).
_last_reading = [-float("inf"), None]


def available_memory():
    """Available memory from ``/proc/meminfo`` [bytes], or None where it cannot be read; read
    again once the last reading is :data:`READING_LIFETIME` old."""
    now = time.monotonic()
    if now - _last_reading[0] >= READING_LIFETIME:
        _last_reading[:] = [now, _read_available()]
    return _last_reading[1]


def _read_available():
    """``MemAvailable`` of ``/proc/meminfo`` [bytes], or None where it cannot be read."""
    try:
        with open("/proc/meminfo") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def memory_budget():
    """Bytes a run may plan to allocate: ``min(MEMORY_FRACTION * available, MEMORY_CAP)``."""
    available = available_memory()
    if available is None:
        return MEMORY_CAP
    return int(min(MEMORY_FRACTION * available, MEMORY_CAP))


def size_text(count):
    """A byte count for messages, e.g. ``7.5 GB``."""
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if count >= scale:
            return f"{count / scale:.3g} {unit}"
    return f"{count:.0f} B"


def budget_text():
    """The budget as messages state it."""
    available = available_memory()
    half = "" if available is None else f"half the available {size_text(available)}, "
    return f"the memory budget of {size_text(memory_budget())} ({half}at most " \
           f"{size_text(MEMORY_CAP)})"


def check_memory(what, needed, detail, advice):
    """Refuse a request whose estimate ``needed`` [bytes] exceeds the memory budget.

    Parameters
    ----------
    what : str
        What would be allocated, e.g. ``"the road profiles"``.
    needed : float
        Estimate [bytes].
    detail : str
        How the estimate is made up, e.g. ``"8 realisations x 1e8 samples x 8 bytes"``.
    advice : str
        What to change.
    """
    if needed > memory_budget():
        raise SimulationError(f"{what} would need {size_text(needed)} ({detail}), more than "
                              f"{budget_text()}: {advice}")


def check_work(systems, steps, advice):
    """Refuse a time-method run of more than ``MAX_SYSTEM_STEPS`` system-steps."""
    total = float(systems) * float(steps)
    if total > MAX_SYSTEM_STEPS:
        raise SimulationError(
            f"the time method would integrate {total:.3g} system-steps ({systems} systems x "
            f"{steps:.3g} steps), more than the limit of {MAX_SYSTEM_STEPS:.0e} (days of "
            f"computing): {advice}")
