"""The compiled RK4 kernel of the time method (numba), loaded or compiled at first use.

Imported only by :mod:`ridecli.solvers.time` when a simulation runs, so that nothing else
pays for numba. The kernel is compiled for one signature, :data:`SIGNATURE` (every argument
a C-contiguous, writeable array or a scalar), and cached on disk: beside this module in
``__pycache__`` when that directory is writable, otherwise in numba's user-wide cache
directory (``$XDG_CACHE_HOME/numba``, default ``~/.cache/numba``), which numba falls back to
by itself, or in ``NUMBA_CACHE_DIR`` when the user set it. No writable directory at all: the
kernel still runs, compiled in every process.
"""

from __future__ import annotations

import numba
import numpy as np
from numba import types
from numba.core import event

from ridecli.dampers import KERNEL_POWER

#: A state component beyond this magnitude counts as divergence [m] or [rad] or [m/s].
DIVERGENCE_LIMIT = 1e3


# Inlining: _road and _derivative into the kernel's loop (as numba IR: passing their tuples of
# arrays in calls made each 60 s run 1.5x slower); _damper_force left to LLVM, which inlines it
# as well (no run time lost) while numba's compilation drops from 19 s to 13 s of CPU.
@numba.njit
def _damper_force(code, parameters, count, v):
    """Force of a nonlinear damper law at relative velocity v [m/s] (see ``dampers.py``)."""
    if code == KERNEL_POWER:
        c1, c2, c3, bleed = parameters[0], parameters[1], parameters[2], parameters[3]
        sign = 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
        speed = abs(v)
        if speed >= bleed:
            return c1 * (1.0 + c2 * sign) * speed**c3
        return c1 * (1.0 + c2 * sign) * bleed ** (c3 - 1.0) * speed
    # tabulated: parameters[:count] velocities, parameters[count:2 count] forces; evaluated
    # from the segment end nearer to v = 0 so that F v >= 0 holds in floating point
    k = 0
    while k < count - 2 and v > parameters[k + 1]:
        k += 1
    rise = parameters[count + k + 1] - parameters[count + k]
    slope = rise / (parameters[k + 1] - parameters[k])
    anchor = k if parameters[k] >= 0.0 else k + 1
    return parameters[count + anchor] + slope * (v - parameters[anchor])


@numba.njit(inline="always")
def _road(profile, dx, position, speed, out_q, out_qd):
    """Elevation [m] and its rate [m/s] under each contact, linear interpolation."""
    last = profile.size - 2
    for i in range(position.size):
        scaled = position[i] / dx
        index = int(scaled)
        if index > last:
            index = last
        if index < 0:
            index = 0
        fraction = scaled - index
        rise = profile[index + 1] - profile[index]
        out_q[i] = profile[index] + fraction * rise
        out_qd[i] = speed * rise / dx


@numba.njit(inline="always")
def _derivative(z, v, q, qd, linear, nonlinear, work, out_acc):
    """Acceleration of every coordinate: M^-1 (-K z - C v + K_r q + C_r q' - G_nl^T F_nl).

    ``linear``: the matrix over ``[z, v, q, q']`` as (row, column, value) triplets, since the
    truck's 2 x 7 x 7 + 2 x 7 x 2 dense entries hold only 54 nonzeros; ``nonlinear``: rows of
    G and E, M^-1 G^T and the law of each nonlinear damper.
    """
    rows, columns, values = linear
    nl_rows, nl_road, nl_push, nl_code, nl_par, nl_count = nonlinear
    n = z.size
    r = q.size
    for c in range(n):
        work[c] = z[c]
        work[n + c] = v[c]
        out_acc[c] = 0.0
    for i in range(r):
        work[2 * n + i] = q[i]
        work[2 * n + r + i] = qd[i]
    for t in range(values.size):
        out_acc[rows[t]] += values[t] * work[columns[t]]
    for j in range(nl_code.size):
        rate = 0.0
        for c in range(n):
            rate += nl_rows[j, c] * v[c]
        for i in range(q.size):
            rate -= nl_road[j, i] * qd[i]
        force = _damper_force(nl_code[j], nl_par[j], nl_count[j], rate)
        for a in range(n):
            out_acc[a] -= nl_push[j, a] * force


@numba.njit(parallel=True)
def integrate(rows, columns, values, nl_rows, nl_road, nl_push, nl_code, nl_par, nl_count,
               profiles, dx, road_of, speed, start, z_start, dt, n_steps, n_skip,
               acc_row, mon_rows, mon_road, mon_scale, lift_flag,
               acc_out, mon_sum, mon_sumsq, lift_count, status, history):
    """RK4 over all systems; see :func:`ridecli.solvers.time.simulate` for the arguments.

    ``history`` (B, n + monitors + contacts, n_recorded) receives, when its last axis is not
    empty, the coordinates, each monitor's deflection [m] and the road under each contact [m]
    at every recorded step; of size 0 (the default path) it costs one test per step.
    """
    batch, n = z_start.shape
    contacts = start.shape[1]
    monitors = mon_scale.shape[1]
    keep = history.shape[2] > 0
    for b in numba.prange(batch):
        if status[b] != 0:  # refused before the run (step beyond RK4's stability limit)
            continue
        profile = profiles[road_of[b]]
        u = speed[b]
        z = z_start[b].copy()
        v = np.zeros(n)
        zt = np.empty(n)
        vt = np.empty(n)
        k1z = np.empty(n)
        k2z = np.empty(n)
        k3z = np.empty(n)
        k1v = np.empty(n)
        k2v = np.empty(n)
        k3v = np.empty(n)
        k4v = np.empty(n)
        q = np.empty(contacts)
        qd = np.empty(contacts)
        position = np.empty(contacts)
        linear = (rows, columns, values[b])
        work = np.empty(2 * n + 2 * contacts)
        nonlinear = (nl_rows[b], nl_road[b], nl_push[b], nl_code[b], nl_par[b], nl_count[b])
        for step in range(n_steps):
            t = step * dt
            for i in range(contacts):
                position[i] = start[b, i] + u * t
            _road(profile, dx, position, u, q, qd)
            _derivative(z, v, q, qd, linear, nonlinear, work, k1v)
            if step >= n_skip:
                record = step - n_skip
                acc = 0.0
                for c in range(n):
                    acc += acc_row[b, c] * k1v[c]
                acc_out[b, record] = acc
                lifted = False
                for m in range(monitors):
                    value = 0.0
                    for c in range(n):
                        value += mon_rows[b, m, c] * z[c]
                    for i in range(contacts):
                        value -= mon_road[b, m, i] * q[i]
                    if keep:
                        history[b, n + m, record] = value
                    value *= mon_scale[b, m]
                    mon_sum[b, m] += value
                    mon_sumsq[b, m] += value * value
                    if lift_flag[b, m] and value > 1.0:
                        lifted = True
                if lifted:
                    lift_count[b] += 1
                if keep:
                    for c in range(n):
                        history[b, c, record] = z[c]
                    for i in range(contacts):
                        history[b, n + monitors + i, record] = q[i]
            for c in range(n):
                k1z[c] = v[c]
                zt[c] = z[c] + 0.5 * dt * v[c]
                vt[c] = v[c] + 0.5 * dt * k1v[c]
            for i in range(contacts):
                position[i] = start[b, i] + u * (t + 0.5 * dt)
            _road(profile, dx, position, u, q, qd)
            _derivative(zt, vt, q, qd, linear, nonlinear, work, k2v)
            for c in range(n):
                k2z[c] = vt[c]
                zt[c] = z[c] + 0.5 * dt * vt[c]
                vt[c] = v[c] + 0.5 * dt * k2v[c]
            _derivative(zt, vt, q, qd, linear, nonlinear, work, k3v)
            for c in range(n):
                k3z[c] = vt[c]
                zt[c] = z[c] + dt * vt[c]
                vt[c] = v[c] + dt * k3v[c]
            for i in range(contacts):
                position[i] = start[b, i] + u * (t + dt)
            _road(profile, dx, position, u, q, qd)
            _derivative(zt, vt, q, qd, linear, nonlinear, work, k4v)
            finite = True
            for c in range(n):
                z[c] += dt / 6.0 * (k1z[c] + 2.0 * k2z[c] + 2.0 * k3z[c] + vt[c])
                v[c] += dt / 6.0 * (k1v[c] + 2.0 * k2v[c] + 2.0 * k3v[c] + k4v[c])
                if not (abs(z[c]) < DIVERGENCE_LIMIT and abs(v[c]) < DIVERGENCE_LIMIT):
                    finite = False
            if not finite:
                status[b] = step + 1  # the step after which the state left the bounds
                break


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
    _REAL2, types.float64, _INDEX, _REAL, _REAL2, _REAL2,  # profiles, dx ... z_start
    types.float64, types.int64, types.int64,  # dt, n_steps, n_skip
    _REAL2, _REAL3, _REAL3, _REAL2, _FLAGS2,  # acc_row ... lift_flag
    _REAL2, _REAL2, _REAL2, _INDEX, _INDEX, _REAL3,  # acc_out ... status, history
)

try:
    integrate.enable_caching()
    CACHED = True
except RuntimeError:  # numba found no writable cache directory, not even the user's
    CACHED = False

_state = {"loaded": False}

#: Number of leading arguments of :data:`SIGNATURE` that are inputs; the outputs follow.
INPUTS = 23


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


class _Announcer(event.Listener):
    """Calls ``announce`` once, when numba starts compiling after its cache missed."""

    def __init__(self, announce):
        self.announce = announce
        self.done = False

    def on_start(self, event):
        """A dispatcher begins compiling: the first time, announce it."""
        if not self.done:
            self.done = True
            self.announce()

    def on_end(self, event):
        """Nothing to do when a compilation ends."""


def load(announce):
    """Load :func:`integrate` for :data:`SIGNATURE` from the disk cache, or compile it.

    Parameters
    ----------
    announce : callable
        Called without arguments just before compiling, only when the cache missed (numba's
        ``numba:compile`` event, which it sends after the cache lookup failed).

    Returns
    -------
    bool
        Whether it compiled in this call (False: loaded from the cache, or already loaded).
    """
    if _state["loaded"]:
        return False
    announcer = _Announcer(announce)
    with event.install_listener("numba:compile", announcer):
        integrate.compile(SIGNATURE)
    integrate.disable_compile()  # any other argument types are a bug of the caller
    _state["loaded"] = True
    return announcer.done
