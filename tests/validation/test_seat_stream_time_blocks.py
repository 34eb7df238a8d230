"""SeatStream's streamed VDV and crest factor in the time solver's own blocks (a review of
issue 13's fifth round, WK_MEMORY 8.192 s): records longer than 65.536 s cut by
``blocks._block_edges`` at 500 Hz to 2 kHz (blocks of 65,536 samples, 122,880 at 2 kHz), last
blocks of exactly the weighting's overlap, one sample more, and shorter, and blocks that are
not the last one at the overlap's length give or take a sample (where a block's middle stops
or starts being weighted from its periodograms' FFT).

Source: the Wk-weighted history (ISO 2631-1:1997 Annex A.2) of the whole record by one FFT
written here, the record held at its first and last values for 120 s on either side (14.6
times WK_MEMORY: what the transform's wrap-around adds beyond it, the 1/k tail of
|h_k| ~ 3e-4 / k at 1 kHz over k > 120,000, is below 1e-6 of the response). VDV (clause 6.3.2)
and crest factor (clause 6.2.1) must agree to the 1e-5 stated in comfort.WK_MEMORY's comment
for seat-like records (measured here: VDV within 8.4e-9, crest factor within 1.5e-7);
white noise's VDV to 1e-6 (4.4e-8 here; the comment's worst 3.2e-7 over 250 Hz-2 kHz and 12
rows). White noise's crest factor is not held here: set by one peak sample, whose error is
the truncated tail's (2.8e-5 of the weighted RMS, one standard deviation, at 1 kHz), it was
1.47e-5 off in one of 12 rows of 150 s at 1 kHz, with the 16.384 s memory as with 8.192 s.
"""

import numpy as np
import pytest

from ridecli import comfort, seat_stream
from ridecli.solvers import blocks

REST = 120.0  # [s] of record held at rest on either side of the reference


def _seat_like(n, rate, seed):
    """Two rows of noise through a body resonance (1.5 Hz, damping 0.15) and a wheel-hop one
    (10 Hz), as a seat's acceleration [m/s^2]."""
    noise = np.random.default_rng(seed).standard_normal((2, n))
    frequency = np.fft.rfftfreq(n, 1.0 / rate)
    body, hop = frequency / 1.5, frequency / 10.0
    response = 1 / (1 - body**2 + 0.3j * body) + 0.3 / (1 - hop**2 + 0.2j * hop)
    return np.fft.irfft(np.fft.rfft(noise, axis=-1) * response, n=n, axis=-1)


def _reference(record, rate):
    """VDV and crest factor of ``record`` (B, n) Wk-weighted in one FFT over it held at rest
    for :data:`REST` on either side [m/s^1.75, -]."""
    pad = int(REST * rate)
    held = np.concatenate((np.repeat(record[:, :1], pad, axis=1), record,
                           np.repeat(record[:, -1:], pad, axis=1)), axis=1)
    n = held.shape[1]
    response = comfort.wk_response(np.fft.rfftfreq(n, 1.0 / rate))
    weighted = np.fft.irfft(np.fft.rfft(held, axis=-1) * response, n=n,
                            axis=-1)[:, pad:pad + record.shape[1]]
    vdv = (np.sum(weighted**4, axis=1) / rate) ** 0.25
    crest = np.max(np.abs(weighted), axis=1) / np.sqrt(np.mean(weighted**2, axis=1))
    return vdv, crest


def _streamed(record, rate, edges):
    """SeatStream's statistics of ``record`` given block by block between ``edges``, as the
    time solver gives them (ridecli.solvers.blocks.integrate_calls)."""
    stream = seat_stream.SeatStream(record.shape[0], rate)
    for index, (start, stop) in enumerate(zip(edges[:-1], edges[1:], strict=True)):
        part = np.ascontiguousarray(record[:, start:stop])
        stream.add(part, comfort.fast_length_below(part.shape[1]),
                   last=index == len(edges) - 2)
    return stream.finish()


def _overlap(rate):
    """The weighting's overlap, memory and lookahead [samples]."""
    return int(np.ceil(comfort.WK_MEMORY * rate)) + int(np.ceil(comfort.WK_LOOKAHEAD * rate))


SLOW_2KHZ = pytest.param(2000.0, marks=pytest.mark.slow)  # 0.7-0.9 s each


@pytest.mark.parametrize("rate", [500.0, 1000.0, 1234.5, SLOW_2KHZ])
@pytest.mark.parametrize("last", ["one sample", "shorter than the overlap", "the overlap",
                                  "the overlap and one sample"])
def test_the_time_solvers_blocks_match_the_record_at_rest(rate, last):
    block, overlap = blocks.block_length(rate), _overlap(rate)
    tail = {"one sample": 1, "shorter than the overlap": overlap // 3, "the overlap": overlap,
            "the overlap and one sample": overlap + 1}[last]
    n = 2 * block + tail
    edges = blocks._block_edges(n, rate)
    assert len(edges) == 4 and edges[-1] - edges[-2] == tail  # the blocks the test means
    record = _seat_like(n, rate, 4)
    streamed = _streamed(record, rate, edges)
    vdv, crest = _reference(record, rate)
    assert np.allclose(streamed["vdv"], vdv, rtol=1e-5, atol=0.0)
    assert np.allclose(streamed["crest_factor"], crest, rtol=1e-5, atol=0.0)


@pytest.mark.parametrize("rate", [500.0, 1000.0])
@pytest.mark.parametrize("around", [(0, 0), (1, 1, 2), (-1, 1), (2, -1)])
def test_blocks_at_the_overlaps_length_match_the_record_at_rest(rate, around):
    """Blocks of ``overlap + d`` samples for each d, then a last one of 3,000."""
    overlap = _overlap(rate)
    lengths = [overlap + change for change in around] + [3000]
    record = _seat_like(sum(lengths), rate, 5)
    streamed = _streamed(record, rate, np.cumsum([0, *lengths]))
    vdv, crest = _reference(record, rate)
    assert np.allclose(streamed["vdv"], vdv, rtol=1e-5, atol=0.0)
    assert np.allclose(streamed["crest_factor"], crest, rtol=1e-5, atol=0.0)


@pytest.mark.parametrize("rate", [500.0, 1000.0, SLOW_2KHZ])
def test_white_noise_vdv_in_the_time_solvers_blocks(rate):
    n = int(150.3 * rate) | 1  # odd, three blocks at 1 kHz
    record = np.random.default_rng(6).standard_normal((2, n))
    streamed = _streamed(record, rate, blocks._block_edges(n, rate))
    vdv, _ = _reference(record, rate)
    assert np.allclose(streamed["vdv"], vdv, rtol=1e-6, atol=0.0)
