"""SeatStream's streamed seat statistics for records whose blocks do not fall evenly (review
of issue 13's third round: the middle of a block from its periodograms' FFT, the last block
weighted to its end at once), at sample rates other than 1 kHz.

Source: the Wk-weighted history of the whole record by one FFT, written here, with the record
held at its first and last values for 49.152 s on either side (SeatStream's filter at rest
on the first sample; six times WK_MEMORY, so that the reference does not share the stream's
truncation; three times the 16.384 s memory before issue 13's fifth round, as then). VDV
(clause 6.3.2), crest factor (clause 6.2.1) and the seat RMS must agree to the 1e-5 stated
in comfort.WK_MEMORY's comment.

The records are seat-like (noise through a 1.5 Hz body resonance and a 10 Hz one): white
noise, with most of its power near the Nyquist frequency where the sampled response's 1/k
tail comes from, exceeds 1e-5 at 500 Hz and below (up to 1.3e-4, measured alike with the
code before issue 13's third round; 6.7e-5 with the 8.192 s memory of its fifth), as
comfort.WK_MEMORY's bound is stated at 1 kHz.
"""

import numpy as np
import pytest

from ridecli import comfort, seat_stream


def _seat_like(rows, n, rate):
    """Noise through a body resonance (1.5 Hz, damping 0.15) and a wheel-hop one (10 Hz)."""
    noise = np.random.default_rng(11).standard_normal((rows, n))
    frequency = np.fft.rfftfreq(n, 1.0 / rate)
    body, hop = frequency / 1.5, frequency / 10.0
    response = 1 / (1 - body**2 + 0.3j * body) + 0.3 / (1 - hop**2 + 0.2j * hop)
    return np.fft.irfft(np.fft.rfft(noise, axis=-1) * response, n=n, axis=-1)


def _at_rest(record, rate):
    """VDV, crest factor and RMS of ``record`` (B, n) weighted by Wk (Annex A.2) in one FFT
    over it held at rest on either side [m/s^1.75, -, m/s^2]."""
    pad = int(49.152 * rate)
    padded = np.concatenate((np.repeat(record[:, :1], pad, axis=1), record,
                             np.repeat(record[:, -1:], pad, axis=1)), axis=1)
    n = padded.shape[1]
    spectrum = np.fft.rfft(padded, axis=-1) * comfort.wk_response(np.fft.rfftfreq(n, 1 / rate))
    weighted = np.fft.irfft(spectrum, n=n, axis=-1)[:, pad:pad + record.shape[1]]
    vdv = (np.sum(weighted**4, axis=1) / rate) ** 0.25
    crest = np.max(np.abs(weighted), axis=1) / np.sqrt(np.mean(weighted**2, axis=1))
    return vdv, crest, np.sqrt(np.mean(record**2, axis=1))


@pytest.mark.parametrize("rate", [500.0, 2000.0])
@pytest.mark.parametrize("shape", ["one block + 1", "last shorter than the overlap",
                                   "short blocks, then one sample"])
def test_odd_block_lengths_match_the_whole_record_at_rest(rate, shape):
    stream = seat_stream.SeatStream(2, rate)
    overlap = stream.memory + stream.lookahead
    block = 2 * overlap + 123  # its middle from its periodograms' FFT
    lengths = {"one block + 1": [block, 1],
               "last shorter than the overlap": [block, overlap // 3],
               "short blocks, then one sample": [overlap // 2 + 7] * 3 + [1]}[shape]
    record = _seat_like(2, sum(lengths), rate)
    edges = np.cumsum([0, *lengths])
    for index, (start, stop) in enumerate(zip(edges[:-1], edges[1:], strict=True)):
        part = np.ascontiguousarray(record[:, start:stop])
        # as the time solver gives them (ridecli.solvers.blocks.integrate_calls)
        stream.add(part, comfort.fast_length_below(part.shape[1]),
                   last=index == len(lengths) - 1)
    streamed = stream.finish()
    vdv, crest, rms = _at_rest(record, rate)
    assert np.allclose(streamed["vdv"], vdv, rtol=1e-5, atol=0.0)
    assert np.allclose(streamed["crest_factor"], crest, rtol=1e-5, atol=0.0)
    assert np.allclose(streamed["seat_rms"], rms, rtol=1e-12, atol=0.0)  # rounding only
