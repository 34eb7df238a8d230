"""What the compiled kernel does once per step of a group (numba): the recorded responses
of its lanes and the check that their states stay bounded.

Imported only by :mod:`ridecli.solvers.kernel`, whose ``_advance`` calls these with its
group's arrays (lanes last).
"""

from __future__ import annotations

import numba

from ridecli.solvers.lanes import products


@numba.njit(inline="always")
def stop_diverged(step, bad, alive, system, status, z, v):
    """Lanes whose state left the bounds: status = the step after which it did, state reset to
    rest (so that the other lanes go on); True when no lane is alive any more."""
    any_alive = False
    for lane in range(system.size):
        if bad[lane]:
            if alive[lane]:
                status[system[lane]] = step + 1
                alive[lane] = False
            for c in range(z.shape[0]):
                z[c, lane] = 0.0
                v[c, lane] = 0.0
        any_alive |= alive[lane]
    return not any_alive


@numba.njit(inline="always")
def record(sample, work, n, slope, runs, scale, lift, system, alive, keep, total,
           total_square, lifted, lifts, observed, acc_out, history, width):
    """The occupant's acceleration, the monitors' sums and, if kept, the history of the
    record's ``sample`` (after the transient) of each lane, from the step's first stage;
    ``observed`` (1 + monitors, lanes) receives the occupant's acceleration and the
    monitors' deflections."""
    monitors = scale.shape[0]
    products(observed, 0, slope, runs[3], width)
    products(observed, 1, work, runs[2], width)
    for lane in range(width):
        lifted[lane] = False
        if alive[lane]:
            acc_out[system[lane], sample] = observed[0, lane]
    for k in range(monitors):
        if keep:
            for lane in range(width):
                if alive[lane]:
                    history[system[lane], n + k, sample] = observed[1 + k, lane]
        for lane in range(width):
            scaled = observed[1 + k, lane] * scale[k, lane]
            total[k, lane] += scaled
            total_square[k, lane] += scaled * scaled
            lifted[lane] |= lift[k, lane] and scaled > 1.0
    for lane in range(width):
        if lifted[lane]:
            lifts[lane] += 1
    if keep:
        contacts = history.shape[1] - n - monitors
        for lane in range(width):
            if alive[lane]:
                b = system[lane]
                for c in range(n):
                    history[b, c, sample] = work[c, lane]
                for i in range(contacts):
                    history[b, n + monitors + i, sample] = work[2 * n + i, lane]
