"""Batched fixed-step RK4 integration of the (nonlinear) model: a compiled kernel.

Every system of a batch advances in one compiled loop (numba, parallel over systems, cached on
disk so that it compiles once per installation). The road elevation under each contact is the
linear interpolation of a profile sampled over distance; contact ``i`` is at
``s_i(t) = (x_i - x_trailing) + u t`` on it, so the contacts behind the leading one meet the same
road later (spec section 4).

The state is started at the quasi-static deflection ``K z0 = K_r q(0)``, at rest; the transient
is discarded before any statistic is accumulated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from ridecli import budget, stability
from ridecli.comfort import (
    band_mean_square,
    crest_factor,
    paper_weighting,
    vibration_dose_value,
    weighted_history,
    wk_weighting,
)
from ridecli.dampers import KERNEL_POWER
from ridecli.errors import SimulationError

#: A state component beyond this magnitude counts as divergence [m] or [rad] or [m/s].
DIVERGENCE_LIMIT = 1e3

#: Bytes one recorded sample of one system costs from the kernel to its responses: the float64
#: record (8) and the spectra and weighted histories the responses compute from it (complex
#: rfft and its weighted copy, weighted history and its powers): a peak of 43 bytes measured
#: with tracemalloc (truck, 55 s at 1 kHz); 96 leaves room for the Welch spectra.
BYTES_PER_SAMPLE = 96


@numba.njit(cache=True, inline="always")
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


@numba.njit(cache=True, inline="always")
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


@numba.njit(cache=True, inline="always")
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


@numba.njit(cache=True, parallel=True)
def _integrate(rows, columns, values, nl_rows, nl_road, nl_push, nl_code, nl_par, nl_count,
               profiles, dx, road_of, speed, start, z_start, dt, n_steps, n_skip,
               acc_row, mon_rows, mon_road, mon_scale, lift_flag,
               acc_out, mon_sum, mon_sumsq, lift_count, status):
    """RK4 over all systems; see :func:`simulate` for the arguments."""
    batch, n = z_start.shape
    contacts = start.shape[1]
    monitors = mon_scale.shape[1]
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
                    value *= mon_scale[b, m]
                    mon_sum[b, m] += value
                    mon_sumsq[b, m] += value * value
                    if lift_flag[b, m] and value > 1.0:
                        lifted = True
                if lifted:
                    lift_count[b] += 1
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


@dataclass(frozen=True)
class TimeSettings:
    """Settings of a time-domain run.

    Parameters
    ----------
    duration : float
        Simulated time, transient included [s].
    transient : float
        Discarded start-up time [s].
    time_step : float
        RK4 step [s].
    """

    duration: float = 60.0
    transient: float = 5.0
    time_step: float = 1e-3

    @property
    def steps(self):
        """Number of RK4 steps."""
        return int(round(self.duration / self.time_step))

    @property
    def skipped(self):
        """Number of steps discarded as transient."""
        return int(round(self.transient / self.time_step))


def required_length(batch, settings):
    """Profile length the batch needs [m]: wheelbase plus the distance driven, with a margin."""
    wheelbase = np.max(batch.road_x[:, 0] - batch.road_x[:, -1])
    return wheelbase + np.max(batch.speed) * (settings.duration + 2 * settings.time_step) + 1.0


def _sparse_triplets(matrices):
    """Shared sparsity pattern of a stack of matrices and each one's values on it.

    Returns ``rows``, ``columns`` (nnz,) of the union of the nonzeros and ``values``
    (B, nnz), zero where a matrix has none.
    """
    rows, columns = np.nonzero(np.any(matrices != 0.0, axis=0))
    values = np.ascontiguousarray(matrices[:, rows, columns])
    return rows.astype(np.int64), columns.astype(np.int64), values


def _kernel_laws(batch):
    """Pack the nonlinear laws of a batch into padded arrays for the kernel."""
    m = len(batch.nonlinear)
    packed = [[law.kernel_parameters() for law in laws] for laws in batch.laws]
    width = max([p[1].size for row in packed for p in row], default=4)
    code = np.zeros((batch.size, m), dtype=np.int64)
    count = np.zeros((batch.size, m), dtype=np.int64)
    parameters = np.zeros((batch.size, m, max(width, 4)))
    for b, row in enumerate(packed):
        for j, (law_code, values) in enumerate(row):
            code[b, j] = law_code
            count[b, j] = values.size // 2
            parameters[b, j, : values.size] = values
    return code, parameters, count


def simulate(batch, profiles, dx, road_of, settings, failures="raise"):
    """Integrate every system of a batch over its road profile.

    Parameters
    ----------
    batch : SystemBatch
    profiles : ndarray (n_roads, n_samples)
        Road elevation samples [m] at spacing ``dx``.
    dx : float
        [m]
    road_of : ndarray (B,) of int
        Profile row each system drives over.
    settings : TimeSettings
    failures : {"raise", "report"}
        ``raise``: a system whose step is beyond RK4's stability limit (checked before the run,
        :func:`ridecli.stability.check_time_step`) or whose state diverges stops the whole
        call with a SimulationError; ``report``: such systems are listed in ``failed`` and
        ``reasons`` and the others are integrated as usual (the optimisation's candidates).

    Returns
    -------
    dict
        ``acceleration`` (B, n_recorded) occupant acceleration after the transient [m/s^2];
        ``monitor_mean``, ``monitor_rms`` (B, n_monitors); ``lift_off`` (B,) [-];
        ``monitors``: list of (kind, name); ``sample_rate`` [Hz]; ``failed`` (B,) bool and
        ``reasons`` (list of str or None): systems without a result (zeros in their rows).
    """
    if failures not in ("raise", "report"):
        raise ValueError(f"failures must be 'raise' or 'report', got {failures!r}")
    n_record = settings.steps - settings.skipped
    if n_record < 16:
        raise SimulationError("the duration after the transient is too short to evaluate")
    budget.check_memory(
        "the time method's records", float(batch.size) * n_record * BYTES_PER_SAMPLE,
        f"{batch.size} systems x {n_record} samples x {BYTES_PER_SAMPLE} bytes",
        "integrate fewer systems per call")
    reasons = stability.check_time_step(batch, settings.time_step,
                                        raise_error=failures == "raise")
    stiffness, damping, road_stiffness, road_damping = batch.matrices()
    inverse_mass = 1.0 / batch.mass
    linear = inverse_mass[:, :, None] * np.concatenate(
        (-stiffness, -damping, road_stiffness, road_damping), axis=2)  # over [z, v, q, q']
    rows, columns, values = _sparse_triplets(linear)
    nl = list(batch.nonlinear)
    nl_rows = np.ascontiguousarray(batch.geometry[:, nl, :])
    nl_road = np.ascontiguousarray(batch.road_selection[:, nl, :])
    nl_push = inverse_mass[:, None, :] * nl_rows
    code, parameters, count = _kernel_laws(batch)

    start = batch.road_x - batch.road_x[:, -1:]
    distance = np.arange(profiles.shape[1]) * dx
    q0 = np.stack([np.interp(start[b], distance, profiles[road_of[b]]) for b in range(batch.size)])
    static_load = np.einsum("bnr,br->bn", road_stiffness, q0)
    z_start = np.linalg.solve(stiffness, static_load[..., None])[..., 0]

    monitors = [("sws", name) for name in batch.suspension] + [
        ("tyre", str(column)) for column in range(len(batch.tyres))
    ]
    links = list(batch.suspension.values()) + [link for link, _ in batch.tyres]
    mon_rows = np.ascontiguousarray(batch.geometry[:, links, :])
    mon_road = np.ascontiguousarray(batch.road_selection[:, links, :])
    scale = [np.full(batch.size, 1e3)] * len(batch.suspension) + [
        batch.stiffness[:, link] / batch.wheel_load[:, column]
        for column, (link, _) in enumerate(batch.tyres)
    ]
    mon_scale = np.ascontiguousarray(np.stack(scale, axis=1))
    lift_flag = np.zeros(mon_scale.shape, dtype=np.bool_)
    lift_flag[:, len(batch.suspension):] = True

    acceleration = np.zeros((batch.size, n_record))
    mon_sum = np.zeros(mon_scale.shape)
    mon_sumsq = np.zeros(mon_scale.shape)
    lift_count = np.zeros(batch.size, dtype=np.int64)
    status = np.array([0 if reason is None else -1 for reason in reasons], dtype=np.int64)
    _integrate(rows, columns, values, nl_rows, nl_road, nl_push, code, parameters, count,
               np.ascontiguousarray(profiles), float(dx), np.asarray(road_of, dtype=np.int64),
               batch.speed, np.ascontiguousarray(start), z_start, float(settings.time_step),
               settings.steps, settings.skipped, batch.occupant_row, mon_rows, mon_road,
               mon_scale, lift_flag, acceleration, mon_sum, mon_sumsq, lift_count, status)
    finite = np.all(np.isfinite(acceleration), axis=1)
    for b in np.flatnonzero((status != 0) | ~finite):
        if reasons[b] is None:
            reasons[b] = _divergence(batch, b, status[b], settings)
        if failures == "raise":
            raise SimulationError(reasons[b])
    failed = np.array([reason is not None for reason in reasons], dtype=bool)
    # a failed system has no result: its rows are zeros, never a partial run's values
    acceleration[failed] = 0.0
    mon_sum[failed] = 0.0
    mon_sumsq[failed] = 0.0
    lift_count[failed] = 0
    return {
        "acceleration": acceleration,
        "monitor_mean": mon_sum / n_record,
        "monitor_rms": np.sqrt(mon_sumsq / n_record),
        "lift_off": lift_count / n_record,
        "monitors": monitors,
        "sample_rate": 1.0 / settings.time_step,
        "failed": failed,
        "reasons": reasons,
    }


def _divergence(batch, b, status, settings):
    """Why system b stopped: the kernel's divergence, after ``status`` steps."""
    where = f"design {int(batch.design[b])} at {batch.speed[b] * 3.6:g} km/h"
    when = f" after {status * settings.time_step:.4g} s" if status > 0 else ""
    return (
        f"the time simulation diverged for {where}{when} (a coordinate or velocity beyond "
        f"{DIVERGENCE_LIMIT:g} m, rad or m/s, or not finite): lower run.time_step (now "
        f"{settings.time_step:g} s), or check the vehicle for extreme stiffness, mass or "
        f"damper values (c3 > 1 stiffens a damper with speed) and the road for extreme "
        f"roughness"
    )


def responses(batch, result):
    """Ride responses from a time-domain result, each an array (B,); keys as the frequency ones."""
    rate = result["sample_rate"]
    acceleration = result["acceleration"]
    weighted = weighted_history(acceleration, rate, "wk")
    with np.errstate(invalid="ignore"):  # no motion (a flat road): peak / RMS is 0 / 0, NaN
        crest = crest_factor(weighted)
    out = {
        "aw_seat": np.sqrt(band_mean_square(acceleration, rate, paper_weighting)),
        "aw_seat_wk": np.sqrt(band_mean_square(acceleration, rate, wk_weighting)),
        "seat_rms": np.sqrt(np.mean(acceleration**2, axis=1)),
        "vdv": vibration_dose_value(weighted, rate),
        "crest_factor": crest,
    }
    ratios = {}
    for m, (kind, name) in enumerate(result["monitors"]):
        if kind == "sws":
            out[f"sws_{name}"] = result["monitor_rms"][:, m]
            out[f"sws_{name}_mean"] = result["monitor_mean"][:, m]
        else:
            axle = batch.tyres[int(name)][1]
            ratios.setdefault(axle, []).append(result["monitor_rms"][:, m])
    for axle, values in ratios.items():
        out[f"dtl_{axle}"] = np.max(values, axis=0)
    out["lift_off"] = result["lift_off"]
    return out
