"""The seat statistics (ridecli/comfort.py, ridecli/seat_stream.py) give the values of their
plain formulas.

Source: the statistics written out in this test as plain numpy, each weighting and
periodogram computed where it is used and the fourth power by ``**4`` (the code before
issue 13 computed them so): the weighted history by FFT (ISO 2631-1:1997 Annex A.2),
the periodogram sums of eq. (15) over eq. (17)'s and Wk's weightings, the RMS, the crest
factor (clause 6.2.1) and the VDV (clause 6.3.2). The code computes each weighting and
the periodogram once, and a^4 as (a^2)^2; everything but the VDV must be equal to the bit.
"""

import numpy as np
import pytest

from ridecli import comfort, seat_stream
from ridecli.comfort import (
    WK_LOOKAHEAD,
    WK_MEMORY,
    fast_length,
    paper_weighting,
    seat_statistics,
    weighted_history,
    wk_response,
)

RATE = 1000.0  # [Hz]

# VDV: each (a^2)^2 lies within 2 ulp (4.4e-16 relative) of pow's a^4; a sum of positive
# terms keeps that relative bound (plus its own rounding, the same in both), and the fourth
# root quarters it, to which its own rounding adds 1.1e-16: 1e-15 leaves room for both.
VDV_RELATIVE = 1e-15


def _plain_power(record):
    """One-sided periodogram times the bin width of each row."""
    n = record.shape[1]
    power = np.abs(np.fft.rfft(record, axis=-1)) ** 2 / n**2
    power[..., 1 : (n + 1) // 2] *= 2.0
    return power


def _plain_band(record, weight):
    """Eq. (15)'s mean square of each row over the weighting ``weight`` (of frequency)."""
    frequency = np.fft.rfftfreq(record.shape[1], 1.0 / RATE)
    return np.sum(_plain_power(record) * np.abs(weight(frequency)) ** 2, axis=-1)


def _plain_statistics(record):
    n = record.shape[1]
    frequency = np.fft.rfftfreq(n, 1.0 / RATE)
    weighted = np.fft.irfft(np.fft.rfft(record, axis=-1) * wk_response(frequency), n=n,
                            axis=-1)
    with np.errstate(invalid="ignore"):
        crest = np.max(np.abs(weighted), axis=-1) / np.sqrt(np.mean(weighted**2, axis=-1))
    return {
        "aw_seat": np.sqrt(_plain_band(record, paper_weighting)),
        "aw_seat_wk": np.sqrt(_plain_band(record, lambda f: np.abs(wk_response(f)))),
        "seat_rms": np.sqrt(np.mean(record**2, axis=1)),
        "vdv": (np.sum(weighted**4, axis=-1) / RATE) ** 0.25,
        "crest_factor": crest,
    }


def _records(samples):
    """Five seat records: random ones of three scales, a sine and no motion [m/s^2]."""
    rng = np.random.default_rng(3)
    sine = np.sin(2 * np.pi * 4.0 * np.arange(samples) / RATE)
    return np.vstack([rng.standard_normal((3, samples)) * [[0.01], [0.5], [20.0]], sine,
                      np.zeros(samples)])


@pytest.mark.parametrize("rows", [comfort.STATISTICS_ROWS, 8])
def test_whole_record_statistics_are_their_plain_formulas(rows, monkeypatch):
    """Computed a few rows at a time (5 rows in chunks of 2, 2 and 1, or all at once)."""
    monkeypatch.setattr(comfort, "STATISTICS_ROWS", rows)
    # even and odd lengths (the periodogram's fold), one with the factor 11 of 55 s at 1 kHz
    for samples in (4096, 9973, 55000):
        records = _records(samples)
        found, expected = seat_statistics(records, RATE), _plain_statistics(records)
        assert found.keys() == expected.keys()
        for key in ("aw_seat", "aw_seat_wk", "seat_rms", "crest_factor"):
            assert np.array_equal(found[key], expected[key], equal_nan=True), (samples, key)
        assert np.allclose(found["vdv"], expected["vdv"], rtol=VDV_RELATIVE, atol=0.0)


def test_streamed_periodogram_sums_are_their_plain_formulas():
    """Welch's sums of a streamed record: each block's eq. (15) mean square weighted by its
    length, over the first ``periodogram`` samples of the block."""
    records = _records(7000)
    blocks = [(0, 4000, 4000), (4000, 7000, 2880)]  # first, end, periodogram samples
    stream = seat_stream.SeatStream(records.shape[0], RATE)
    paper, wk, square = (np.zeros(records.shape[0]) for _ in range(3))
    for first, end, used in blocks:
        stream.add(np.ascontiguousarray(records[:, first:end]), used)
        head = records[:, first:first + used]
        paper += used * _plain_band(head, paper_weighting)
        wk += used * _plain_band(head, lambda f: np.abs(wk_response(f)))
        square += np.sum(records[:, first:end] ** 2, axis=1)
    found = stream.finish()
    used = sum(block[2] for block in blocks)
    assert np.array_equal(found["aw_seat"], np.sqrt(paper / used))
    assert np.array_equal(found["aw_seat_wk"], np.sqrt(wk / used))
    assert np.array_equal(found["seat_rms"], np.sqrt(square / 7000))


def _plain_weighting(extended, ready, memory):
    """The Wk-weighted samples ``memory`` to ``memory + ready`` of ``extended`` by one FFT
    over it padded with its last value to a fast length (overlap-save)."""
    samples = extended.shape[1]
    padded = np.pad(extended, ((0, 0), (0, fast_length(samples) - samples)), mode="edge")
    return weighted_history(padded, RATE, "wk")[:, memory:memory + ready]


def _plain_stream_weighting(blocks, used, last):
    """The streamed Wk-weighted history's sums as SeatStream's docstrings state them, each
    step written out plainly: a block whose periodograms (its first ``used`` samples) are
    longer than the overlap has the middle of those from their own FFT (weighted as if
    periodic) and its start weighted with what was pending by overlap-save, the rest
    pending; any other block is joined to what is pending and weighted up to a lookahead
    before its end, the record's end when ``last`` (given as the last block's); at the end
    what is left, padded with its last value."""
    memory, lookahead = int(np.ceil(WK_MEMORY * RATE)), int(np.ceil(WK_LOOKAHEAD * RATE))
    overlap = memory + lookahead
    pending = np.repeat(blocks[0][:, :1], memory, axis=1)
    parts = []  # the weighted samples, in the order the sums take them
    ends = [False] * (len(blocks) - 1) + [last]
    for block, count, end in zip(blocks, used, ends, strict=True):
        if count > overlap and not end:
            joined = np.concatenate((pending, block[:, :overlap]), axis=1)
            parts.append(_plain_weighting(joined, pending.shape[1], memory))
            parts.append(weighted_history(block[:, :count], RATE, "wk")[
                :, memory:count - lookahead])
            pending = block[:, count - overlap:]
            continue
        pending = np.concatenate((pending, block), axis=1)
        ready = pending.shape[1] - (memory if end else overlap)
        if ready > 0:
            parts.append(_plain_weighting(pending, ready, memory))
            pending = pending[:, ready:]
    if pending.shape[1] > memory:
        parts.append(_plain_weighting(pending, pending.shape[1] - memory, memory))
    square, fourth, peak = (np.zeros(blocks[0].shape[0]) for _ in range(3))
    for kept in parts:
        kept_square = kept * kept
        square += np.sum(kept_square, axis=1)
        fourth += np.sum(kept_square * kept_square, axis=1)
        peak = np.maximum(peak, np.max(np.abs(kept), axis=1))
    return square, fourth, peak


@pytest.mark.parametrize(("rows", "last"), [(comfort.STATISTICS_ROWS, True), (8, True),
                                           (comfort.STATISTICS_ROWS, False)])
def test_streamed_weighted_sums_are_their_plain_steps(rows, last, monkeypatch):
    """VDV and crest factor of a record in five blocks equal the plain steps' to the bit:
    a first block shorter than the overlap (only held), two whose periodograms cover more
    than the overlap (one over all its samples, one over 36 000 of 38 000), one shorter than
    the overlap between them (weighted with what is pending) and a last whole one, given as
    the record's last (weighted to the end at once) or not (its end weighted by finish);
    the 5 rows weighted together or in groups of 2, 2 and 1."""
    monkeypatch.setattr(comfort, "STATISTICS_ROWS", rows)
    records = _records(100_000)
    edges = (0, 3_000, 33_000, 35_000, 73_000, 100_000)
    used = (3_000, 30_000, 2_000, 36_000, 27_000)
    blocks = [np.ascontiguousarray(records[:, a:b]) for a, b in zip(edges, edges[1:], strict=False)]
    stream = seat_stream.SeatStream(records.shape[0], RATE)
    for index, (block, count) in enumerate(zip(blocks, used, strict=True)):
        stream.add(block, count, last=last and index == len(blocks) - 1)
    found = stream.finish()
    square, fourth, peak = _plain_stream_weighting(blocks, used, last)
    assert np.array_equal(found["vdv"], (fourth / RATE) ** 0.25)
    with np.errstate(invalid="ignore"):  # the record without motion: 0 / 0
        assert np.array_equal(found["crest_factor"], peak / np.sqrt(square / 100_000),
                              equal_nan=True)
