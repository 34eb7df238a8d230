"""The Wk weighting's memory in streamed records (comfort.WK_MEMORY, 8.192 s since issue 13's
fifth round) truncates no more of the weighting than its lookahead already does.

Source: the impulse response of ISO 2631-1:1997 Annex A.2's Wk sampled at the record's rate,
computed here as the inverse FFT of its exact frequency response over 2^20 samples (524 s and
more: the response, 1/k on both sides, wraps around only beyond that), and the 1/k law of a
response cut at the Nyquist frequency (|h_k| ~ c / k, so k |h_k| is flat once the filter's
own poles have died out).
"""

import numpy as np
import pytest

from ridecli import comfort

SAMPLES = 2**20


def _response(rate):
    """The sampled Wk impulse response, causal part first, non-causal at the end [-]."""
    frequency = np.fft.rfftfreq(SAMPLES, 1.0 / rate)
    return np.fft.irfft(comfort.wk_response(frequency), n=SAMPLES)


def _tails(rate):
    """L2 norms of the response beyond the memory and beyond the lookahead, each against the
    whole response's [-]."""
    response = _response(rate)
    memory = int(np.ceil(comfort.WK_MEMORY * rate))
    lookahead = int(np.ceil(comfort.WK_LOOKAHEAD * rate))
    total = np.sum(response**2)
    before = np.sum(response[memory + 1:SAMPLES // 2] ** 2) / total
    after = np.sum(response[SAMPLES // 2:SAMPLES - lookahead] ** 2) / total
    return np.sqrt(before), np.sqrt(after), response, memory


@pytest.mark.parametrize("rate", [500.0, 1000.0, 2000.0])
def test_the_memory_cuts_less_of_the_response_than_the_lookahead(rate):
    """Beyond the memory the tail's L2 norm is below the lookahead's (1.63e-5 against 2.31e-5
    at 1 kHz), and there it follows the 1/k law: the mean of k |h_k| over 1000 samples at
    the memory and at twice it agree within 1 % (2e-4 measured at 500 Hz to 2 kHz; at
    4.096 s the 0.4 Hz high-pass's exponential part still makes them differ 3 times at
    1 kHz and 22 times at 2 kHz)."""
    before, after, response, memory = _tails(rate)
    assert before < after
    at_memory, at_twice = (np.mean(k * np.abs(response[k]))
                           for k in (np.arange(memory, memory + 1000),
                                     np.arange(2 * memory, 2 * memory + 1000)))
    assert at_memory == pytest.approx(at_twice, rel=0.01)


def test_the_truncated_tail_at_1_khz_is_the_stated_one():
    """Both sides together 2.83e-5 of the response at 1 kHz (comfort.WK_MEMORY's comment,
    computed over 2^22 samples; the shorter transform here moves the third digit): below
    3e-5."""
    before, after, _, _ = _tails(1000.0)
    assert 2.7e-5 < np.hypot(before, after) < 3e-5
