"""The blocks of a time-domain record and the kernel's calls over them (issue 13).

A record longer than one block (:func:`block_length`) has its seat responses accumulated
block by block by :class:`ridecli.seat_stream.SeatStream`; unless the histories or the record
itself are asked for, it is also integrated block by block (the kernel resumes from the
previous block's state, giving the bits of one call: :func:`integrate_calls`), so that
memory does not grow with the duration (docs/model.md). Moved from
:mod:`ridecli.solvers.time`, which prepares the kernel's arguments and re-exports these
names.
"""

from __future__ import annotations

import numpy as np

from ridecli.comfort import WK_LOOKAHEAD, WK_MEMORY, fast_length, fast_length_below

#: Bytes one recorded sample of one system costs from the kernel to its responses: the float64
#: record (8) and the spectra and weighted histories the responses compute from it (complex
#: rfft and its weighted copy, weighted history and its powers): a peak of 43 bytes measured
#: with tracemalloc (truck, 55 s at 1 kHz); 96 leaves room for the Welch spectra. Held for
#: the whole record up to :data:`BLOCK` samples, for one block (and the weighting's overlap)
#: beyond: :func:`held_samples`.
BYTES_PER_SAMPLE = 96

#: Shortest block [samples]: a record up to :func:`block_length` (2^16 samples at 1 kHz; the
#: default 55 s at any step, every committed result) has the responses of the whole record;
#: a longer one's are accumulated block by block (:class:`ridecli.seat_stream.SeatStream`) in
#: blocks of at most that length, and unless its histories or the record itself are asked
#: for it is integrated block by block too, so that memory does not grow with the duration
#: (issue 13).
BLOCK = 2**16

#: Shortest block as a multiple of :data:`BLOCK_SPAN`, so that weighting the Wk weighting's
#: overlap again with each block costs at most a third more FFT work [-].
BLOCK_OVERLAPS = 3

#: The record before and after a sample that sets the shortest block at high sample rates
#: [s]: 16.384 s (:data:`ridecli.comfort.WK_MEMORY` until issue 13's fifth round, now
#: 8.192 s) and :data:`ridecli.comfort.WK_LOOKAHEAD`. Kept when the memory shortened, so that
#: no record's blocks (its Welch segments, and whether it streams at all) moved.
BLOCK_SPAN = (16.384, WK_LOOKAHEAD)


def streams(n_record, sample_rate):
    """Whether a record of ``n_record`` samples has its responses accumulated block by block:
    longer than one block at its sample rate (:func:`block_length`)."""
    return n_record > block_length(sample_rate)


def _overlap(sample_rate):
    """Samples of record the Wk weighting of a streamed block sees beside it."""
    return int(np.ceil(WK_MEMORY * sample_rate)) + int(np.ceil(WK_LOOKAHEAD * sample_rate))


def block_length(sample_rate):
    """Longest block of a streamed record [samples]: :data:`BLOCK`, or
    :data:`BLOCK_OVERLAPS` times :data:`BLOCK_SPAN`'s samples at high sample rates (above
    1.07 kHz) rounded up to a length of prime factors 2, 3 and 5."""
    span = sum(int(np.ceil(seconds * sample_rate)) for seconds in BLOCK_SPAN)
    return max(BLOCK, fast_length(BLOCK_OVERLAPS * span))


def in_blocks(settings, histories=False, records=False):
    """Whether :func:`simulate` integrates a run of these settings block by block: its record
    streams (:func:`streams`) and neither its histories nor the record are kept. Then a
    :class:`ridecli.road_stream.ProfileStream` is drawn window by window, in memory that does
    not grow with the duration (:func:`profile_span`)."""
    n_record = settings.steps - settings.skipped
    return not (histories or records) and streams(n_record, 1.0 / settings.time_step)



def held_samples(n_record, sample_rate, histories=False, records=False):
    """Samples of each system's seat record held at once: the whole record when it is kept
    (``histories`` or ``records``) or does not stream (:func:`streams`), else a block and the
    Wk weighting's overlap, never more than the record."""
    if histories or records or not streams(n_record, sample_rate):
        return n_record
    return min(n_record, block_length(sample_rate) + _overlap(sample_rate))


def _block_edges(n_record, sample_rate):
    """The record's sample at each block's start and the last one's end: the whole record,
    or blocks of :func:`block_length` (of prime factors 2, 3 and 5, fast for the FFTs of their
    periodograms), the last one the rest (at most a block)."""
    if not streams(n_record, sample_rate):
        return [0, n_record]
    return [*range(0, n_record, block_length(sample_rate)), n_record]


def integrate_calls(kernel, inputs, outputs, state, calls, skipped, windows, reach, seat, kept,
                    edges):
    """Run the kernel over consecutive step ranges, each from the previous one's end state
    (the bits of one call): one range for a kept record, else one per block, the transient
    with the first (:func:`ridecli.solvers.time.simulate`, which prepares the arguments).

    Parameters
    ----------
    kernel : module
        :mod:`ridecli.solvers.kernel`, loaded.
    inputs : list
        The kernel's inputs (:func:`ridecli.solvers.kernel.arguments`), the first call's
        window in them; each later call's window, offset, start state and step range are
        set in it.
    outputs : tuple
        ``mon_sum``, ``mon_sumsq``, ``lift_count``, ``status``, ``history``: the kernel's
        outputs accumulated over the calls.
    state : ndarray (2, B, n)
        The start state, z and v [m, rad, m/s, rad/s].
    calls : list of int
        The step at each call's end.
    skipped : int
        Steps of the transient.
    windows, reach
        The profile's windows (``covering``) and the road distances a step range crosses
        (:func:`ridecli.solvers.time._reach`).
    seat : SeatStream or None
        Accumulates the seat responses of a streamed record block by block.
    kept : bool
        Whether the whole record is held (one call), its blocks then given to ``seat`` after it.
    edges : list of int
        The record's sample at each block's start and the last one's end (:func:`_block_edges`).

    Returns
    -------
    tuple
        The last call's occupant acceleration (B, samples) [m/s^2] (the whole record when
        ``kept``) and whether each system's was finite in every call, (B,) bool.
    """
    systems = state.shape[1]
    finite = np.ones(systems, dtype=bool)
    first_step = 0
    # one call for a kept record, else one per block: the transient with the first block
    for end in calls:
        if first_step:  # the first call's window is in inputs already
            inputs[9] = None  # the previous window let go before the next is drawn
            inputs[9:11] = windows.covering(*reach(first_step, end))[::-1]  # window, offset
        inputs[15:17] = state  # z and v, the previous call's end
        inputs[18:20] = first_step, end
        acceleration = np.zeros((systems, end - max(first_step, skipped)))
        following = np.zeros_like(state)
        kernel.integrate(*inputs, acceleration, *outputs, following[0], following[1])
        state, first_step = following, end
        finite &= np.all(np.isfinite(acceleration), axis=1)
        if seat is not None:  # the same blocks whether the record is kept (one call) or not
            blocks = zip(edges[:-1], edges[1:], strict=True) if kept else [(0, None)]
            with np.errstate(over="ignore", invalid="ignore"):  # refused below, or failed
                for start, stop in blocks:
                    block = np.ascontiguousarray(acceleration[:, start:stop])
                    # the last block's periodograms over up to ~1 % fewer samples (a fast
                    # FFT length, docs/model.md); a whole block's over all of it
                    seat.add(block, fast_length_below(block.shape[1]),
                             last=stop == edges[-1] if kept else end == calls[-1])
    return acceleration, finite
