"""The compiled RK4 kernel of the time method (numba), loaded or compiled at first use.

Imported only by :mod:`ridecli.solvers.time` when a simulation runs, so that nothing else
pays for numba. The kernel (:data:`KERNELS`: one for systems alone, one for vector groups)
is compiled for one signature, :data:`SIGNATURE` (every argument a C-contiguous, writeable
array or a scalar), the two at once in two processes when a core is idle (:func:`load`),
and cached on disk: beside this module in ``__pycache__`` when that directory is writable,
otherwise in numba's user-wide cache directory (``$XDG_CACHE_HOME/numba``, default
``~/.cache/numba``), which numba falls back to by itself, or in ``NUMBA_CACHE_DIR`` when the
user set it. No writable directory at all: the
kernel still runs, compiled in every process.

Layout (issue 13): the systems of a batch are split into groups, run on threads; a group's
systems are the lanes of vectors (structure of arrays, :data:`MAX_LANES`), so that each
operation of the model is one vector instruction for 4 systems; every linear combination is
a sparse product in runs of four terms over one lane array (:mod:`ridecli.solvers.lanes`,
the dense sums' bits); the damper law's power is written out in vectorisable arithmetic
(:mod:`ridecli.solvers.forces`, :mod:`ridecli.solvers.power`, its error bound stated and
tested), and nothing is allocated inside the time loop.

Note: numba's cache is checked against this file's time stamp only: after a change to
:mod:`ridecli.solvers.lanes`, :mod:`ridecli.solvers.forces`, :mod:`ridecli.solvers.recording`
or :mod:`ridecli.solvers.power` alone, delete ``__pycache__/kernel.*`` (an installation
replaces every file).
"""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np
from numba import types

from ridecli.dampers import KERNEL_POWER
from ridecli.solvers.compiling import compile_both
from ridecli.solvers.forces import power_force, power_parameters, table_force
from ridecli.solvers.lanes import gather, model_runs, products
from ridecli.solvers.recording import record, stop_diverged

#: A state component beyond this magnitude counts as divergence [m] or [rad] or [m/s].
DIVERGENCE_LIMIT = 1e3


#: Most systems advanced together by one thread. The systems of a group are its lanes: every
#: per-system array below is laid out (..., lanes), lanes innermost and contiguous, and every
#: loop over the lanes is innermost, so that LLVM's loop vectoriser turns it into vector
#: instructions (from about 8 lanes; fewer run as scalar code). A lane computes exactly the
#: operations a system alone would: no operation mixes lanes, and no library call differs
#: between the vector and the scalar code (:mod:`ridecli.solvers.power`; LLVM does not fuse
#: multiply-adds here), so a system's results do not depend on the others of its group.
#: Each of the ~450 lane loops of a step has a fixed cost (its loop set-up and the runtime
#: checks that the arrays do not overlap), which wider groups share: on one core a 40-design
#: batch ran at 6.0 M system-steps/s as one group of 40 against 5.0 M as 24 + 16, and 96 and
#: 128 designs as groups of 48 and 64 at 6.1 M (interleaved runs, 2026-12-17); the arrays of
#: a 64-lane group (~120 kB) stay in the core's L2 cache.
MAX_LANES = 64

#: Lanes of one iteration of LLVM's vector loops (2 x 4 doubles on AVX2 and AVX-512 hosts):
#: a group is padded to a multiple of it, since its remainder would run as scalar code.
VECTOR_LANES = 8

#: Stage times of RK4 as fractions of the step, and the weight of each stage's slope in the
#: next stage's state (the last stage's is unused).
_STAGE_TIME = (0.0, 0.5, 0.5, 1.0)
_STAGE_STEP = (0.5, 0.5, 1.0, 0.0)


@numba.njit(inline="always")
def _road(profiles, offset, dx, road, start, speed, time, n, work):
    """Elevation [m] and its rate [m/s] under each contact of each lane (linear interpolation
    of the lane's profile) into rows ``2n ..`` and ``2n + contacts ..`` of ``work``; column 0
    of ``profiles`` is the whole profile's sample ``offset`` (a window of it), and the
    interpolation is the whole profile's to the bit."""
    last = profiles.shape[1] - 2
    contacts = start.shape[0]
    for i in range(contacts):
        for lane in range(speed.size):
            scaled = (start[i, lane] + speed[lane] * time) / dx
            index = min(max(int(scaled) - offset, 0), last)
            fraction = scaled - (index + offset)
            low = profiles[road[lane], index]
            rise = profiles[road[lane], index + 1] - low
            work[2 * n + i, lane] = low + fraction * rise
            work[2 * n + contacts + i, lane] = speed[lane] * rise / dx


@numba.njit(inline="always")
def _acceleration(work, n, runs, uniform, gain_extension, gain_compression, exponent, bleed,
                  inverse_bleed, code, parameters, count, system, rate, slope, stage, width):
    """Acceleration of every coordinate of every lane from the state in ``work``:
    M^-1 (-K z - C v + K_r q + C_r q' - G_nl^T F_nl), into rows ``stage n ..`` of ``slope``.

    ``work`` (2n + 2 contacts + m + 1, lanes) holds ``[z, v, q, q']``, then receives each
    nonlinear damper's force ``F_nl`` at the relative velocity ``rate`` (m, lanes) of its
    rows of G and E (``runs``: :func:`ridecli.solvers.lanes.model_runs`), by eq. (5) on all
    lanes at once with the parameters per lane, ``uniform[j]`` when every lane has that law
    (otherwise the lanes of another law are evaluated again, one by one: the law code of
    each lane, and the tabulated laws of the systems ``system`` of the lanes).
    """
    acceleration_runs, rate_runs = runs[0], runs[1]
    products(rate, 0, work, rate_runs, width)
    force = work.shape[0] - uniform.size - 1  # the first force's row
    for j in range(uniform.size):
        for lane in range(width):  # a tabulated law's lane has zero gains here
            work[force + j, lane] = power_force(
                rate[j, lane], gain_extension[j, lane], gain_compression[j, lane],
                exponent[j, lane], bleed[j, lane], inverse_bleed[j, lane])
        if not uniform[j]:
            for lane in range(width):
                if code[j, lane] != KERNEL_POWER:
                    work[force + j, lane] = table_force(parameters, system[lane], j,
                                                        count[system[lane], j], rate[j, lane])
    products(slope, stage * n, work, acceleration_runs, width)


@numba.njit(error_model="numpy")
def _advance(single, first, last, rows, columns, values, nl_rows, nl_road, nl_push, nl_code,
             nl_par, nl_count, profiles, offset, dx, road_of, speed, start, z_start, v_start, dt,
             first_step, n_steps, n_skip, acc_row, mon_rows, mon_road, mon_scale, lift_flag,
             acc_out, mon_sum, mon_sumsq, lift_count, status, history, z_end, v_end):
    """RK4 over the systems ``first`` to ``last``, as lanes; arguments as :func:`integrate`.

    ``single`` (a compile-time constant: one of :data:`KERNELS` each): 1 when ``first ==
    last``, where every loop over the lanes has one iteration known to the compiler, which
    then removes them (a run-time width of 1 made a single system 2.6 times slower than
    scalar code).
    """
    numba.literally(single)
    batch, n = z_start.shape
    contacts = start.shape[1]
    monitors = mon_scale.shape[1]
    m = nl_code.shape[1]
    keep = history.shape[2] > 0
    # the group padded to whole vector iterations with copies of its last system, which
    # write nothing
    if single == 1:
        width = 1
    else:
        width = -(-(last + 1 - first) // VECTOR_LANES) * VECTOR_LANES
    system = np.empty(width, dtype=np.int64)
    alive = np.empty(width, dtype=np.bool_)
    for lane in range(width):
        system[lane] = min(first + lane, last)
        alive[lane] = first + lane <= last and status[system[lane]] == 0  # refused: not run
    runs = model_runs(rows, columns, values, nl_rows, nl_road, nl_push, acc_row, mon_rows,
                      mon_road, system, contacts)
    uniform, gain_extension, gain_compression, exponent, bleed, inverse_bleed = (
        power_parameters(nl_code, nl_par, system))
    code = gather(nl_code, system)
    road = gather(road_of.reshape(batch, 1), system)[0]
    lane_speed = gather(speed.reshape(batch, 1), system)[0]
    lane_start = gather(start, system)
    scale = gather(mon_scale, system)
    lift = gather(lift_flag, system)
    z = gather(z_start, system)
    v = gather(v_start, system)
    work = np.zeros((2 * n + 2 * contacts + m + 1, width))  # its last row stays zero
    slope = np.zeros((4 * n + 1, width))  # the accelerations of the four stages, then zeros
    rate_slope = np.empty((4, n, width))  # and their velocities
    rate = np.empty((m, width))
    observed = np.empty((1 + monitors, width))  # the occupant's acceleration, the monitors'
    # the sums go on from the previous call's (zeros at the first), as one call's would
    total = gather(mon_sum, system)
    total_square = gather(mon_sumsq, system)
    record_first = max(first_step - n_skip, 0)  # the record of acc_out's first column
    lifts = np.zeros(width, dtype=np.int64)
    lifted = np.empty(width, dtype=np.bool_)
    bad = np.empty(width, dtype=np.bool_)
    for step in range(first_step, n_steps):
        t = step * dt
        for c in range(n):
            for lane in range(width):
                work[c, lane] = z[c, lane]
                work[n + c, lane] = v[c, lane]
        for stage in range(4):
            if stage != 2:  # stages 2 and 3 share the road at t + dt / 2
                _road(profiles, offset, dx, road, lane_start, lane_speed,
                      t + _STAGE_TIME[stage] * dt, n, work)
            _acceleration(work, n, runs, uniform, gain_extension, gain_compression, exponent,
                          bleed, inverse_bleed, code, nl_par, nl_count, system, rate, slope,
                          stage, width)
            if stage == 0 and step >= n_skip:
                record(step - n_skip - record_first, work, n, slope, runs, scale, lift,
                       system, alive, keep, total, total_square, lifted, lifts, observed,
                       acc_out, history, width)
            ahead = _STAGE_STEP[stage] * dt
            for c in range(n):
                for lane in range(width):
                    velocity = work[n + c, lane]
                    rate_slope[stage, c, lane] = velocity
                    work[c, lane] = z[c, lane] + ahead * velocity
                    work[n + c, lane] = v[c, lane] + ahead * slope[stage * n + c, lane]
        sixth = dt / 6.0
        for lane in range(width):
            bad[lane] = False
        for c in range(n):
            for lane in range(width):
                z[c, lane] += sixth * (rate_slope[0, c, lane] + 2.0 * rate_slope[1, c, lane]
                                       + 2.0 * rate_slope[2, c, lane] + rate_slope[3, c, lane])
                v[c, lane] += sixth * (slope[c, lane] + 2.0 * slope[n + c, lane]
                                       + 2.0 * slope[2 * n + c, lane] + slope[3 * n + c, lane])
                within = (abs(z[c, lane]) < DIVERGENCE_LIMIT
                          and abs(v[c, lane]) < DIVERGENCE_LIMIT)
                bad[lane] |= not within
        if stop_diverged(step, bad, alive, system, status, z, v):
            break
    for lane in range(width):
        if alive[lane]:
            b = system[lane]
            lift_count[b] += lifts[lane]
            for k in range(monitors):
                mon_sum[b, k] = total[k, lane]
                mon_sumsq[b, k] = total_square[k, lane]
            for c in range(n):
                z_end[b, c] = z[c, lane]
                v_end[b, c] = v[c, lane]


@numba.njit(nogil=True, error_model="numpy")
def _alone(first, last, rows, columns, values, nl_rows, nl_road, nl_push, nl_code, nl_par,
           nl_count, profiles, offset, dx, road_of, speed, start, z_start, v_start, dt,
           first_step, n_steps, n_skip, acc_row, mon_rows, mon_road, mon_scale, lift_flag, groups,
           acc_out, mon_sum, mon_sumsq, lift_count, status, history, z_end, v_end):
    """The systems ``first`` to ``last`` each alone (one lane: scalar code)."""
    for b in range(first, last + 1):
        _advance(1, b, b, rows, columns, values, nl_rows, nl_road, nl_push, nl_code, nl_par,
                 nl_count, profiles, offset, dx, road_of, speed, start, z_start, v_start, dt,
                 first_step, n_steps, n_skip, acc_row, mon_rows, mon_road, mon_scale,
                 lift_flag, acc_out, mon_sum, mon_sumsq, lift_count, status, history, z_end,
                 v_end)


@numba.njit(nogil=True, error_model="numpy")
def _grouped(first, last, rows, columns, values, nl_rows, nl_road, nl_push, nl_code, nl_par,
             nl_count, profiles, offset, dx, road_of, speed, start, z_start, v_start, dt,
             first_step, n_steps, n_skip, acc_row, mon_rows, mon_road, mon_scale, lift_flag,
             groups,
             acc_out, mon_sum, mon_sumsq, lift_count, status, history, z_end, v_end):
    """The systems ``first`` to ``last`` as one vector group (a group of one system too:
    padded, it gives the bits of the system alone)."""
    _advance(0, first, last, rows, columns, values, nl_rows, nl_road, nl_push, nl_code, nl_par,
             nl_count, profiles, offset, dx, road_of, speed, start, z_start, v_start, dt,
             first_step, n_steps, n_skip, acc_row, mon_rows, mon_road, mon_scale, lift_flag,
             acc_out,
             mon_sum, mon_sumsq, lift_count, status, history, z_end, v_end)


#: The two compiled kernels, each cached on disk and compiled apart (:func:`load`); they
#: release the GIL, so that :func:`integrate` runs their groups on threads (numba's thread
#: count), which costs less to compile than numba's own parallel loop (11 s of CPU each
#: against 16 s).
KERNELS = (_alone, _grouped)


def integrate(*arguments):
    """RK4 over all systems, in ``groups`` groups of consecutive systems advanced in
    parallel on numba's thread count (:func:`group_count`): single systems, or groups of a
    multiple of :data:`VECTOR_LANES` systems but the last; the arguments are
    :data:`SIGNATURE`'s, see :func:`ridecli.solvers.time.simulate` for their meaning.

    ``history`` (B, n + monitors + contacts, n_recorded) receives, when its last axis is not
    empty, the coordinates, each monitor's deflection [m] and the road under each contact [m]
    at every recorded step; of size 0 (the default path) it costs one test per step.

    Steps ``first_step`` to ``n_steps - 1`` are integrated from the state ``z_start``,
    ``v_start`` (B, n) [m, rad, m/s, rad/s], and the final state is written to ``z_end``,
    ``v_end``; the monitors' sums go on from the values in ``mon_sum``, ``mon_sumsq`` and
    ``lift_count``. Calling it over consecutive step ranges, each call starting from the
    previous one's end state, gives the bits of one call over all the steps (the time
    method's bounded memory). Column 0 of ``acc_out`` and ``history`` is the record
    ``max(first_step - n_skip, 0)``. ``profiles`` may be a window of the whole profiles whose
    column 0 is their sample ``offset``: it must hold every sample the steps' contacts cross.
    """
    groups, batch = arguments[INPUTS - 1], arguments[INPUTS].shape[0]
    alone = groups == batch
    size = 1 if alone else -(-batch // (groups * VECTOR_LANES)) * VECTOR_LANES
    kernel = _alone if alone else _grouped
    edges = [(first, min(first + size, batch) - 1) for first in range(0, batch, size)]
    threads = min(numba.get_num_threads(), len(edges))
    if threads == 1:
        for first, last in edges:
            kernel(first, last, *arguments)
        return
    with ThreadPoolExecutor(threads) as pool:  # each group's outputs are its own rows
        list(pool.map(lambda edge: kernel(*edge, *arguments), edges))


_INDEX = types.int64[::1]
_INDEX2 = types.int64[:, ::1]
_FLAGS2 = types.boolean[:, ::1]
_REAL = types.float64[::1]
_REAL2 = types.float64[:, ::1]
_REAL3 = types.float64[:, :, ::1]

#: Argument types of :func:`integrate`, in its order: the only signature compiled.
SIGNATURE = (
    _INDEX, _INDEX, _REAL2,  # rows, columns, values
    _REAL3, _REAL3, _REAL3, _INDEX2, _REAL3, _INDEX2,  # nl_rows ... nl_count
    _REAL2, types.int64, types.float64, _INDEX, _REAL, _REAL2, _REAL2,  # profiles ... z_start
    _REAL2,  # v_start
    types.float64, types.int64, types.int64, types.int64,  # dt, first_step, n_steps, n_skip
    _REAL2, _REAL3, _REAL3, _REAL2, _FLAGS2, types.int64,  # acc_row ... lift_flag, groups
    _REAL2, _REAL2, _REAL2, _INDEX, _INDEX, _REAL3,  # acc_out ... status, history
    _REAL2, _REAL2,  # z_end, v_end
)

#: The signature of :data:`KERNELS`: the first and last system, then :data:`SIGNATURE`.
KERNEL_SIGNATURE = (types.int64, types.int64) + SIGNATURE

try:
    for _kernel in KERNELS:
        _kernel.enable_caching()
    CACHED = True
except RuntimeError:  # numba found no writable cache directory, not even the user's
    CACHED = False

_state = {"loaded": False}

#: Held while :func:`load` runs: a second thread waits for the first's load instead of
#: compiling the signature again after the first refused every further compile.
_loading = threading.Lock()

#: Number of leading arguments of :data:`SIGNATURE` that are inputs; the outputs follow.
INPUTS = 27


def group_count(batch):
    """Groups :func:`integrate` splits ``batch`` systems into: one per system when there are at
    most 3 per thread (numba's thread count), otherwise as many groups for each thread, of at
    most :data:`MAX_LANES` systems, each a multiple of :data:`VECTOR_LANES` but the last.

    One system alone runs as scalar code, in 0.036 s of CPU per 60 s of the truck's driving,
    a vector group of up to 8 in 0.125 s (medians of 7, 2026-12-17, 1 to 8 systems either
    way): alone is cheaper in CPU up to 3 systems, and in wall time on 2 threads up to 6 (3 a
    thread); 8 systems (a time check's 8 roads) cost 0.128 s as one group against 0.283 s
    alone."""
    threads = numba.get_num_threads()
    if batch <= 3 * threads:
        return batch
    groups = threads * -(-batch // (threads * MAX_LANES))  # as many for each thread
    return -(-batch // (-(-batch // (groups * VECTOR_LANES)) * VECTOR_LANES))  # none empty


def arguments(values):
    """The first :data:`INPUTS` arguments of :func:`integrate` in :data:`SIGNATURE`'s types.

    Arrays become C-contiguous, writeable and of the signature's dtype (copied only where
    they are not; the values are unchanged), scalars Python floats or ints. The outputs are
    not converted: :func:`ridecli.solvers.time.simulate` allocates them in these types.
    """
    converted = []
    for value, kind in zip(values, SIGNATURE[:INPUTS], strict=True):
        if isinstance(kind, types.Array):
            dtype = np.dtype(str(kind.dtype))
            converted.append(np.require(value, dtype=dtype, requirements=("C", "W")))
        else:
            converted.append(float(value) if kind == types.float64 else int(value))
    return converted


def load(announce, waiting=None):
    """Load :data:`KERNELS` for their signature from the disk cache, or compile them, the two
    at once on a cache miss (:func:`ridecli.solvers.compiling.compile_both`).

    Parameters
    ----------
    announce : callable
        Called just before compiling, only when the cache missed (numba's ``numba:compile``
        event, which it sends after the cache lookup failed), with whether the two kernels
        compile at once in two processes.
    waiting : callable, optional
        Called when another process is compiling them (it has held the cache's lock for
        :data:`ridecli.solvers.compiling.WAIT_PATIENCE`): this one waits, then loads them.

    Returns
    -------
    bool
        Whether it compiled in this call (False: loaded from the cache, or already loaded).
        Safe from several threads at once: the others wait for the first; and from several
        processes at once: the others wait for the cache's lock, then load what the first
        compiled (:func:`ridecli.solvers.compiling.cache_lock`).
    """
    with _loading:
        if _state["loaded"]:
            return False
        compiled = compile_both(_grouped, _alone, KERNEL_SIGNATURE, announce, apart=CACHED,
                                waiting=waiting)
        _state["loaded"] = True
        return compiled
