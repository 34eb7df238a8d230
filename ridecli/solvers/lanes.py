"""A group of systems as the lanes of vectors, for the compiled kernel (numba).

Imported only by :mod:`ridecli.solvers.kernel`. The per-system arrays of a batch are gathered
for a group's systems with the lanes last (:func:`gather`), and every linear combination the
kernel evaluates per stage (the accelerations, the dampers' relative velocities) or per step
(the occupant's acceleration, the monitors' deflections) is a sparse product over the rows
of a lane array, evaluated as runs of :data:`TERMS` terms (:func:`term_runs`,
:func:`products`): one loop over the lanes per run instead of one per matrix entry, the sum
held in a register, so that a step of the truck runs about 150 lane loops instead of 450.

The terms of each output are added in the order of their source rows, from +0.0, skipping
the sources whose coefficient is zero on every lane and padding the last run with zero
coefficients on a row of zeros: an exact +0.0 term, and a skipped term is a zero product.
Neither changes a sum of finite values by a bit (a sum that starts at +0.0 is never -0.0, and
x + 0 = x), so a lane's results do not depend on the other lanes of its group, and they are
the dense sums' of the kernel before this module, bit for bit (its triplets are in ascending
column order, as ``numpy.nonzero`` gives them).
"""

from __future__ import annotations

import numba
import numpy as np

#: Terms of one run: one loop over the lanes adds this many products to its output.
TERMS = 4


@numba.njit
def gather(array, system):
    """``array`` (B, ...) gathered for the systems of a group: (product of ..., lanes)."""
    flat = array.reshape(array.shape[0], -1)
    out = np.empty((flat.shape[1], system.size), dtype=array.dtype)
    for lane in range(system.size):
        for k in range(flat.shape[1]):
            out[k, lane] = flat[system[lane], k]
    return out


@numba.njit
def _used(coefficients, target, source):
    """Whether a lane has a nonzero (or not a number) coefficient of ``source`` in
    ``target``."""
    for lane in range(coefficients.shape[2]):
        if coefficients[target, source, lane] != 0.0:
            return True
    return False


@numba.njit
def term_runs(coefficients, zero):
    """The runs of a sparse product from its dense coefficients (targets, sources, lanes).

    Each output row gets at least one run; its first is marked fresh (the sum starts from
    +0.0, the others add to it). ``zero``: a source row that is zero on every lane, the
    padding of a run's unused terms.

    Returns
    -------
    tuple
        ``target`` (R,) output row of each run, ``fresh`` (R,) bool, ``sources`` (R, TERMS)
        source rows, ``values`` (R, TERMS, lanes) their coefficients.
    """
    targets, sources, width = coefficients.shape
    count = 0
    for t in range(targets):
        used = 0
        for s in range(sources):
            used += _used(coefficients, t, s)
        count += max(1, -(-used // TERMS))
    target = np.empty(count, dtype=np.int64)
    fresh = np.zeros(count, dtype=np.bool_)
    source_rows = np.full((count, TERMS), zero, dtype=np.int64)
    values = np.zeros((count, TERMS, width))
    run = -1
    for t in range(targets):
        start = run + 1
        filled = TERMS  # the current run is full: the next term opens one
        for s in range(sources):
            if not _used(coefficients, t, s):
                continue
            if filled == TERMS:
                run += 1
                target[run] = t
                filled = 0
            source_rows[run, filled] = s
            values[run, filled, :] = coefficients[t, s, :]
            filled += 1
        if run < start:  # no term: one run of zeros
            run += 1
            target[run] = t
        fresh[start] = True
    return target, fresh, source_rows, values


@numba.njit(inline="always")
def products(out, offset, source, runs, width):
    """``out[offset + target]`` of each run: its sum so far (+0.0 when fresh) plus its
    terms, ``values * source[sources]`` on every lane, left to right."""
    target, fresh, source_rows, values = runs
    for run in range(target.size):
        row = offset + target[run]
        keep = not fresh[run]
        s0, s1 = source_rows[run, 0], source_rows[run, 1]
        s2, s3 = source_rows[run, 2], source_rows[run, 3]
        for lane in range(width):
            total = out[row, lane] if keep else 0.0
            out[row, lane] = (total + values[run, 0, lane] * source[s0, lane]
                              + values[run, 1, lane] * source[s1, lane]
                              + values[run, 2, lane] * source[s2, lane]
                              + values[run, 3, lane] * source[s3, lane])


@numba.njit
def model_runs(rows, columns, values, nl_rows, nl_road, nl_push, acc_row, mon_rows, mon_road,
               system, contacts):
    """The runs of the group's four products, over the rows of the kernel's ``work``
    (``[z, v, q, q', F_nl, 0]``, 2n + 2 contacts + m + 1) and of its stage accelerations
    (4n + 1, the last zero).

    Returns
    -------
    tuple
        ``acceleration``: M^-1 (-K z - C v + K_r q + C_r q' - G_nl^T F_nl) into (n,);
        ``rate``: each nonlinear damper's relative velocity ``G v - E q'`` (m,);
        ``monitor``: each monitor's deflection ``G z - E q`` (monitors,), over ``work``;
        ``occupant``: the occupant's acceleration over the first stage's accelerations.
    """
    width = system.size
    batch, n = acc_row.shape
    m = nl_rows.shape[1]
    monitors = mon_rows.shape[1]
    sources = 2 * n + 2 * contacts + m + 1
    force, zero = 2 * n + 2 * contacts, sources - 1
    acceleration = np.zeros((n, sources, width))
    rate = np.zeros((m, sources, width))
    monitor = np.zeros((monitors, sources, width))
    occupant = np.zeros((1, 4 * n + 1, width))
    for lane in range(width):
        b = system[lane]
        for t in range(rows.size):
            acceleration[rows[t], columns[t], lane] = values[b, t]
        for a in range(n):
            occupant[0, a, lane] = acc_row[b, a]
            for j in range(m):
                acceleration[a, force + j, lane] = -nl_push[b, j, a]
                rate[j, n + a, lane] = nl_rows[b, j, a]
            for k in range(monitors):
                monitor[k, a, lane] = mon_rows[b, k, a]
        for i in range(contacts):
            for j in range(m):
                rate[j, 2 * n + contacts + i, lane] = -nl_road[b, j, i]
            for k in range(monitors):
                monitor[k, 2 * n + i, lane] = -mon_road[b, k, i]
    return (term_runs(acceleration, zero), term_runs(rate, zero), term_runs(monitor, zero),
            term_runs(occupant, 4 * n))
