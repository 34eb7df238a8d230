"""Batched fixed-step RK4 integration of the (nonlinear) model: a compiled kernel.

Every system of a batch advances in one compiled loop (numba, parallel over systems, cached on
disk so that it compiles once per installation: :mod:`ridecli.solvers.kernel`, imported at the
first simulation, or by :func:`warmup`). The road elevation under each contact is the
linear interpolation of a profile sampled over distance; contact ``i`` is at
``s_i(t) = (x_i - x_trailing) + u t`` on it, so the contacts behind the leading one meet the same
road later (spec section 4).

The state is started at the quasi-static deflection ``K z0 = K_r q(0)``, at rest; the transient
is discarded before any statistic is accumulated.

A record longer than one block (:func:`block_length`) has its seat responses accumulated
block by block by :class:`ridecli.seat_stream.SeatStream`; unless the histories or the record
itself are asked for, it is also integrated block by block (the kernel resumes from the
previous block's state, giving the bits of one call), so that memory does not grow with the
duration (docs/model.md). Which statistics a record gets depends on its length and sample
rate only: keeping it changes no value.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass

import numpy as np

from ridecli import budget, stability
from ridecli.comfort import seat_statistics
from ridecli.errors import SimulationError
from ridecli.road_stream import ProfileStream, whole_windows
from ridecli.seat_stream import SeatStream
from ridecli.solvers.blocks import BLOCK as BLOCK  # re-exported: its place before the split
from ridecli.solvers.blocks import (
    BYTES_PER_SAMPLE,
    _block_edges,
    block_length,
    held_samples,
    in_blocks,
    integrate_calls,
    streams,
)

#: Seconds the kernel takes to compile on a cache miss, for the announcement, by whether its
#: two variants compile at once in two processes (only with a core idle:
#: :mod:`ridecli.solvers.compiling`) or one after the other in this one, wall time on the
#: 2-core host (2026-12-17; 0.4-0.7 s from the cache): 13 s in two processes with a core idle
#: (19-20 s in one then); 18.0-19.4 s in one at a load average of 1.4-2.3 (where two took
#: 24.6 and 26.2 s, and are not started). Slower or busier hosts take longer [s].
COMPILE_SECONDS = {True: 13, False: 20}


def _print_to_stderr(message):
    """Write ``message`` as one line on stderr, the default :data:`on_compile`."""
    print(message, file=sys.stderr, flush=True)


#: Called with a one-line message just before the kernel compiles, only when its disk cache
#: missed (once per installation, or every process without a writable cache directory), or
#: when this process waits for another one compiling it; the CLI may replace it to route the
#: message through its own output.
on_compile = _print_to_stderr


def _kernel():
    """The kernel module, its compiled function loaded from the cache or compiled now."""
    from ridecli.solvers import kernel

    def announce(together):
        once = "once per install" if kernel.CACHED else "in every run (no writable cache directory)"
        on_compile(f"compiling the simulation kernel, {once}: ~{COMPILE_SECONDS[together]} s")

    def waiting():
        on_compile("waiting for another process compiling the simulation kernel (once per "
                   f"install): up to ~{COMPILE_SECONDS[False]} s")

    kernel.load(announce, waiting)
    return kernel


def warmup():
    """Load the compiled kernel from the disk cache, or compile it (announced by
    :data:`on_compile`), so that no later simulation of this process waits for it.

    Returns
    -------
    float
        Seconds it took, numba's import included [s].
    """
    start = time.perf_counter()
    _kernel()
    return time.perf_counter() - start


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


def profile_span(batch, settings):
    """Longest stretch of road one kernel call of :func:`simulate` crosses [m]: the batch's
    wheelbase and the fastest system's distance over the longest call (the transient and
    the first block, or :func:`block_length`), and, when the speeds differ, the fastest's
    lead over the slowest at the end of the drive (which grows with the duration)."""
    wheelbase = np.max(batch.road_x[:, 0] - batch.road_x[:, -1])
    longest = (settings.skipped + block_length(1.0 / settings.time_step)) * settings.time_step
    fastest, slowest = np.max(batch.speed), np.min(batch.speed)
    return float(wheelbase + fastest * longest + (fastest - slowest) * settings.duration)


def required_length(batch, settings):
    """Profile length the batch needs [m]: wheelbase plus the distance driven, with a margin."""
    wheelbase = np.max(batch.road_x[:, 0] - batch.road_x[:, -1])
    return wheelbase + np.max(batch.speed) * (settings.duration + 2 * settings.time_step) + 1.0


def _reach(batch, start, time_step):
    """The function of a step range ``(first_step, end)`` giving the nearest and farthest
    road distances [m] the batch's contacts cross over it: every system's rearmost contact at
    the range's first step, its foremost at the end of its last step (RK4's last stage)."""
    near, far = np.min(start), np.max(start)
    slowest, fastest = np.min(batch.speed), np.max(batch.speed)
    return lambda first_step, end: (near + slowest * first_step * time_step,
                                    far + fastest * end * time_step)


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


def simulate(batch, profiles, dx, road_of, settings, failures="raise", histories=False,
             records=False):
    """Integrate every system of a batch over its road profile.

    Parameters
    ----------
    batch : SystemBatch
    profiles : ndarray (n_roads, n_samples) or ProfileStream
        Road elevation samples [m] at spacing ``dx``, or the same drawn piece by piece
        (:class:`ridecli.road_stream.ProfileStream`): each kernel call is then handed only
        the window its contacts cross, with the whole profiles' bits.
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
    histories : bool
        Also record every coordinate, monitored deflection and road elevation at each
        recorded step (``history``, see :func:`ridecli.histories.named_histories`); off by
        default, which allocates nothing and leaves every other value unchanged.
    records : bool
        Return the whole seat record (``acceleration``) even when it is longer than a block
        (:func:`block_length`); otherwise such a record is integrated block by block and only
        its statistics are returned (``seat``), in memory bounded by the block. Either way a
        long record's statistics are accumulated over the same blocks.

    Returns
    -------
    dict
        ``acceleration`` (B, n_recorded) occupant acceleration after the transient [m/s^2],
        for a record of at most one block or with ``histories`` or ``records``;
        ``seat``: the responses of :func:`ridecli.comfort.seat_statistics` of a longer one,
        accumulated block by block (:class:`ridecli.seat_stream.SeatStream`);
        ``monitor_mean``, ``monitor_rms`` (B, n_monitors); ``lift_off`` (B,) [-];
        ``monitors``: list of (kind, name); ``sample_rate`` [Hz]; ``failed`` (B,) bool and
        ``reasons`` (list of str or None): systems without a result (zeros in their rows);
        with ``histories`` also ``history`` (B, n + n_monitors + n_contacts, n_recorded):
        coordinates [m] or [rad], monitor deflections [m], road under each contact [m].
    """
    if failures not in ("raise", "report"):
        raise ValueError(f"failures must be 'raise' or 'report', got {failures!r}")
    n_record = settings.steps - settings.skipped
    if n_record < 16:
        raise SimulationError("the duration after the transient is too short to evaluate")
    rate = 1.0 / settings.time_step
    stream = streams(n_record, rate)  # the responses accumulated block by block
    kept = not in_blocks(settings, histories, records)  # the whole record held
    edges = _block_edges(n_record, rate)
    held = held_samples(n_record, rate, histories, records)
    budget.check_memory(
        "the time method's records", float(batch.size) * held * BYTES_PER_SAMPLE,
        f"{batch.size} systems x {held} samples x {BYTES_PER_SAMPLE} bytes",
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
    calls = [settings.steps] if kept else [settings.skipped + edge for edge in edges[1:]]
    windows = (profiles.windows() if isinstance(profiles, ProfileStream)
               else whole_windows(profiles))
    reach = _reach(batch, start, settings.time_step)
    offset, window = windows.covering(*reach(0, calls[0]))
    # the profile's first samples hold every contact's start: the values of interpolating the
    # whole profile, in memory that does not grow with it
    distance = np.arange(min(int(np.max(start) / dx) + 2, profiles.shape[1])) * dx
    q0 = np.stack([np.interp(start[b], distance, window[road_of[b], :distance.size])
                   for b in range(batch.size)])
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

    mon_sum = np.zeros(mon_scale.shape)
    mon_sumsq = np.zeros(mon_scale.shape)
    lift_count = np.zeros(batch.size, dtype=np.int64)
    status = np.array([0 if reason is None else -1 for reason in reasons], dtype=np.int64)
    channels = batch.mass.shape[1] + mon_scale.shape[1] + start.shape[1]
    if histories:
        budget.check_memory(
            "the time histories", 8.0 * batch.size * channels * n_record,
            f"{batch.size} systems x {channels} series x {n_record} samples x 8 bytes",
            "shorten run.duration or raise run.time_step")
    history = np.zeros((batch.size, channels, n_record) if histories else (batch.size, 0, 0))
    kernel = _kernel()
    state = np.zeros((2,) + z_start.shape)
    state[0] = z_start
    inputs = kernel.arguments((
        rows, columns, values, nl_rows, nl_road, nl_push, code, parameters, count, window,
        offset, dx, road_of, batch.speed, start, state[0], state[1], settings.time_step, 0,
        settings.steps, settings.skipped, batch.occupant_row, mon_rows, mon_road, mon_scale,
        lift_flag, kernel.group_count(batch.size)))
    del window  # inputs holds it, and lets it go before the next is drawn
    seat = SeatStream(batch.size, rate) if stream else None
    acceleration, finite = integrate_calls(
        kernel, inputs, (mon_sum, mon_sumsq, lift_count, status, history), state, calls,
        settings.skipped, windows, reach, seat, kept, edges)
    for b in np.flatnonzero((status != 0) | ~finite):
        if reasons[b] is None:
            reasons[b] = _divergence(batch, b, status[b], settings)
        if failures == "raise":
            raise SimulationError(reasons[b])
    failed = np.array([reason is not None for reason in reasons], dtype=bool)
    # a failed system has no result: its rows are zeros, never a partial run's values
    extra = {}
    if stream:
        with np.errstate(over="ignore", invalid="ignore"):  # a failed system's: zeros below
            extra["seat"] = seat.finish()
        for value in extra["seat"].values():
            value[failed] = 0.0
    if kept:
        acceleration[failed] = 0.0
        extra["acceleration"] = acceleration
    mon_sum[failed] = 0.0
    mon_sumsq[failed] = 0.0
    lift_count[failed] = 0
    history[failed] = 0.0
    if histories:
        extra["history"] = history
    return {
        **extra,
        "monitor_mean": mon_sum / n_record,
        "monitor_rms": np.sqrt(mon_sumsq / n_record),
        "lift_off": lift_count / n_record,
        "monitors": monitors,
        "sample_rate": rate,
        "failed": failed,
        "reasons": reasons,
    }


def _divergence(batch, b, status, settings):
    """Why system b stopped: the kernel's divergence, after ``status`` steps."""
    from ridecli.solvers import kernel  # loaded: it has just run

    where = f"design {int(batch.design[b])} at {batch.speed[b] * 3.6:g} km/h"
    when = f" after {status * settings.time_step:.4g} s" if status > 0 else ""
    return (
        f"the time simulation diverged for {where}{when} (a coordinate or velocity beyond "
        f"{kernel.DIVERGENCE_LIMIT:g} m, rad or m/s, or not finite): lower run.time_step (now "
        f"{settings.time_step:g} s), or check the vehicle for extreme stiffness, mass or "
        f"damper values (c3 > 1 stiffens a damper with speed) and the road for extreme "
        f"roughness"
    )


def responses(batch, result):
    """Ride responses from a time-domain result, each an array (B,); keys as the frequency ones."""
    if "seat" in result:  # a long record, streamed
        out = dict(result["seat"])
    else:
        out = seat_statistics(result["acceleration"], result["sample_rate"])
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
